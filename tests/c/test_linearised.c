/* The linearisations of the exact tangent dynamics (Lyapunov), each against a centred difference of what it
   linearises, away from the kernels' breakpoints (Monaghan's q = 1/2, the range q = 1), where the third
   derivatives jump:
     - w'' of lucy, cusp, monaghan in 1, 2, 3 dimensions against the difference of w';
     - phi'' of the quartic and kernel potentials against the difference of phi';
     - d(P/rho^2)/drho and d(P/rho^2)/de of ideal, isentropic, rho2m1 against the difference of the state;
     - the pure pair functions (interact/): SpamIactDensityJVP, SpamIactEulerRatesJVP, SpamIactPairForceJVP,
       SpamIactGradientsJVP, SpamIactPairDensityJVP (both means), SpamIactStressJVP, SpamIactTransportRatesJVP,
       in random directions of all their inputs (positions, velocities, P/rho^2, kT, rho, P, gradients, fluxes).
   The centred difference's own error is O(eps^2) + O(1e-16 / eps): with eps = 1e-5 relative each check asserts
   1e-7 relative to the size of the derivative. Prints the worst of each. */
#include <spam/impl/potentialimpl.h>
#include <spam/impl/eosimpl.h>
#include "interact/continuum.h"
#include "interact/md.h"
#include "interact/transport.h"

static const char help[] = "Linearised kernels, potentials, EOS and pair functions against finite differences.\n";

static PetscReal Rand(unsigned long long *s) /* in [-1, 1) */
{
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return 2.0 * (PetscReal)(*s >> 11) / 9007199254740992.0 - 1.0;
}

/* the inputs of one pair: x_i, x_j, v_i, v_j, and per member a, T, rho, P, gradients (dim^2 + dim), fluxes */
#define NIN (4 * SPAM_MAX_DIM + 2 * (4 + SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM + 6 + SPAM_MAX_DIM))
typedef struct {
  PetscReal xi[SPAM_MAX_DIM], xj[SPAM_MAX_DIM], vi[SPAM_MAX_DIM], vj[SPAM_MAX_DIM];
  PetscReal a[2], T[2], rho[2], P[2], g[2][SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM], S[2][6], q[2][SPAM_MAX_DIM];
} Pair;

static void Axpy(Pair *y, PetscReal s, const Pair *d, const Pair *x)
{
  const PetscReal *pd = (const PetscReal *)d, *px = (const PetscReal *)x;
  PetscReal       *py = (PetscReal *)y;
  for (size_t k = 0; k < sizeof(Pair) / sizeof(PetscReal); k++) py[k] = px[k] + s * pd[k];
}

/* every output of the pair functions at the inputs p (out[]), in a fixed order; n outputs */
static PetscInt Outputs(SpamKernel kern, PetscInt dim, const Pair *p, PetscInt mean, PetscReal out[])
{
  PetscReal dx[SPAM_MAX_DIM], r2 = 0.0, r, w, dw, f[SPAM_MAX_DIM], de, mech, heat, g[SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM], S[6], q[SPAM_MAX_DIM];
  PetscInt  n = 0, ng = dim * dim + dim, ns = dim * (dim + 1) / 2;

  for (PetscInt d = 0; d < dim; d++) {
    dx[d] = p->xi[d] - p->xj[d];
    r2 += dx[d] * dx[d];
  }
  r = PetscSqrtReal(r2);
  SpamKernelEvaluate(kern, r, &w, &dw);
  out[n++] = SpamIactDensity(0.7, w);
  SpamIactEulerRates(dim, 0.7, dx, dw / r, p->vi, p->vj, p->a[0], p->a[1], f, &de);
  for (PetscInt d = 0; d < dim; d++) out[n++] = f[d];
  out[n++] = de;
  SpamIactPairForce(dim, 1.3, dx, dw / r, f); /* phi = w */
  for (PetscInt d = 0; d < dim; d++) out[n++] = f[d];
  out[n++] = SpamIactPairDensity(mean, p->rho[0], p->rho[1]);
  SpamIactGradients(dim, 0.7, dx, dw / r, p->vi, p->vj, p->T[0], p->T[1], SpamIactPairDensity(mean, p->rho[0], p->rho[1]), g);
  for (PetscInt c = 0; c < ng; c++) out[n++] = g[c];
  SpamIactStress(dim, 0.3, 0.2, 0.5, p->rho[0], p->P[0], p->g[0], S, q);
  for (PetscInt c = 0; c < ns; c++) out[n++] = S[c];
  for (PetscInt d = 0; d < dim; d++) out[n++] = q[d];
  SpamIactTransportRates(dim, 0.7, dx, dw / r, p->vi, p->vj, p->S[0], p->S[1], p->q[0], p->q[1], f, &mech, &heat);
  for (PetscInt d = 0; d < dim; d++) out[n++] = f[d];
  out[n++] = mech;
  out[n++] = heat;
  return n;
}

/* the same outputs' linearisations in the direction d; grp[] says which function each output belongs to */
#define NGRP 7
static const char *const grpname[NGRP] = {"SpamIactDensityJVP", "SpamIactEulerRatesJVP", "SpamIactPairForceJVP", "SpamIactPairDensityJVP", "SpamIactGradientsJVP", "SpamIactStressJVP", "SpamIactTransportRatesJVP"};
/* outputs from the end of the previous group up to n belong to group g */
static void              Mark(PetscInt grp[], PetscInt g, PetscInt n, PetscInt unused)
{
  PetscInt k = n;
  (void)unused;
  while (k > 0 && grp[k - 1] < 0) grp[--k] = g;
}

static PetscInt Linear(SpamKernel kern, PetscInt dim, const Pair *p, const Pair *d, PetscInt mean, PetscReal out[], PetscInt grp[])
{
  PetscReal dx[SPAM_MAX_DIM], ddx[SPAM_MAX_DIM], ddv[SPAM_MAX_DIM], r2 = 0.0, r, w, dw, dwr, d2wr, f[SPAM_MAX_DIM], de, mech, heat, g[SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM], S[6], q[SPAM_MAX_DIM];
  PetscReal rhoij, drhoij;
  PetscInt  n = 0, ng = dim * dim + dim, ns = dim * (dim + 1) / 2;

  for (PetscInt c = 0; c < dim; c++) {
    dx[c]  = p->xi[c] - p->xj[c];
    ddx[c] = d->xi[c] - d->xj[c];
    ddv[c] = d->vi[c] - d->vj[c];
    r2 += dx[c] * dx[c];
  }
  r = PetscSqrtReal(r2);
  SpamKernelEvaluate(kern, r, &w, &dw);
  dwr      = dw / r;
  d2wr     = (SpamKernelSecond(kern, r) - dwr) / r2;
  out[n++] = SpamIactDensityJVP(dim, 0.7, dx, dwr, ddx);
  Mark(grp, 0, n, 0);
  SpamIactEulerRatesJVP(dim, 0.7, dx, dwr, d2wr, p->vi, p->vj, p->a[0], p->a[1], ddx, ddv, d->a[0], d->a[1], f, &de);
  for (PetscInt c = 0; c < dim; c++) out[n++] = f[c];
  out[n++] = de;
  Mark(grp, 1, n, 1);
  SpamIactPairForceJVP(dim, 1.3, dx, dwr, d2wr, ddx, f);
  for (PetscInt c = 0; c < dim; c++) out[n++] = f[c];
  Mark(grp, 2, n, 2);
  rhoij    = SpamIactPairDensity(mean, p->rho[0], p->rho[1]);
  drhoij   = SpamIactPairDensityJVP(mean, p->rho[0], p->rho[1], d->rho[0], d->rho[1]);
  out[n++] = drhoij;
  Mark(grp, 3, n, 3);
  SpamIactGradientsJVP(dim, 0.7, dx, dwr, d2wr, p->vi, p->vj, p->T[0], p->T[1], rhoij, ddx, ddv, d->T[0], d->T[1], drhoij, g);
  for (PetscInt c = 0; c < ng; c++) out[n++] = g[c];
  Mark(grp, 4, n, 4);
  SpamIactStressJVP(dim, 0.3, 0.2, 0.5, p->rho[0], p->P[0], p->g[0], d->g[0], d->rho[0], d->P[0], S, q);
  for (PetscInt c = 0; c < ns; c++) out[n++] = S[c];
  for (PetscInt c = 0; c < dim; c++) out[n++] = q[c];
  Mark(grp, 5, n, 5);
  SpamIactTransportRatesJVP(dim, 0.7, dx, dwr, d2wr, p->vi, p->vj, p->S[0], p->S[1], p->q[0], p->q[1], ddx, ddv, d->S[0], d->S[1], d->q[0], d->q[1], f, &mech, &heat);
  for (PetscInt c = 0; c < dim; c++) out[n++] = f[c];
  out[n++] = mech;
  out[n++] = heat;
  Mark(grp, 6, n, 6);
  return n;
}

static PetscErrorCode Check(const char *what, PetscReal err, PetscReal tol)
{
  PetscFunctionBeginUser;
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%-44s worst relative difference %.3g (tolerance %.g)\n", what, (double)err, (double)tol));
  PetscCheck(err <= tol, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "%s: relative difference %g above %g", what, (double)err, (double)tol);
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  const char        *kernels[3] = {"lucy", "cusp", "monaghan"}, *eoses[3] = {"ideal", "isentropic", "rho2m1"}, *pots[2] = {"quartic", "kernel"};
  const PetscReal    h = 1.5, tol = 1e-7;
  PetscReal          wk = 0.0, wp = 0.0, we = 0.0, wg[NGRP] = {0};
  unsigned long long seed = 12345;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  /* w'' against the difference of w', on a grid away from q = 1/2 and q = 1 */
  for (PetscInt t = 0; t < 3; t++)
    for (PetscInt dim = 1; dim <= 3; dim++) {
      SpamKernel k;
      PetscReal  scale = 0.0, err = 0.0, eps = 1e-5 * h;
      PetscCall(SpamKernelCreate(kernels[t], dim, h, &k));
      for (PetscInt i = 1; i < 100; i++) scale = PetscMax(scale, PetscAbsReal(SpamKernelSecond(k, i * h / 100.0)));
      for (PetscInt i = 1; i < 98; i++) {
        PetscReal r = i * h / 100.0, w, dwp, dwm;
        if (PetscAbsReal(r / h - 0.5) < 0.02) continue;
        SpamKernelEvaluate(k, r + eps, &w, &dwp);
        SpamKernelEvaluate(k, r - eps, &w, &dwm);
        err = PetscMax(err, PetscAbsReal(SpamKernelSecond(k, r) - (dwp - dwm) / (2.0 * eps)) / scale);
      }
      wk = PetscMax(wk, err);
      PetscCall(SpamKernelDestroy(&k));
    }
  PetscCall(Check("kernels' w'' (lucy, cusp, monaghan; 1-3 D)", wk, tol));

  /* phi'' against the difference of phi' */
  for (PetscInt t = 0; t < 2; t++) {
    SpamKernel    k;
    SpamPotential p;
    PetscReal     scale = 0.0, err = 0.0, eps = 1e-5 * h;
    PetscCall(SpamKernelCreate("lucy", 2, h, &k));
    PetscCall(SpamPotentialCreate(pots[t], "spam_potential_", &p));
    p->eps   = 0.8;
    p->sigma = h;
    PetscCall(SpamPotentialSetUp(p, k));
    PetscCheck(p->second, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "-spam_potential %s has no second derivative", pots[t]);
    for (PetscInt i = 1; i < 100; i++) scale = PetscMax(scale, PetscAbsReal(p->second(p, i * h / 100.0)));
    for (PetscInt i = 1; i < 98; i++) {
      PetscReal r = i * h / 100.0, phi, dp, dm;
      p->eval(p, r + eps, &phi, &dp);
      p->eval(p, r - eps, &phi, &dm);
      err = PetscMax(err, PetscAbsReal(p->second(p, r) - (dp - dm) / (2.0 * eps)) / scale);
    }
    wp = PetscMax(wp, err);
    PetscCall(SpamPotentialDestroy(&p));
    PetscCall(SpamKernelDestroy(&k));
  }
  PetscCall(Check("potentials' phi'' (quartic, kernel)", wp, tol));

  /* d(P/rho^2) against the difference of the state */
  for (PetscInt t = 0; t < 3; t++) {
    SpamEOS eos;
    PetscCall(SpamEOSCreate(eoses[t], "spam_eos_", 1.0, &eos));
    PetscCheck(eos->linear, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "-spam_eos %s has no linear function", eoses[t]);
    for (PetscInt i = 0; i < 5; i++)
      for (PetscInt j = 0; j < 5; j++) {
        PetscReal rho = 0.5 + 0.3 * i, e = 0.05 + 0.4 * j, ar, ae, ap, am, P, T, er = 1e-5 * rho, ee = 1e-5 * e, fr, fe, s;
        eos->linear(eos, rho, e, &ar, &ae);
        (void)eos->state(eos, rho + er, e, &ap, &P, &T);
        (void)eos->state(eos, rho - er, e, &am, &P, &T);
        fr = (ap - am) / (2.0 * er);
        (void)eos->state(eos, rho, e + ee, &ap, &P, &T);
        (void)eos->state(eos, rho, e - ee, &am, &P, &T);
        fe = (ap - am) / (2.0 * ee);
        s  = PetscAbsReal(fr) + PetscAbsReal(fe);
        we = PetscMax(we, s > 0.0 ? (PetscAbsReal(ar - fr) + PetscAbsReal(ae - fe)) / s : PetscAbsReal(ar) + PetscAbsReal(ae));
      }
    PetscCall(SpamEOSDestroy(&eos));
  }
  PetscCall(Check("EOS d(P/rho^2) (ideal, isentropic, rho2m1)", we, tol));

  /* the pair functions in random directions of all their inputs, pairs at r/h in [0.2, 0.9] off 1/2 */
  for (PetscInt t = 0; t < 3; t++)
    for (PetscInt dim = 1; dim <= 3; dim++) {
      SpamKernel k;
      PetscCall(SpamKernelCreate(kernels[t], dim, h, &k));
      for (PetscInt trial = 0; trial < 40; trial++) {
        Pair       p, d, pp, pm;
        PetscReal  lin[128], op[128], om[128], r = 0.0, eps = 1e-5, num[NGRP] = {0}, den[NGRP] = {0};
        PetscInt   n, mean = trial % 2, grp[128];
        PetscReal *pr = (PetscReal *)&p, *dr = (PetscReal *)&d;
        for (size_t c = 0; c < sizeof(Pair) / sizeof(PetscReal); c++) {
          pr[c] = Rand(&seed);
          dr[c] = Rand(&seed);
        }
        for (PetscInt c = 0; c < 2; c++) { /* positive densities, temperatures and pressures */
          p.rho[c] = 1.0 + 0.5 * p.rho[c];
          p.T[c]   = 1.0 + 0.5 * p.T[c];
          p.P[c]   = 1.0 + 0.5 * p.P[c];
        }
        do { /* a separation off the breakpoints */
          r = 0.0;
          for (PetscInt c = 0; c < dim; c++) {
            p.xj[c] = p.xi[c] + h * 0.5 * Rand(&seed);
            r += PetscSqr(p.xi[c] - p.xj[c]);
          }
          r = PetscSqrtReal(r) / h;
        } while (r < 0.2 || r > 0.9 || PetscAbsReal(r - 0.5) < 0.03);
        for (PetscInt c = 0; c < 128; c++) grp[c] = -1;
        n = Linear(k, dim, &p, &d, mean, lin, grp);
        Axpy(&pp, eps, &d, &p);
        Axpy(&pm, -eps, &d, &p);
        (void)Outputs(k, dim, &pp, mean, op);
        (void)Outputs(k, dim, &pm, mean, om);
        for (PetscInt c = 0; c < n; c++) {
          num[grp[c]] += PetscSqr(lin[c] - (op[c] - om[c]) / (2.0 * eps));
          den[grp[c]] += PetscSqr(lin[c]);
        }
        for (PetscInt g = 0; g < NGRP; g++) {
          PetscCheck(den[g] > 0.0, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%s gave a zero linearisation", grpname[g]);
          wg[g] = PetscMax(wg[g], PetscSqrtReal(num[g] / den[g]));
        }
      }
      PetscCall(SpamKernelDestroy(&k));
    }
  for (PetscInt g = 0; g < NGRP; g++) PetscCall(Check(grpname[g], wg[g], tol));
  PetscCall(PetscFinalize());
  return 0;
}
