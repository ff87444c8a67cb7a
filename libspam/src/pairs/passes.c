/* The pair passes, each as reset, accumulate over pairs, finalize:
     1. density (and, through the EOS, pressure and temperature)
     2. velocity and temperature gradients, stresses, heat flux (viscous or conducting scenes only)
     3. accelerations and energy rates
   The pair kind of each pair comes from the rule table (termimpl.h): where a pass gives every pair present
   the same kind, its loop is instantiated for that kind and looks nothing up. Passes compute only: the
   sequencer (model/pipeline.c) orders them and refreshes the ghosts between them. */
#include "kinds.h"

/* r_i - r_j from the records, by the same operations as the fill, so the same bits: the table keeps no
   separations (the records of j are read for v_j anyway, and x_j shares their cache line). */
static inline void PairSeparation(PetscInt dim, PetscInt nvar, const PetscReal x[], PetscInt i, PetscInt j, PetscReal dx[])
{
  for (PetscInt d = 0; d < dim; d++) dx[d] = x[i * nvar + d] - x[j * nvar + d];
}

/* One list's pairs within range: geometry, weight function, and (for pass 1) the density sums. Written for
   a constant dim, so that each call below is compiled with its dimension's loops unrolled. */
static inline PetscInt FillList(const SpamModel *model, SpamStage *st, const PetscInt dim, const PetscInt *start, const PetscInt *nbr, PetscBool sym, PetscBool density, PetscInt fixed, PetscInt k)
{
  SpamPairTable   *pt   = &st->pairs;
  const PetscInt   nvar = 2 * dim + 1, n = st->nown;
  const PetscReal  rc2 = model->rcut * model->rcut, m = model->mass, *x = st->rec, *tm = model->type_mass;
  PetscReal       *aux   = st->aux;
  const SpamKernel kern  = model->kernel;
  const PetscBool  typed = model->mass_typed;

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
      if (density && SpamPairKindActive(model, SPAM_PASS_DENSITY, fixed, st->ptype, i, j)) {
        if (typed) { /* rho_i += m_j w_ij, rho_j += m_i w_ij */
          rhoi += SpamIactDensity(tm[st->ptype[j]], w);
          if (sym) aux[j * SPAM_NAUX + SPAM_AUX_RHO] += SpamIactDensity(tm[st->ptype[i]], w);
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
PetscErrorCode SpamPairTableFill(const SpamModel *model, SpamStage *st, PetscBool density)
{
  const SpamNeighbors *nb  = st->nbr;
  SpamPairTable       *pt  = &st->pairs;
  PetscInt             dim = model->dim, k = 0;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(density ? SPAM_PassDensity : SPAM_PairTable, 0, 0, 0, 0));
  if (density) {
    PetscReal w0, dw0;
    SpamKernelEvaluate(model->kernel, 0.0, &w0, &dw0);
    for (PetscInt i = 0; i < st->nown; i++) st->aux[i * SPAM_NAUX + SPAM_AUX_RHO] = SpamIactDensity(model->mass_typed ? model->type_mass[st->ptype[i]] : model->mass, w0);
  }
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    PetscBool       sym = pass ? PETSC_FALSE : PETSC_TRUE;
    /* the default rule sums every pair: that loop is instantiated without the lookup */
#define FILL(kind) \
  do { \
    if (dim == 2) k = FillList(model, st, 2, start, nbr, sym, density, kind, k); \
    else if (dim == 3) k = FillList(model, st, 3, start, nbr, sym, density, kind, k); \
    else k = FillList(model, st, 1, start, nbr, sym, density, kind, k); \
  } while (0)
    SPAM_PAIR_LOOP_DENSITY(model->rules.uniform[SPAM_PASS_DENSITY], FILL);
#undef FILL
    if (!pass) pt->nsym = k;
  }
  pt->npairs = k;
  PetscCall(PetscLogEventEnd(density ? SPAM_PassDensity : SPAM_PairTable, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Pass 1, after the density sums of SpamPairTableFill: P/rho^2, P, T from the EOS; the states the EOS cannot
   hold are counted (stage_eos_invalid) and the first such particle is remembered. */
PetscErrorCode SpamPassDensity(const SpamModel *model, SpamStage *st)
{
  PetscInt   n = st->nown, nvar = (2 * model->dim + 1), dim = model->dim;
  PetscReal *aux = st->aux;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_PassDensity, 0, 0, 0, 0));
  st->c2max       = 0.0;
  st->rhomin      = PETSC_MAX_REAL;
  st->eos_invalid = 0;
  for (PetscInt i = 0; i < n; i++) {
    PetscReal *a = &aux[i * SPAM_NAUX], e = st->rec[i * nvar + SPAM_E(dim)];
    if (!model->eos->state(model->eos, a[SPAM_AUX_RHO], e, &a[SPAM_AUX_PRHO2], &a[SPAM_AUX_P], &a[SPAM_AUX_T]) && SpamModelTypeClass(model, st->ptype[i]) == SPAM_TYPE_FLUID) {
      if (!st->eos_invalid++) {
        st->eos_invalid_index = i;
        st->eos_invalid_rho   = a[SPAM_AUX_RHO];
        st->eos_invalid_e     = e;
      }
    }
    if (SpamModelTypeClass(model, st->ptype[i]) != SPAM_TYPE_FLUID) continue;
    st->c2max  = PetscMax(st->c2max, SpamEOSSound2(model->eos, a[SPAM_AUX_RHO], e));
    st->rhomin = PetscMin(st->rhomin, a[SPAM_AUX_RHO]);
  }
  PetscCall(PetscLogEventEnd(SPAM_PassDensity, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Pass 2 (viscous or conducting scenes): velocity and temperature gradients of every owned particle, then
   its stress and heat flux (divided by rho^2). */
static inline void GradientPairs(const SpamModel *model, SpamStage *st, PetscInt fixed)
{
  SpamPairTable   *pt = &st->pairs;
  PetscInt         n = st->nown, nvar = (2 * model->dim + 1), dim = model->dim, ng = dim * dim + dim, nf = model->nflux;
  const PetscReal *x = st->rec, *aux = st->aux;
  PetscReal       *grad = st->grad, m = model->mass;
  const PetscReal *tm    = model->type_mass;
  const PetscBool  typed = model->mass_typed;

  (void)n;
  (void)nf;
  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt  i = pt->i[k], j = pt->j[k];
    PetscReal g[SPAM_MAX_DIM * SPAM_MAX_DIM + SPAM_MAX_DIM], rhoij, dx[SPAM_MAX_DIM];
    if (!SpamPairKindActive(model, SPAM_PASS_GRADIENTS, fixed, st->ptype, i, j)) continue;
    PairSeparation(dim, nvar, x, i, j, dx);
    rhoij = SpamIactPairDensity(model->transport_params->rho_mean, aux[i * SPAM_NAUX + SPAM_AUX_RHO], aux[j * SPAM_NAUX + SPAM_AUX_RHO]);
    /* i's sum takes m_j, j's m_i */
    SpamIactGradients(dim, typed ? tm[st->ptype[j]] : m, dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_T], aux[j * SPAM_NAUX + SPAM_AUX_T], rhoij, g);
    for (PetscInt c = 0; c < ng; c++) grad[i * ng + c] += g[c];
    if (k < pt->nsym) {
      if (typed) SpamIactGradients(dim, tm[st->ptype[i]], dx, pt->dwr[k], &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)], aux[i * SPAM_NAUX + SPAM_AUX_T], aux[j * SPAM_NAUX + SPAM_AUX_T], rhoij, g);
      for (PetscInt c = 0; c < ng; c++) grad[j * ng + c] += g[c];
    }
  }
}

PetscErrorCode SpamPassGradients(const SpamModel *model, SpamStage *st)
{
  PetscInt         n = st->nown, dim = model->dim, ng = dim * dim + dim, nf = model->nflux;
  const PetscReal *aux  = st->aux;
  PetscReal       *grad = st->grad;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_PassGradients, 0, 0, 0, 0));
  PetscCall(PetscArrayzero(grad, n * ng));
#define GRADIENTS(kind) GradientPairs(model, st, kind)
  SPAM_PAIR_LOOP_GRADIENTS(model->rules.uniform[SPAM_PASS_GRADIENTS], GRADIENTS);
#undef GRADIENTS
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal *a = &aux[i * SPAM_NAUX];
    SpamIactStress(dim, model->transport_params->eta, model->transport_params->eta_v, model->transport_params->kappa, a[SPAM_AUX_RHO], a[SPAM_AUX_P], &grad[i * ng], &st->flux[i * nf], &st->flux[i * nf + model->nsig]);
  }
  PetscCall(PetscLogEventEnd(SPAM_PassGradients, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* The pair sums of pass 3 for a constant dim (compiled once per dimension, loops unrolled). With one mass a
   pair's rates are formed once, f to i and -f to j; with masses by type, once for each member. */
static inline void RatesPairs(const SpamModel *model, SpamStage *st, const PetscInt dim, const PetscInt fixed, PetscReal F[])
{
  SpamPairTable   *pt   = &st->pairs;
  const PetscInt   nvar = 2 * dim + 1, bs = st->nstate;
  const PetscReal *x = st->rec, m = model->mass, invm = 1.0 / model->mass, *tm = model->type_mass;
  const PetscInt  *type  = st->ptype;
  const PetscBool  typed = model->mass_typed;
  PetscReal        invtm[SPAM_MAX_TYPES];

  for (PetscInt t = 0; t < model->rules.ntypes; t++) invtm[t] = 1.0 / tm[t];
  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt  i = pt->i[k], j = pt->j[k], kind      = SpamPairKindOf(model, SPAM_PASS_RATES, fixed, type, i, j);
    PetscReal dx[SPAM_MAX_DIM], f[SPAM_MAX_DIM], de = 0.0, heat = 0.0;

    if (!SpamPairKindActs(kind)) continue;
    PairSeparation(dim, nvar, x, i, j, dx);
    SpamPairKindRates(model, st, dim, kind, k, i, j, dx, typed ? tm[type[j]] : m, typed ? invtm[type[i]] : invm, f, &de, &heat);
    for (PetscInt d = 0; d < dim; d++) F[i * bs + SPAM_V(dim) + d] += f[d];
    F[i * bs + SPAM_E(dim)] += de + heat;
    if (k < pt->nsym) {
      if (typed) {
        de   = 0.0;
        heat = 0.0;
        SpamPairKindRates(model, st, dim, kind, k, i, j, dx, tm[type[i]], invtm[type[j]], f, &de, &heat);
      }
      for (PetscInt d = 0; d < dim; d++) F[j * bs + SPAM_V(dim) + d] -= f[d];
      F[j * bs + SPAM_E(dim)] += de - heat;
    }
  }
}

/* Pass 3: dx/dt = v, and the pair sums of dv/dt and de/dt into the state-shaped array F; the per-particle
   parts of the terms (walls, body forces) follow in the sequencer. */
PetscErrorCode SpamPassRates(const SpamModel *model, SpamStage *st, PetscReal F[])
{
  PetscInt         n = st->nown, nvar = (2 * model->dim + 1), bs = st->nstate, dim = model->dim, uni = model->rules.uniform[SPAM_PASS_RATES];
  const PetscReal *x = st->rec;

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
#define RATES(kind) \
  do { \
    if (dim == 2) RatesPairs(model, st, 2, kind, F); \
    else if (dim == 3) RatesPairs(model, st, 3, kind, F); \
    else RatesPairs(model, st, 1, kind, F); \
  } while (0)
  SPAM_PAIR_LOOP_RATES(uni, RATES);
#undef RATES
  PetscCall(PetscLogEventEnd(SPAM_PassRates, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Observables at a state without the RHS's tables: the sweeps below run over the Verlet lists on records of
   their own (owned then ghosts, stride nvar), in the order of the pair table, so their sums have its bits. */

/* rho of the owned particles, self included, summed as pass 1 sums it. */
PetscErrorCode SpamPairsSweepDensity(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscReal rho[])
{
  const SpamNeighbors *nb  = st->nbr;
  PetscInt             dim = model->dim, nvar = (2 * model->dim + 1), n = st->nown, fixed = model->rules.uniform[SPAM_PASS_DENSITY];
  PetscReal            w0, dw0, m = model->mass;

  PetscFunctionBegin;
  SpamKernelEvaluate(model->kernel, 0.0, &w0, &dw0);
  for (PetscInt i = 0; i < n + st->nghost; i++) rho[i] = i < n ? SpamIactDensity(model->mass_typed ? model->type_mass[st->ptype[i]] : m, w0) : 0.0;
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
        if (!SpamPairKindActive(model, SPAM_PASS_DENSITY, fixed, st->ptype, i, j)) continue;
        SpamKernelEvaluateClamped(model->kernel, PetscSqrtReal(r2), &w, &dw);
        if (model->mass_typed) { /* rho_i += m_j w_ij, rho_j += m_i w_ij */
          rhoi += SpamIactDensity(model->type_mass[st->ptype[j]], w);
          if (!pass) rho[j] += SpamIactDensity(model->type_mass[st->ptype[i]], w);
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
static PetscErrorCode SweepMD(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscReal *epot, PetscReal *virial, PetscReal share[], PetscReal pshare[])
{
  const SpamNeighbors *nb  = st->nbr;
  PetscInt             dim = model->dim, nvar = (2 * model->dim + 1), n = st->nown, fixed = model->rules.uniform[SPAM_PASS_RATES];
  const PetscReal      rc2 = model->rcut * model->rcut;
  PetscReal            sum = 0.0, vsum = 0.0;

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
        if (!(r2 < rc2) || !SpamPairKindHasPotential(SpamPairKindOf(model, SPAM_PASS_RATES, fixed, st->ptype, i, j))) continue;
        r   = SpamPairDistance(dim, dx);
        pot = SpamModelPairPotential(model, st->ptype[i], st->ptype[j]);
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

PetscErrorCode SpamPairsSweepPotential(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscReal *epot)
{
  PetscFunctionBegin;
  PetscCall(SweepMD(model, st, x, epot, NULL, NULL, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPairsSweepVirial(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscReal *virial)
{
  PetscFunctionBegin;
  PetscCall(SweepMD(model, st, x, NULL, virial, NULL, NULL));
  PetscFunctionReturn(0);
}

/* Each owned particle's share of the md pairs' virial (share sized owned + ghosts, zeroed here): sum over its md
   pairs of r_ij . F_ij / 2, so that the shares of all particles sum to the pair virial. */
PetscErrorCode SpamPairsSweepVirialShares(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscReal share[])
{
  PetscReal vsum;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(share, st->nown + st->nghost));
  PetscCall(SweepMD(model, st, x, NULL, &vsum, share, NULL));
  PetscFunctionReturn(0);
}

/* Each owned particle's potential energy, phi/2 of each of its md pairs (share sized owned + ghosts, zeroed here):
   the shares of all particles sum to the potential energy. */
PetscErrorCode SpamPairsSweepPotentialShares(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscReal share[])
{
  PetscReal epot;

  PetscFunctionBegin;
  PetscCall(PetscArrayzero(share, st->nown + st->nghost));
  PetscCall(SweepMD(model, st, x, &epot, NULL, NULL, share));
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
static void PrivateSweep(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscInt stage, PetscReal rho[], PetscReal u[], PetscReal kT[], PetscReal w2[])
{
  const SpamNeighbors *nb  = st->nbr;
  const PetscInt       dim = model->dim, nvar = (2 * model->dim + 1), n = st->nown, v0 = SPAM_V(dim);
  PetscReal            w0, dw0;

  SpamKernelEvaluate(model->kernel, 0.0, &w0, &dw0);
  for (PetscInt i = 0; i < n; i++) {
    PetscReal m = model->type_mass[st->ptype[i]], c = m * w0;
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
        PetscReal r2 = 0.0, w, dw, mi = model->type_mass[st->ptype[i]], mj = model->type_mass[st->ptype[j]];
        for (PetscInt d = 0; d < dim; d++) r2 += PetscSqr(x[i * nvar + d] - x[j * nvar + d]);
        SpamKernelEvaluateClamped(model->kernel, PetscSqrtReal(r2), &w, &dw);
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

PetscErrorCode SpamPairsSweepPrivate(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscReal rho[], PetscReal u[], PetscReal kT[], PetscReal w2[])
{
  PetscFunctionBegin;
  PrivateSweep(model, st, x, 0, rho, u, kT, w2);
  PrivateSweep(model, st, x, 1, rho, u, kT, w2);
  PetscFunctionReturn(0);
}

/* The exchange of every interacting pair of the current stage's table, for the Irving-Kirkwood fluxes: the force
   F on i from j and the power P from j to i (half the difference of the rates of change of the members' energies,
   which is either one's where the pair conserves energy): for md pairs F . (v_i + v_j)/2 (the member's kinetic
   energy and its half of phi), for continuum pairs the rates of m (v^2/2 + e) that pass 3 gives. A pair with a
   ghost is visited on both ranks (and twice in one rank through a periodic image), so it comes with weight 1/2.
   Walks the table as pass 3 does and adds nothing to any rate. */
PetscErrorCode SpamPairsVisitExchange(const SpamModel *model, SpamStage *st, SpamPairVisit visit, void *ctx)
{
  SpamPairTable   *pt  = &st->pairs;
  const PetscInt   dim = model->dim, nvar = (2 * model->dim + 1), *type = st->ptype;
  const PetscReal *x = st->rec;

  PetscFunctionBegin;
  for (PetscInt k = 0; k < pt->npairs; k++) {
    PetscInt  i = pt->i[k], j = pt->j[k], kind = SpamPairKindOf(model, SPAM_PASS_RATES, -1, type, i, j);
    PetscReal dx[SPAM_MAX_DIM], F[SPAM_MAX_DIM], P, phi;
    PetscReal mi = model->mass_typed ? model->type_mass[type[i]] : model->mass, mj = model->mass_typed ? model->type_mass[type[j]] : model->mass;

    if (!SpamPairKindActs(kind)) continue;
    PairSeparation(dim, nvar, x, i, j, dx);
    SpamPairKindExchange(model, st, dim, kind, k, i, j, dx, mi, mj, F, &P, &phi);
    PetscCall((*visit)(ctx, i, j, k < pt->nsym ? 1.0 : 0.5, &x[i * nvar], &x[j * nvar], F, P, phi));
  }
  PetscFunctionReturn(0);
}
