/* The dense fluid of the seed's section 8: quadratic fits, about the state of unit number density and unit
   temperature, of molecular-dynamics equations of state for phi = 100 eps (1 - (r/sigma)^2)^4.

   Conventions. Lengths are in units of sigma. The seed's density is the number density n = N sigma^d / V =
   rho / m and its energy E/N is the energy per particle, m e, where e is spam's specific internal energy (per
   unit mass). With the seed's m = 1 these coincide with rho and e; for other masses spam converts. With
   drho = n - n0 and de = m e / eps - e0 (n0 = 1 and e0 = 1.443 by default, -spam_eos_dense_n0, _e0):

     PV/(N eps) = p0 + p1 drho + p2 de + p3 drho^2 + p4 drho de   (5, 8, 2.5, 9, 2)       P  = n eps (PV/(N eps))
     kT / eps   = t0 + t1 drho + t2 de + t3 drho^2 + t4 drho de   (1, -1, 0.7, -0.8, -0.5)
     E/(N eps)  = e0' + e1 drho + e2 dtau + e3 drho^2 + e4 drho dtau, dtau = kT/eps - t0   (1.443, 1.5, 1.5, 2.4, 1.2)

   (-spam_eos_dense_p, _t, _e; -spam_eos_dense_eps the energy scale). The seed quotes 5.04 and 1.44 from MD
   at the reference state; the fits' constants are 5 and 1.443, and these are what spam uses.

   A state lies outside the fits' range (state() returns false) where P <= 0, kT <= 0 or the adiabatic sound
   speed squared dP/drho + (P/rho^2) dP/de <= 0.

   Walls of prescribed temperature need e(rho, T). The third fit is not the inverse of the second: a wall at
   kT = 10 eps and n = 1 given the third fit's e reads back kT = 10.45 eps. -spam_eos_dense_wall_energy chooses:
     inverse   (default) e solves kT(rho, e) = T exactly. kT is linear in de at fixed drho, so
               de = (T/eps - t0 - t1 drho - t3 drho^2) / (t2 + t4 drho), closed form. A wall then has exactly
               the temperature it is given, which is what the heat-flux and Couette measurements assume.
     expansion the seed's third fit, as the seed's own simulations used it. */
#include <spam/impl/eosimpl.h>

typedef enum {
  DENSE_WALL_INVERSE,
  DENSE_WALL_EXPANSION
} DenseWallEnergy;

static const char *const DenseWallEnergies[] = {"inverse", "expansion", "DenseWallEnergy", "DENSE_WALL_", NULL};

typedef struct {
  PetscReal       eps;  /* energy scale */
  PetscReal       n0;   /* reference number density */
  PetscReal       e0;   /* reference energy per particle, in units of eps */
  PetscReal       p[5]; /* PV/(N eps) */
  PetscReal       t[5]; /* kT/eps */
  PetscReal       w[5]; /* E/(N eps) in drho and dtau */
  DenseWallEnergy wall;
} Dense;

/* P, kT and their derivatives in the seed's variables; d?_dn at constant de, d?_du at constant n (u = m e / eps). */
static inline void DenseEval(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P, PetscReal *T, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde)
{
  const Dense    *d = (const Dense *)eos->data;
  const PetscReal m = eos->mass, n = rho / m, x = n - d->n0, y = m * e / d->eps - d->e0;
  const PetscReal Z    = d->p[0] + d->p[1] * x + d->p[2] * y + d->p[3] * x * x + d->p[4] * x * y;
  const PetscReal dZdx = d->p[1] + 2.0 * d->p[3] * x + d->p[4] * y, dZdy = d->p[2] + d->p[4] * x;
  const PetscReal tau = d->t[0] + d->t[1] * x + d->t[2] * y + d->t[3] * x * x + d->t[4] * x * y;

  *P      = n * d->eps * Z;
  *T      = d->eps * tau;
  *dPdrho = d->eps * (Z + n * dZdx) / m; /* dn/drho = 1/m */
  *dPde   = rho * dZdy;                  /* n eps dZ/dy dy/de, dy/de = m/eps */
  *dTdrho = d->eps * (d->t[1] + 2.0 * d->t[3] * x + d->t[4] * y) / m;
  *dTde   = m * (d->t[2] + d->t[4] * x);
}

static PetscBool DenseState(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  PetscReal dPdrho, dPde, dTdrho, dTde;

  DenseEval(eos, rho, e, P, T, &dPdrho, &dPde, &dTdrho, &dTde);
  *P_rho2 = rho > 0.0 ? *P / (rho * rho) : 0.0;
  if (!(*P > 0.0) || !(*T > 0.0) || !(rho > 0.0)) return PETSC_FALSE;
  return dPdrho + *P_rho2 * dPde > 0.0 ? PETSC_TRUE : PETSC_FALSE;
}

static void DenseDerivatives(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde)
{
  PetscReal P, T;

  DenseEval(eos, rho, e, &P, &T, dPdrho, dPde, dTdrho, dTde);
}

static PetscReal DenseSound2(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e)
{
  PetscReal P, T, dPdrho, dPde, dTdrho, dTde, c2;

  DenseEval(eos, rho, e, &P, &T, &dPdrho, &dPde, &dTdrho, &dTde);
  c2 = dPdrho + (rho > 0.0 ? P / (rho * rho) : 0.0) * dPde;
  return c2 > 0.0 ? c2 : 0.0; /* outside the range the time-step estimate sees zero, not an imaginary speed */
}

static PetscErrorCode DenseEnergy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  const Dense    *d = (const Dense *)eos->data;
  const PetscReal m = eos->mass, x = rho / m - d->n0;

  PetscFunctionBegin;
  if (d->wall == DENSE_WALL_INVERSE) {
    const PetscReal slope = d->t[2] + d->t[4] * x; /* d(kT/eps)/d(de) at this density */

    PetscCheck(PetscAbsReal(slope) > 1e-12, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-%sdense_wall_energy inverse: kT does not depend on e at number density %g (t2 + t4 drho = %g), so no e gives the wall temperature %g; use -%sdense_wall_energy expansion or another density",
               eos->prefix, (double)(rho / m), (double)slope, (double)T, eos->prefix);
    *e = (d->e0 + (T / d->eps - d->t[0] - d->t[1] * x - d->t[3] * x * x) / slope) * d->eps / m;
  } else {
    const PetscReal dtau = T / d->eps - d->t[0];

    *e = (d->w[0] + d->w[1] * x + d->w[2] * dtau + d->w[3] * x * x + d->w[4] * x * dtau) * d->eps / m;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode DenseReadCoefficients(SpamEOS eos, PetscOptionItems *PetscOptionsObject, const char *name, const char *text, PetscReal c[5])
{
  char      opt[128];
  PetscInt  n = 5;
  PetscBool set;

  PetscFunctionBegin;
  PetscCall(SpamEOSOptionName(eos, name, opt, sizeof(opt)));
  PetscCall(PetscOptionsRealArray(opt, text, "SpamEOSCreate_Dense", c, &n, &set));
  PetscCheck(!set || n == 5, PetscOptionsObject->comm, PETSC_ERR_ARG_SIZ, "%s takes 5 coefficients (constant, drho, de or dtau, drho^2, drho de or drho dtau), got %" PetscInt_FMT, opt, n);
  for (PetscInt k = 0; k < 5; k++) PetscCheck(!PetscIsInfOrNanReal(c[k]), PetscOptionsObject->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s: the coefficients must be finite", opt);
  PetscFunctionReturn(0);
}

static PetscErrorCode DenseSetFromOptions(SpamEOS eos, PetscOptionItems *PetscOptionsObject)
{
  Dense   *d = (Dense *)eos->data;
  char     opt[128];
  PetscInt wall = (PetscInt)d->wall;

  PetscFunctionBegin;
  PetscOptionsHeadBegin(PetscOptionsObject, "Dense-fluid equation of state (seed section 8)");
  PetscCall(SpamEOSOptionName(eos, "dense_eps", opt, sizeof(opt)));
  PetscCall(PetscOptionsReal(opt, "Energy scale eps of the fits", "SpamEOSCreate_Dense", d->eps, &d->eps, NULL));
  PetscCheck(d->eps > 0.0 && !PetscIsInfOrNanReal(d->eps), PetscOptionsObject->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s must be positive and finite, got %g", opt, (double)d->eps);
  PetscCall(SpamEOSOptionName(eos, "dense_n0", opt, sizeof(opt)));
  PetscCall(PetscOptionsReal(opt, "Reference number density N sigma^d / V = rho / m of the fits", "SpamEOSCreate_Dense", d->n0, &d->n0, NULL));
  PetscCheck(d->n0 > 0.0 && !PetscIsInfOrNanReal(d->n0), PetscOptionsObject->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s must be positive and finite, got %g", opt, (double)d->n0);
  PetscCall(SpamEOSOptionName(eos, "dense_e0", opt, sizeof(opt)));
  PetscCall(PetscOptionsReal(opt, "Reference energy per particle E/(N eps) = m e / eps of the fits", "SpamEOSCreate_Dense", d->e0, &d->e0, NULL));
  PetscCheck(!PetscIsInfOrNanReal(d->e0), PetscOptionsObject->comm, PETSC_ERR_ARG_OUTOFRANGE, "%s must be finite", opt);
  PetscCall(DenseReadCoefficients(eos, PetscOptionsObject, "dense_p", "PV/(N eps) = p0 + p1 drho + p2 de + p3 drho^2 + p4 drho de", d->p));
  PetscCall(DenseReadCoefficients(eos, PetscOptionsObject, "dense_t", "kT/eps = t0 + t1 drho + t2 de + t3 drho^2 + t4 drho de", d->t));
  PetscCall(DenseReadCoefficients(eos, PetscOptionsObject, "dense_e", "E/(N eps) = e0 + e1 drho + e2 dtau + e3 drho^2 + e4 drho dtau (walls, with expansion)", d->w));
  PetscCall(SpamEOSOptionName(eos, "dense_wall_energy", opt, sizeof(opt)));
  PetscCall(PetscOptionsEList(opt, "e of a wall of prescribed T: inverse (kT(rho, e) = T exactly) or expansion (the seed's fit E/N(rho, T))", "SpamEOSCreate_Dense", DenseWallEnergies, 2, DenseWallEnergies[wall], &wall, NULL));
  d->wall = (DenseWallEnergy)wall;
  PetscOptionsHeadEnd();
  PetscFunctionReturn(0);
}

static PetscErrorCode DenseView(SpamEOS eos, PetscViewer viewer)
{
  const Dense *d = (const Dense *)eos->data;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "dense fluid (seed 8): eps %g, n0 %g, e0 %g; drho = rho/m - n0, de = m e/eps - e0, dtau = kT/eps - t0\n", (double)d->eps, (double)d->n0, (double)d->e0));
  PetscCall(PetscViewerASCIIPrintf(viewer, "PV/(N eps) = %g %+g drho %+g de %+g drho^2 %+g drho de\n", (double)d->p[0], (double)d->p[1], (double)d->p[2], (double)d->p[3], (double)d->p[4]));
  PetscCall(PetscViewerASCIIPrintf(viewer, "kT/eps = %g %+g drho %+g de %+g drho^2 %+g drho de\n", (double)d->t[0], (double)d->t[1], (double)d->t[2], (double)d->t[3], (double)d->t[4]));
  PetscCall(PetscViewerASCIIPrintf(viewer, "E/(N eps) = %g %+g drho %+g dtau %+g drho^2 %+g drho dtau\n", (double)d->w[0], (double)d->w[1], (double)d->w[2], (double)d->w[3], (double)d->w[4]));
  PetscCall(PetscViewerASCIIPrintf(viewer, "wall energy: %s\n", d->wall == DENSE_WALL_INVERSE ? "inverse of kT(rho, e), exact wall temperature" : "the seed's fit E/N(rho, T)"));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSCreate_Dense(SpamEOS eos)
{
  Dense          *d;
  const PetscReal p[5] = {5.0, 8.0, 2.5, 9.0, 2.0}, t[5] = {1.0, -1.0, 0.7, -0.8, -0.5}, w[5] = {1.443, 1.5, 1.5, 2.4, 1.2};

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  d->eps  = 1.0;
  d->n0   = 1.0;
  d->e0   = 1.443;
  d->wall = DENSE_WALL_INVERSE;
  for (PetscInt k = 0; k < 5; k++) {
    d->p[k] = p[k];
    d->t[k] = t[k];
    d->w[k] = w[k];
  }
  eos->data               = d;
  eos->energy_dependent   = PETSC_TRUE;
  eos->state              = DenseState;
  eos->derivatives        = DenseDerivatives;
  eos->sound2             = DenseSound2;
  eos->energy             = DenseEnergy;
  eos->ops.setfromoptions = DenseSetFromOptions;
  eos->ops.view           = DenseView;
  PetscFunctionReturn(0);
}
