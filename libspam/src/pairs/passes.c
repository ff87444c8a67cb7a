/* The pass driver: the pair table of the current stage, then the passes in order
     1. density (and, through the EOS, pressure and temperature), refreshed on ghosts
     2. velocity and temperature gradients, stresses, heat flux (viscous or conducting scenes only)
     3. accelerations and energy rates
   each as reset, accumulate over pairs, finalize. Pairs with an atom use the pair potential; pairs of
   two smoothed particles (fluid or wall) the continuum equations. */
#include <spam/impl/simimpl.h>
#include "../interact/continuum.h"
#include "../interact/md.h"
#include "../interact/transport.h"
#include "../interact/body.h"
#include "../interact/artvisc.h"

static inline PetscBool PairIsMD(const PetscInt *type, PetscInt i, PetscInt j)
{
  return (PetscBool)(type[i] == SPAM_TYPE_ATOM || type[j] == SPAM_TYPE_ATOM);
}

/* r_i - r_j from the records, by the same operations as the fill, so the same bits: the table keeps no
   separations (the records of j are read for v_j anyway, and x_j shares their cache line). */
static inline void PairSeparation(PetscInt dim, PetscInt nvar, const PetscReal x[], PetscInt i, PetscInt j, PetscReal dx[])
{
  for (PetscInt d = 0; d < dim; d++) dx[d] = x[i * nvar + d] - x[j * nvar + d];
}

/* |r_ij|, by the same operations as the fill. */
static inline PetscReal PairDistance(PetscInt dim, const PetscReal dx[])
{
  PetscReal r2 = 0.0;
  for (PetscInt d = 0; d < dim; d++) r2 += dx[d] * dx[d];
  return PetscSqrtReal(r2);
}

/* One list's pairs within range: geometry, weight function, and (for pass 1) the density sums. Written for
   a constant dim, so that each call below is compiled with its dimension's loops unrolled. */
static inline PetscInt FillList(SpamSim sim, const PetscInt dim, const PetscInt *start, const PetscInt *nbr, PetscBool sym, PetscBool density, PetscInt k)
{
  SpamPairTable   *pt   = &sim->pairs;
  const PetscInt   nvar = 2 * dim + 1, n = sim->nown;
  const PetscReal  rc2 = sim->rcut * sim->rcut, m = sim->mass, *x = sim->rec;
  PetscReal       *aux  = sim->aux;
  const SpamKernel kern = sim->kernel;

  for (PetscInt i = 0; i < n; i++) {
    const PetscReal *xi   = &x[i * nvar];
    PetscReal        rhoi = 0.0;
    for (PetscInt q = start[i]; q < start[i + 1]; q++) {
      PetscInt         j  = nbr[q];
      const PetscReal *xj = &x[j * nvar];
      PetscReal        r2 = 0.0, dx[SPAM_MAX_DIM], w, dw, r;
      for (PetscInt d = 0; d < dim; d++) {
        dx[d] = xi[d] - xj[d];
        r2 += dx[d] * dx[d];
      }
      /* every candidate is evaluated and written, and counted only if in range: no unpredictable branch */
      r = PetscSqrtReal(r2);
      SpamKernelEvaluateClamped(kern, r, &w, &dw);
      pt->i[k]   = i;
      pt->j[k]   = j;
      pt->dwr[k] = dw / r;
      if (density) {
        PetscReal c = SpamIactDensity(m, w); /* zero out of range */
        rhoi += c;
        if (sym) aux[j * SPAM_NAUX + SPAM_AUX_RHO] += c;
      }
      k += (PetscInt)(r2 < rc2);
    }
    if (density) aux[i * SPAM_NAUX + SPAM_AUX_RHO] += rhoi;
  }
  return k;
}

/* The pair table of the current stage (pairs within the interaction range), and with density = true the
   density sums of pass 1 in the same sweep: rho_i = m sum_j w_ij, self included. */
PetscErrorCode SpamPairTableFill(SpamSim sim, PetscBool density)
{
  SpamNeighbors *nb  = &sim->nbr;
  SpamPairTable *pt  = &sim->pairs;
  PetscInt       dim = sim->dim, k = 0;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(density ? SPAM_PassDensity : SPAM_PairTable, 0, 0, 0, 0));
  if (density) {
    PetscReal w0, dw0;
    SpamKernelEvaluate(sim->kernel, 0.0, &w0, &dw0);
    for (PetscInt i = 0; i < sim->nown; i++) sim->aux[i * SPAM_NAUX + SPAM_AUX_RHO] = SpamIactDensity(sim->mass, w0);
  }
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    PetscBool       sym = pass ? PETSC_FALSE : PETSC_TRUE;
    if (dim == 2) k = FillList(sim, 2, start, nbr, sym, density, k);
    else if (dim == 3) k = FillList(sim, 3, start, nbr, sym, density, k);
    else k = FillList(sim, 1, start, nbr, sym, density, k);
    if (!pass) pt->nsym = k;
  }
  pt->npairs = k;
  PetscCall(PetscLogEventEnd(density ? SPAM_PassDensity : SPAM_PairTable, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Pass 1, after the density sums of SpamPairTableFill: P/rho^2, P, T and the sound speed c from the EOS,
   refreshed on ghosts. */
PetscErrorCode SpamPassDensity(SpamSim sim)
{
  PetscInt   n = sim->nown, nvar = sim->nvar, dim = sim->dim;
  PetscReal *aux = sim->aux;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_PassDensity, 0, 0, 0, 0));
  sim->stage_c2max  = 0.0;
  sim->stage_rhomin = PETSC_MAX_REAL;
  for (PetscInt i = 0; i < n; i++) {
    PetscReal *a = &aux[i * SPAM_NAUX], e = sim->rec[i * nvar + SPAM_E(dim)], c2;
    (void)sim->eos->state(sim->eos, a[SPAM_AUX_RHO], e, &a[SPAM_AUX_PRHO2], &a[SPAM_AUX_P], &a[SPAM_AUX_T]);
    c2            = SpamEOSSound2(sim->eos, a[SPAM_AUX_RHO], e);
    a[SPAM_AUX_C] = PetscSqrtReal(PetscMax(c2, 0.0));
    if (sim->ptype[i] != SPAM_TYPE_FLUID) continue;
    sim->stage_c2max  = PetscMax(sim->stage_c2max, c2);
    sim->stage_rhomin = PetscMin(sim->stage_rhomin, a[SPAM_AUX_RHO]);
  }
  PetscCall(PetscLogEventEnd(SPAM_PassDensity, 0, 0, 0, 0));
  PetscCall(SpamHaloRefreshAux(sim));
  PetscFunctionReturn(0);
}

/* Pass 2 (viscous or conducting scenes): velocity and temperature gradients of every owned particle, then
   its stress and heat flux (divided by rho^2), refreshed on ghosts. */
PetscErrorCode SpamPassGradients(SpamSim sim)
{
  SpamPairTable   *pt = &sim->pairs;
  PetscInt         n = sim->nown, nvar = sim->nvar, dim = sim->dim, ng = dim * dim + dim, nf = sim->nflux;
  const PetscReal *x = sim->rec, *aux = sim->aux;
  PetscReal       *grad = sim->grad, m = sim->mass;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_PassGradients, 0, 0, 0, 0));
  PetscCall(PetscArrayzero(grad, n * ng));
  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt  i = pt->i[k], j = pt->j[k];
    PetscReal g[SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM], rhoij, dx[SPAM_MAX_DIM];
    if (PairIsMD(sim->ptype, i, j)) continue;
    PairSeparation(dim, nvar, x, i, j, dx);
    rhoij = SpamIactPairDensity(sim->rho_mean, aux[i * SPAM_NAUX + SPAM_AUX_RHO], aux[j * SPAM_NAUX + SPAM_AUX_RHO]);
    SpamIactGradients(dim, m, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_T], aux[j * SPAM_NAUX + SPAM_AUX_T], rhoij, g);
    for (PetscInt c = 0; c < ng; c++) grad[i * ng + c] += g[c];
    if (k < pt->nsym)
      for (PetscInt c = 0; c < ng; c++) grad[j * ng + c] += g[c];
  }
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal *a = &aux[i * SPAM_NAUX];
    SpamIactStress(dim, sim->eta, sim->eta_v, sim->kappa, a[SPAM_AUX_RHO], a[SPAM_AUX_P], &grad[i * ng], &sim->flux[i * nf], &sim->flux[i * nf + sim->nsig]);
  }
  PetscCall(PetscLogEventEnd(SPAM_PassGradients, 0, 0, 0, 0));
  PetscCall(SpamHaloRefreshFlux(sim));
  PetscFunctionReturn(0);
}

/* The pair sums of pass 3 for a constant dim (compiled once per dimension, loops unrolled). */
static inline void RatesPairs(SpamSim sim, const PetscInt dim, PetscReal F[])
{
  SpamPairTable   *pt   = &sim->pairs;
  const PetscInt   nvar = 2 * dim + 1, bs = sim->nstate, nf = sim->nflux, nsig = sim->nsig;
  const PetscReal *x = sim->rec, *aux = sim->aux, m = sim->mass, invm = 1.0 / sim->mass;
  const PetscInt  *type  = sim->ptype;
  const PetscBool  atoms = sim->has_atoms, transport = sim->transport, artvisc = sim->artvisc;

  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt  i = pt->i[k], j = pt->j[k];
    PetscReal dx[SPAM_MAX_DIM], f[SPAM_MAX_DIM], de = 0.0, heat = 0.0;

    PairSeparation(dim, nvar, x, i, j, dx);
    if (atoms && PairIsMD(type, i, j)) {
      PetscReal phi, dphi, r = PairDistance(dim, dx);
      sim->potential->eval(sim->potential, r, &phi, &dphi);
      SpamIactPairForce(dim, invm, dx, dphi / r, f);
    } else if (transport) {
      const PetscReal *fli = &sim->flux[i * nf], *flj = &sim->flux[j * nf];
      SpamIactTransportRates(dim, m, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], fli, flj, fli + nsig, flj + nsig, f, &de, &heat);
    } else {
      SpamIactEulerRates(dim, m, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_PRHO2], aux[j * SPAM_NAUX + SPAM_AUX_PRHO2], f, &de);
      /* Monaghan's artificial viscosity (-spam_artvisc_alpha, _beta): per particle it needs rho and c, on ghosts too */
      if (artvisc) {
        const PetscReal *ai = &aux[i * SPAM_NAUX], *aj = &aux[j * SPAM_NAUX];
        PetscReal        fav[SPAM_MAX_DIM], deav;
        SpamIactArtViscRates(dim, m, sim->artvisc_alpha, sim->artvisc_beta, sim->h, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], ai[SPAM_AUX_C], aj[SPAM_AUX_C], ai[SPAM_AUX_RHO], aj[SPAM_AUX_RHO], fav, &deav);
        for (PetscInt d = 0; d < dim; d++) f[d] += fav[d];
        de += deav;
      }
    }
    for (PetscInt d = 0; d < dim; d++) F[i * bs + SPAM_V(dim) + d] += f[d];
    F[i * bs + SPAM_E(dim)] += de + heat;
    if (k < pt->nsym) {
      for (PetscInt d = 0; d < dim; d++) F[j * bs + SPAM_V(dim) + d] -= f[d];
      F[j * bs + SPAM_E(dim)] += de - heat;
    }
  }
}

/* Pass 3: dx/dt, dv/dt, de/dt into the state-shaped array F, and the ledger rates of scenes with walls. */
PetscErrorCode SpamPassRates(SpamSim sim, PetscReal F[])
{
  PetscInt         n = sim->nown, nvar = sim->nvar, bs = sim->nstate, dim = sim->dim, nf = sim->nflux;
  const PetscReal *x = sim->rec, *aux = sim->aux;
  const PetscInt  *type = sim->ptype;
  PetscReal        m    = sim->mass;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_PassRates, 0, 0, 0, 0));
  for (PetscInt i = 0; i < n; i++) {
    PetscReal *fi = &F[i * bs];
    for (PetscInt d = 0; d < dim; d++) {
      fi[SPAM_X(dim) + d] = x[i * nvar + SPAM_V(dim) + d];
      fi[SPAM_V(dim) + d] = 0.0;
    }
    fi[SPAM_E(dim)] = 0.0;
  }
  if (dim == 2) RatesPairs(sim, 2, F);
  else if (dim == 3) RatesPairs(sim, 3, F);
  else RatesPairs(sim, 1, F);
  /* walls keep their prescribed velocity and energy, and book what they would have received; atoms carry
     no internal energy; smoothed particles book sigma_xy */
  for (PetscInt i = 0; i < n; i++) {
    PetscReal *fi = &F[i * bs], *li = &F[i * bs + nvar];
    if (sim->nledger) {
      for (PetscInt c = 0; c < sim->nledger; c++) li[c] = 0.0;
      if (type[i] == SPAM_TYPE_WALL) {
        li[SPAM_LEDGER_HEAT(dim)] = m * fi[SPAM_E(dim)];
        for (PetscInt d = 0; d < dim; d++) li[SPAM_LEDGER_IMPULSE(dim) + d] = m * fi[SPAM_V(dim) + d];
      } else if (type[i] == SPAM_TYPE_FLUID && dim > 1) {
        li[SPAM_LEDGER_SXY(dim)] = sim->transport ? sim->flux[i * nf + SpamSymIndex(dim, 0, 1)] * PetscSqr(aux[i * SPAM_NAUX + SPAM_AUX_RHO]) : 0.0;
      }
    }
    if (type[i] == SPAM_TYPE_WALL) {
      for (PetscInt d = 0; d < dim; d++) fi[SPAM_V(dim) + d] = 0.0;
      fi[SPAM_E(dim)] = 0.0;
      continue;
    }
    if (type[i] == SPAM_TYPE_ATOM) fi[SPAM_E(dim)] = 0.0;
    if (sim->has_gravity) SpamIactBodyAcceleration(dim, sim->gravity, &fi[SPAM_V(dim)]); /* after the walls booked the pair forces */
  }
  PetscCall(PetscLogEventEnd(SPAM_PassRates, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* The potential energy of the pairs with an atom, phi/2 to each member; returns this rank's sum. */
PetscErrorCode SpamPassPotential(SpamSim sim, PetscReal *epot)
{
  SpamPairTable *pt  = &sim->pairs;
  PetscReal      sum = 0.0;

  PetscFunctionBegin;
  for (PetscInt i = 0; i < sim->nown; i++) sim->epot[i] = 0.0;
  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt  i = pt->i[k], j = pt->j[k];
    PetscReal phi, dphi, s, dx[SPAM_MAX_DIM];
    if (!PairIsMD(sim->ptype, i, j)) continue;
    PairSeparation(sim->dim, sim->nvar, sim->rec, i, j, dx);
    sim->potential->eval(sim->potential, PairDistance(sim->dim, dx), &phi, &dphi);
    s = SpamIactPotentialShare(phi);
    sim->epot[i] += s;
    sum += s;
    if (k < pt->nsym) {
      sim->epot[j] += s;
      sum += s;
    }
  }
  *epot = sum;
  PetscFunctionReturn(0);
}
