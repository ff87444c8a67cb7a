/* The pair passes, each as reset, accumulate over pairs, finalize:
     1. density (and, through the EOS, pressure and temperature)
     2. velocity and temperature gradients, stresses, heat flux (viscous or conducting scenes only)
     3. accelerations and energy rates
   The pair kind of each pair comes from the rule table (termimpl.h): where a pass gives every pair present
   the same kind, its loop is instantiated for that kind and looks nothing up. Passes compute only: the
   sequencer (model/pipeline.c) orders them and refreshes the ghosts between them. */
#include <spam/impl/simimpl.h>
#include "../interact/continuum.h"
#include "../interact/md.h"
#include "../interact/transport.h"
#include "../interact/body.h"
#include "../interact/artvisc.h"

/* The pass's kind for the pair (i, j): fixed >= 0 where the pass is uniform, else the table's. */
static inline PetscInt PairKind(const SpamRuleTable *rt, SpamPass pass, PetscInt fixed, const PetscInt *type, PetscInt i, PetscInt j)
{
  return fixed >= 0 ? fixed : (PetscInt)rt->kind[pass][type[i]][type[j]];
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
static inline PetscInt FillList(SpamSim sim, const PetscInt dim, const PetscInt *start, const PetscInt *nbr, PetscBool sym, PetscBool density, PetscInt fixed, PetscInt k)
{
  SpamPairTable   *pt   = &sim->stage.pairs;
  const PetscInt   nvar = 2 * dim + 1, n = sim->nown;
  const PetscReal  rc2 = sim->model.rcut * sim->model.rcut, m = sim->model.mass, *x = sim->stage.rec, *tm = sim->model.type_mass;
  PetscReal       *aux   = sim->stage.aux;
  const SpamKernel kern  = sim->model.kernel;
  const PetscBool  typed = sim->model.mass_typed;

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
      if (density && PairKind(&sim->model.rules, SPAM_PASS_DENSITY, fixed, sim->stage.ptype, i, j) == SPAM_PAIR_DENSITY) {
        if (typed) { /* rho_i += m_j w_ij, rho_j += m_i w_ij */
          rhoi += SpamIactDensity(tm[sim->stage.ptype[j]], w);
          if (sym) aux[j * SPAM_NAUX + SPAM_AUX_RHO] += SpamIactDensity(tm[sim->stage.ptype[i]], w);
        } else {
          PetscReal c = SpamIactDensity(m, w); /* zero out of range */
          rhoi += c;
          if (sym) aux[j * SPAM_NAUX + SPAM_AUX_RHO] += c;
        }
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
  SpamPairTable *pt  = &sim->stage.pairs;
  PetscInt       dim = sim->model.dim, k = 0;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(density ? SPAM_PassDensity : SPAM_PairTable, 0, 0, 0, 0));
  if (density) {
    PetscReal w0, dw0;
    SpamKernelEvaluate(sim->model.kernel, 0.0, &w0, &dw0);
    for (PetscInt i = 0; i < sim->nown; i++) sim->stage.aux[i * SPAM_NAUX + SPAM_AUX_RHO] = SpamIactDensity(sim->model.mass_typed ? sim->model.type_mass[sim->stage.ptype[i]] : sim->model.mass, w0);
  }
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    PetscBool       sym = pass ? PETSC_FALSE : PETSC_TRUE;
    /* the default rule sums every pair: that loop is instantiated without the lookup */
    if (sim->model.rules.uniform[SPAM_PASS_DENSITY] == SPAM_PAIR_DENSITY) {
      if (dim == 2) k = FillList(sim, 2, start, nbr, sym, density, SPAM_PAIR_DENSITY, k);
      else if (dim == 3) k = FillList(sim, 3, start, nbr, sym, density, SPAM_PAIR_DENSITY, k);
      else k = FillList(sim, 1, start, nbr, sym, density, SPAM_PAIR_DENSITY, k);
    } else {
      if (dim == 2) k = FillList(sim, 2, start, nbr, sym, density, -1, k);
      else if (dim == 3) k = FillList(sim, 3, start, nbr, sym, density, -1, k);
      else k = FillList(sim, 1, start, nbr, sym, density, -1, k);
    }
    if (!pass) pt->nsym = k;
  }
  pt->npairs = k;
  PetscCall(PetscLogEventEnd(density ? SPAM_PassDensity : SPAM_PairTable, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Pass 1, after the density sums of SpamPairTableFill: P/rho^2, P, T from the EOS; the states the EOS cannot
   hold are counted (stage_eos_invalid) and the first such particle is remembered. */
PetscErrorCode SpamPassDensity(SpamSim sim)
{
  PetscInt   n = sim->nown, nvar = sim->nvar, dim = sim->model.dim;
  PetscReal *aux = sim->stage.aux;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_PassDensity, 0, 0, 0, 0));
  sim->stage.c2max       = 0.0;
  sim->stage.rhomin      = PETSC_MAX_REAL;
  sim->stage.eos_invalid = 0;
  for (PetscInt i = 0; i < n; i++) {
    PetscReal *a = &aux[i * SPAM_NAUX], e = sim->stage.rec[i * nvar + SPAM_E(dim)];
    if (!sim->model.eos->state(sim->model.eos, a[SPAM_AUX_RHO], e, &a[SPAM_AUX_PRHO2], &a[SPAM_AUX_P], &a[SPAM_AUX_T]) && SpamTypeClass(sim, sim->stage.ptype[i]) == SPAM_TYPE_FLUID) {
      if (!sim->stage.eos_invalid++) {
        sim->stage.eos_invalid_index = i;
        sim->stage.eos_invalid_rho   = a[SPAM_AUX_RHO];
        sim->stage.eos_invalid_e     = e;
      }
    }
    if (SpamTypeClass(sim, sim->stage.ptype[i]) != SPAM_TYPE_FLUID) continue;
    sim->stage.c2max  = PetscMax(sim->stage.c2max, SpamEOSSound2(sim->model.eos, a[SPAM_AUX_RHO], e));
    sim->stage.rhomin = PetscMin(sim->stage.rhomin, a[SPAM_AUX_RHO]);
  }
  PetscCall(PetscLogEventEnd(SPAM_PassDensity, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Pass 2 (viscous or conducting scenes): velocity and temperature gradients of every owned particle, then
   its stress and heat flux (divided by rho^2). */
static inline void GradientPairs(SpamSim sim, PetscInt fixed)
{
  SpamPairTable   *pt = &sim->stage.pairs;
  PetscInt         n = sim->nown, nvar = sim->nvar, dim = sim->model.dim, ng = dim * dim + dim, nf = sim->model.nflux;
  const PetscReal *x = sim->stage.rec, *aux = sim->stage.aux;
  PetscReal       *grad = sim->stage.grad, m = sim->model.mass;
  const PetscReal *tm    = sim->model.type_mass;
  const PetscBool  typed = sim->model.mass_typed;

  (void)n;
  (void)nf;
  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt  i = pt->i[k], j = pt->j[k];
    PetscReal g[SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM], rhoij, dx[SPAM_MAX_DIM];
    if (PairKind(&sim->model.rules, SPAM_PASS_GRADIENTS, fixed, sim->stage.ptype, i, j) != SPAM_PAIR_GRADIENT) continue;
    PairSeparation(dim, nvar, x, i, j, dx);
    rhoij = SpamIactPairDensity(sim->model.rho_mean, aux[i * SPAM_NAUX + SPAM_AUX_RHO], aux[j * SPAM_NAUX + SPAM_AUX_RHO]);
    /* i's sum takes m_j, j's m_i */
    SpamIactGradients(dim, typed ? tm[sim->stage.ptype[j]] : m, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_T], aux[j * SPAM_NAUX + SPAM_AUX_T], rhoij, g);
    for (PetscInt c = 0; c < ng; c++) grad[i * ng + c] += g[c];
    if (k < pt->nsym) {
      if (typed) SpamIactGradients(dim, tm[sim->stage.ptype[i]], dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_T], aux[j * SPAM_NAUX + SPAM_AUX_T], rhoij, g);
      for (PetscInt c = 0; c < ng; c++) grad[j * ng + c] += g[c];
    }
  }
}

PetscErrorCode SpamPassGradients(SpamSim sim)
{
  PetscInt         n = sim->nown, dim = sim->model.dim, ng = dim * dim + dim, nf = sim->model.nflux;
  const PetscReal *aux  = sim->stage.aux;
  PetscReal       *grad = sim->stage.grad;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_PassGradients, 0, 0, 0, 0));
  PetscCall(PetscArrayzero(grad, n * ng));
  if (sim->model.rules.uniform[SPAM_PASS_GRADIENTS] == SPAM_PAIR_GRADIENT) GradientPairs(sim, SPAM_PAIR_GRADIENT);
  else GradientPairs(sim, -1);
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal *a = &aux[i * SPAM_NAUX];
    SpamIactStress(dim, sim->model.eta, sim->model.eta_v, sim->model.kappa, a[SPAM_AUX_RHO], a[SPAM_AUX_P], &grad[i * ng], &sim->stage.flux[i * nf], &sim->stage.flux[i * nf + sim->model.nsig]);
  }
  PetscCall(PetscLogEventEnd(SPAM_PassGradients, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* One pair's rates on one member: f to its dv/dt, de and heat to its de/dt, for the member of mass m_self
   whose partner has mass m_other (both sim->mass with one mass). The continuum forms take the partner's mass,
   MD the member's own (a = F / m_i); continuum.h states the equations. */
static inline void PairRates(SpamSim sim, const PetscInt dim, PetscInt kind, PetscInt k, PetscInt i, PetscInt j, const PetscReal dx[], PetscReal m_other, PetscReal invm_self, PetscReal f[], PetscReal *de, PetscReal *heat)
{
  SpamPairTable   *pt   = &sim->stage.pairs;
  const PetscInt   nvar = 2 * dim + 1, nf = sim->model.nflux, nsig = sim->model.nsig;
  const PetscReal *x = sim->stage.rec, *aux = sim->stage.aux;

  if (kind == SPAM_PAIR_MD) {
    PetscReal     phi, dphi, r = PairDistance(dim, dx);
    SpamPotential pot = SpamPairPotential(sim, sim->stage.ptype[i], sim->stage.ptype[j]); /* -spam_potential unless the pair has its own */
    pot->eval(pot, r, &phi, &dphi);
    SpamIactPairForce(dim, invm_self, dx, dphi / r, f);
  } else if (sim->model.transport) {
    const PetscReal *fli = &sim->stage.flux[i * nf], *flj = &sim->stage.flux[j * nf];
    SpamIactTransportRates(dim, m_other, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], fli, flj, fli + nsig, flj + nsig, f, de, heat);
  } else {
    SpamIactEulerRates(dim, m_other, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_PRHO2], aux[j * SPAM_NAUX + SPAM_AUX_PRHO2], f, de);
    /* Monaghan's artificial viscosity (-spam_artvisc_alpha, _beta): per particle it needs rho and c, on ghosts too */
    if (sim->model.aux_c >= 0) {
      const PetscReal *ai = &aux[i * SPAM_NAUX], *aj = &aux[j * SPAM_NAUX], *xaux = sim->stage.xaux;
      const PetscInt   nx = sim->model.nxaux, ac = sim->model.aux_c;
      PetscReal        fav[SPAM_MAX_DIM], deav;
      SpamIactArtViscRates(dim, m_other, sim->model.artvisc_alpha, sim->model.artvisc_beta, sim->model.h, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], xaux[i * nx + ac], xaux[j * nx + ac], ai[SPAM_AUX_RHO], aj[SPAM_AUX_RHO], fav, &deav);
      for (PetscInt d = 0; d < dim; d++) f[d] += fav[d];
      *de += deav;
    }
  }
}

/* The pair sums of pass 3 for a constant dim (compiled once per dimension, loops unrolled). With one mass a
   pair's rates are formed once, f to i and -f to j; with masses by type, once for each member. */
static inline void RatesPairs(SpamSim sim, const PetscInt dim, const PetscInt fixed, PetscReal F[])
{
  SpamPairTable   *pt   = &sim->stage.pairs;
  const PetscInt   nvar = 2 * dim + 1, bs = sim->nstate;
  const PetscReal *x = sim->stage.rec, m = sim->model.mass, invm = 1.0 / sim->model.mass, *tm = sim->model.type_mass;
  const PetscInt  *type  = sim->stage.ptype;
  const PetscBool  typed = sim->model.mass_typed;
  PetscReal        invtm[SPAM_MAX_TYPES];

  for (PetscInt t = 0; t < sim->model.rules.ntypes; t++) invtm[t] = 1.0 / tm[t];
  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt  i = pt->i[k], j = pt->j[k], kind      = PairKind(&sim->model.rules, SPAM_PASS_RATES, fixed, type, i, j);
    PetscReal dx[SPAM_MAX_DIM], f[SPAM_MAX_DIM], de = 0.0, heat = 0.0;

    if (kind == SPAM_PAIR_NONE) continue;
    PairSeparation(dim, nvar, x, i, j, dx);
    PairRates(sim, dim, kind, k, i, j, dx, typed ? tm[type[j]] : m, typed ? invtm[type[i]] : invm, f, &de, &heat);
    for (PetscInt d = 0; d < dim; d++) F[i * bs + SPAM_V(dim) + d] += f[d];
    F[i * bs + SPAM_E(dim)] += de + heat;
    if (k < pt->nsym) {
      if (typed) {
        de   = 0.0;
        heat = 0.0;
        PairRates(sim, dim, kind, k, i, j, dx, tm[type[i]], invtm[type[j]], f, &de, &heat);
      }
      for (PetscInt d = 0; d < dim; d++) F[j * bs + SPAM_V(dim) + d] -= f[d];
      F[j * bs + SPAM_E(dim)] += de - heat;
    }
  }
}

/* Pass 3: dx/dt = v, and the pair sums of dv/dt and de/dt into the state-shaped array F; the per-particle
   parts of the terms (walls, body forces) follow in the sequencer. */
PetscErrorCode SpamPassRates(SpamSim sim, PetscReal F[])
{
  PetscInt         n = sim->nown, nvar = sim->nvar, bs = sim->nstate, dim = sim->model.dim, uni = sim->model.rules.uniform[SPAM_PASS_RATES];
  const PetscReal *x = sim->stage.rec;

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
  if (uni == SPAM_PAIR_CONTINUUM) {
    if (dim == 2) RatesPairs(sim, 2, SPAM_PAIR_CONTINUUM, F);
    else if (dim == 3) RatesPairs(sim, 3, SPAM_PAIR_CONTINUUM, F);
    else RatesPairs(sim, 1, SPAM_PAIR_CONTINUUM, F);
  } else if (uni == SPAM_PAIR_MD) {
    if (dim == 2) RatesPairs(sim, 2, SPAM_PAIR_MD, F);
    else if (dim == 3) RatesPairs(sim, 3, SPAM_PAIR_MD, F);
    else RatesPairs(sim, 1, SPAM_PAIR_MD, F);
  } else if (uni != SPAM_PAIR_NONE) {
    if (dim == 2) RatesPairs(sim, 2, -1, F);
    else if (dim == 3) RatesPairs(sim, 3, -1, F);
    else RatesPairs(sim, 1, -1, F);
  }
  PetscCall(PetscLogEventEnd(SPAM_PassRates, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Observables at a state without the RHS's tables: the sweeps below run over the Verlet lists on records of
   their own (owned then ghosts, stride nvar), in the order of the pair table, so their sums have its bits. */

/* rho of the owned particles, self included, summed as pass 1 sums it. */
PetscErrorCode SpamPairsSweepDensity(SpamSim sim, const PetscReal x[], PetscReal rho[])
{
  SpamNeighbors *nb  = &sim->nbr;
  PetscInt       dim = sim->model.dim, nvar = sim->nvar, n = sim->nown, fixed = sim->model.rules.uniform[SPAM_PASS_DENSITY];
  PetscReal      w0, dw0, m = sim->model.mass;

  PetscFunctionBegin;
  SpamKernelEvaluate(sim->model.kernel, 0.0, &w0, &dw0);
  for (PetscInt i = 0; i < n + sim->halo.nghost; i++) rho[i] = i < n ? SpamIactDensity(sim->model.mass_typed ? sim->model.type_mass[sim->stage.ptype[i]] : m, w0) : 0.0;
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    for (PetscInt i = 0; i < n; i++) {
      PetscReal rhoi = 0.0;
      for (PetscInt q = start[i]; q < start[i + 1]; q++) {
        PetscInt  j  = nbr[q];
        PetscReal r2 = 0.0, w, dw, c;
        for (PetscInt d = 0; d < dim; d++) {
          PetscReal dd = x[i * nvar + d] - x[j * nvar + d];
          r2 += dd * dd;
        }
        if (PairKind(&sim->model.rules, SPAM_PASS_DENSITY, fixed, sim->stage.ptype, i, j) != SPAM_PAIR_DENSITY) continue;
        SpamKernelEvaluateClamped(sim->model.kernel, PetscSqrtReal(r2), &w, &dw);
        if (sim->model.mass_typed) { /* rho_i += m_j w_ij, rho_j += m_i w_ij */
          rhoi += SpamIactDensity(sim->model.type_mass[sim->stage.ptype[j]], w);
          if (!pass) rho[j] += SpamIactDensity(sim->model.type_mass[sim->stage.ptype[i]], w);
          continue;
        }
        c = SpamIactDensity(m, w);
        rhoi += c;
        if (!pass) rho[j] += c;
      }
      rho[i] += rhoi;
    }
  }
  PetscFunctionReturn(0);
}

/* One sweep over the md pairs for this rank's potential energy (phi/2 to each member; epot may be NULL) and pair
   virial (virial may be NULL): sum r_ij . F_ij = -sum phi'(r) r, each pair once (the MD pressure
   P V = N kT + (1/d) sum_pairs r_ij . F_ij); a pair with a ghost counts once on each rank, so half to each. */
static PetscErrorCode SweepMD(SpamSim sim, const PetscReal x[], PetscReal *epot, PetscReal *virial, PetscReal share[], PetscReal pshare[])
{
  SpamNeighbors  *nb  = &sim->nbr;
  PetscInt        dim = sim->model.dim, nvar = sim->nvar, n = sim->nown, fixed = sim->model.rules.uniform[SPAM_PASS_RATES];
  const PetscReal rc2 = sim->model.rcut * sim->model.rcut;
  PetscReal       sum = 0.0, vsum = 0.0;

  PetscFunctionBegin;
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    for (PetscInt i = 0; i < n; i++)
      for (PetscInt q = start[i]; q < start[i + 1]; q++) {
        PetscInt      j = nbr[q];
        PetscReal     dx[SPAM_MAX_DIM], r2 = 0.0, phi, dphi, r, s;
        SpamPotential pot;
        for (PetscInt d = 0; d < dim; d++) {
          dx[d] = x[i * nvar + d] - x[j * nvar + d];
          r2 += dx[d] * dx[d];
        }
        if (!(r2 < rc2) || PairKind(&sim->model.rules, SPAM_PASS_RATES, fixed, sim->stage.ptype, i, j) != SPAM_PAIR_MD) continue;
        r   = PairDistance(dim, dx);
        pot = SpamPairPotential(sim, sim->stage.ptype[i], sim->stage.ptype[j]);
        pot->eval(pot, r, &phi, &dphi);
        s = SpamIactPotentialShare(phi);
        sum += s;
        if (!pass) sum += s;
        vsum += (pass ? 0.5 : 1.0) * SpamIactPairVirial(dphi, r);
        if (pshare) { /* phi/2 to each owned member */
          pshare[i] += s;
          if (!pass) pshare[j] += s;
        }
        if (share) { /* half of the pair's virial to each member (the other rank gives its member the other half) */
          share[i] += 0.5 * SpamIactPairVirial(dphi, r);
          if (!pass) share[j] += 0.5 * SpamIactPairVirial(dphi, r);
        }
      }
  }
  if (epot) *epot = sum;
  if (virial) *virial = vsum;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPairsSweepPotential(SpamSim sim, const PetscReal x[], PetscReal *epot)
{
  PetscFunctionBegin;
  PetscCall(SweepMD(sim, x, epot, NULL, NULL, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPairsSweepVirial(SpamSim sim, const PetscReal x[], PetscReal *virial)
{
  PetscFunctionBegin;
  PetscCall(SweepMD(sim, x, NULL, virial, NULL, NULL));
  PetscFunctionReturn(0);
}

/* Each owned particle's share of the md pairs' virial (share sized owned + ghosts, zeroed here): sum over its md
   pairs of r_ij . F_ij / 2, so that the shares of all particles sum to the pair virial. */
PetscErrorCode SpamPairsSweepVirialShares(SpamSim sim, const PetscReal x[], PetscReal share[])
{
  PetscReal vsum;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(share, sim->nown + sim->halo.nghost));
  PetscCall(SweepMD(sim, x, NULL, &vsum, share, NULL));
  PetscFunctionReturn(0);
}

/* Each owned particle's potential energy, phi/2 of each of its md pairs (share sized owned + ghosts, zeroed here):
   the shares of all particles sum to the potential energy. */
PetscErrorCode SpamPairsSweepPotentialShares(SpamSim sim, const PetscReal x[], PetscReal share[])
{
  PetscReal epot;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(share, sim->nown + sim->halo.nghost));
  PetscCall(SweepMD(sim, x, &epot, NULL, NULL, share));
  PetscFunctionReturn(0);
}

/* Section 10's private density and temperature of every owned particle alike (smoothed particles and atoms), from
   all pairs within h whatever the rules, self included: with the weights W_ij = m_j w_ij / rho_i (sum_j W_ij = 1)
     rho_i = sum_j m_j w_ij,   u_i = sum_j W_ij v_j (the smoothed velocity at r_i),
     kT_i  = sum_j W_ij m_j |v_j - u_i|^2 / (d (1 - sum_j W_ij^2)).
   At rest in the lab frame (u_i = 0, many neighbours: sum W^2 -> 0) this is the seed's (m^2/rho_i) sum_j w_ij v_j^2,
   which estimates m <v^2> = d kT, divided by d. About the local velocity it is Galilean invariant, and the factor
   1 / (1 - sum W^2) removes the bias the subtraction of a mean of few neighbours leaves (the weighted variance's
   correction: for independent Maxwellian velocities of one mass its expectation is kT exactly). rho, kT, w2 sized
   owned + ghosts; two sweeps (u_i first), so that a uniform velocity cancels to rounding. A particle alone within
   h (sum W^2 = 1) has none: NaN, which the monitors leave out. */
static void PrivateSweep(SpamSim sim, const PetscReal x[], PetscInt stage, PetscReal rho[], PetscReal u[], PetscReal kT[], PetscReal w2[])
{
  SpamNeighbors *nb  = &sim->nbr;
  const PetscInt dim = sim->model.dim, nvar = sim->nvar, n = sim->nown, v0 = SPAM_V(dim);
  PetscReal      w0, dw0;

  SpamKernelEvaluate(sim->model.kernel, 0.0, &w0, &dw0);
  for (PetscInt i = 0; i < n; i++) {
    PetscReal m = sim->model.type_mass[sim->stage.ptype[i]], c = m * w0;
    if (!stage) {
      rho[i] = c;
      w2[i]  = c * c;
      for (PetscInt d = 0; d < dim; d++) u[i * dim + d] = c * x[i * nvar + v0 + d];
    } else {
      PetscReal s = 0.0;
      for (PetscInt d = 0; d < dim; d++) s += PetscSqr(x[i * nvar + v0 + d] - u[i * dim + d]);
      kT[i] = c * m * s;
    }
  }
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    for (PetscInt i = 0; i < n; i++)
      for (PetscInt q = start[i]; q < start[i + 1]; q++) {
        PetscInt  j = nbr[q], both = !pass && j < n;
        PetscReal r2 = 0.0, w, dw, mi = sim->model.type_mass[sim->stage.ptype[i]], mj = sim->model.type_mass[sim->stage.ptype[j]];
        for (PetscInt d = 0; d < dim; d++) r2 += PetscSqr(x[i * nvar + d] - x[j * nvar + d]);
        SpamKernelEvaluateClamped(sim->model.kernel, PetscSqrtReal(r2), &w, &dw);
        if (w == 0.0) continue;
        if (!stage) {
          rho[i] += mj * w;
          w2[i] += mj * w * mj * w;
          for (PetscInt d = 0; d < dim; d++) u[i * dim + d] += mj * w * x[j * nvar + v0 + d];
          if (both) {
            rho[j] += mi * w;
            w2[j] += mi * w * mi * w;
            for (PetscInt d = 0; d < dim; d++) u[j * dim + d] += mi * w * x[i * nvar + v0 + d];
          }
        } else {
          PetscReal si = 0.0, sj = 0.0;
          for (PetscInt d = 0; d < dim; d++) si += PetscSqr(x[j * nvar + v0 + d] - u[i * dim + d]);
          kT[i] += mj * w * mj * si;
          if (both) {
            for (PetscInt d = 0; d < dim; d++) sj += PetscSqr(x[i * nvar + v0 + d] - u[j * dim + d]);
            kT[j] += mi * w * mi * sj;
          }
        }
      }
  }
  if (!stage)
    for (PetscInt i = 0; i < n; i++)
      for (PetscInt d = 0; d < dim; d++) u[i * dim + d] /= rho[i];
  else
    for (PetscInt i = 0; i < n; i++) { /* a particle without neighbours within h has no private kT: NaN */
      PetscReal c = 1.0 - w2[i] / (rho[i] * rho[i]);
      kT[i]       = c > 1e-12 ? kT[i] / (dim * rho[i] * c) : (PetscReal)NAN;
    }
}

PetscErrorCode SpamPairsSweepPrivate(SpamSim sim, const PetscReal x[], PetscReal rho[], PetscReal u[], PetscReal kT[], PetscReal w2[])
{
  PetscFunctionBegin;
  PrivateSweep(sim, x, 0, rho, u, kT, w2);
  PrivateSweep(sim, x, 1, rho, u, kT, w2);
  PetscFunctionReturn(0);
}

/* The exchange of every interacting pair of the current stage's table, for the Irving-Kirkwood fluxes: the force
   F on i from j and the power P from j to i (half the difference of the rates of change of the members' energies,
   which is either one's where the pair conserves energy): for md pairs F . (v_i + v_j)/2 (the member's kinetic
   energy and its half of phi), for continuum pairs the rates of m (v^2/2 + e) that pass 3 gives. A pair with a
   ghost is visited on both ranks (and twice in one rank through a periodic image), so it comes with weight 1/2.
   Walks the table as pass 3 does and adds nothing to any rate. */
PetscErrorCode SpamPairsVisitExchange(SpamSim sim, SpamPairVisit visit, void *ctx)
{
  SpamPairTable   *pt  = &sim->stage.pairs;
  const PetscInt   dim = sim->model.dim, nvar = sim->nvar, *type = sim->stage.ptype;
  const PetscReal *x = sim->stage.rec;

  PetscFunctionBegin;
  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt         i = pt->i[k], j = pt->j[k], kind = PairKind(&sim->model.rules, SPAM_PASS_RATES, -1, type, i, j);
    PetscReal        dx[SPAM_MAX_DIM], f[SPAM_MAX_DIM], F[SPAM_MAX_DIM], de = 0.0, heat = 0.0, P = 0.0, phi = 0.0;
    PetscReal        mi = sim->model.mass_typed ? sim->model.type_mass[type[i]] : sim->model.mass, mj = sim->model.mass_typed ? sim->model.type_mass[type[j]] : sim->model.mass;
    const PetscReal *vi = &x[i * nvar + SPAM_V(dim)], *vj = &x[j * nvar + SPAM_V(dim)];

    if (kind == SPAM_PAIR_NONE) continue;
    PairSeparation(dim, nvar, x, i, j, dx);
    PairRates(sim, dim, kind, k, i, j, dx, mj, 1.0 / mi, f, &de, &heat);
    for (PetscInt d = 0; d < dim; d++) F[d] = mi * f[d];
    if (kind == SPAM_PAIR_MD) {
      PetscReal     dphi;
      SpamPotential pot = SpamPairPotential(sim, type[i], type[j]); /* the pair's own, as its force */
      pot->eval(pot, PairDistance(dim, dx), &phi, &dphi);
      for (PetscInt d = 0; d < dim; d++) P += 0.5 * F[d] * (vi[d] + vj[d]);
    } else {
      PetscReal Ei = mi * (de + heat), Ej, dej = 0.0, heatj = 0.0, fj[SPAM_MAX_DIM];
      PairRates(sim, dim, kind, k, i, j, dx, mi, 1.0 / mj, fj, &dej, &heatj); /* j's share, as pass 3 forms it */
      Ej = mj * (dej - heatj);
      for (PetscInt d = 0; d < dim; d++) {
        Ei += F[d] * vi[d];
        Ej -= mj * fj[d] * vj[d];
      }
      P = 0.5 * (Ei - Ej);
    }
    PetscCall((*visit)(ctx, i, j, k < pt->nsym ? 1.0 : 0.5, &x[i * nvar], &x[j * nvar], F, P, phi));
  }
  PetscFunctionReturn(0);
}
