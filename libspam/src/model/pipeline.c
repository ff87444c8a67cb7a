/* The sequencer: the one place that orders the passes of an RHS evaluation and the ghost refreshes between
   them. Passes compute, the halo communicates, and only this file calls both:

     records <- u (owned), ghost records          SpamHaloRefreshRecords
     pair table and density sums                   pass 1, the rule table's density kinds
     EOS: P/rho^2, P, kT                           pass 1 finalize
     the terms' own fields of pass 1               e.g. the sound speed of the artificial viscosity
     ghost rho, P/rho^2, P, kT and those fields    SpamHaloRefreshAux
     gradients, stresses, heat fluxes              pass 2, when the transport term acts
     ghost stresses and heat fluxes                SpamHaloRefreshFlux
     pair rates                                    pass 3, the rule table's rate kinds
     per-particle parts of the terms               walls, atoms, body forces, in registration order

   Observables at a state (densities, potential energies) go through the same sequencer on records of their
   own, so observing never touches what the RHS built. */
#include <spam/impl/simimpl.h>

/* Owned records (stride nvar) from a state array (stride nstate), positions moved into the box by their
   offsets; returns the largest squared displacement since the lists were built. */
static PetscReal LoadRecords(SpamSim sim, const PetscReal u[], PetscReal rec[])
{
  PetscInt  dim = sim->model.dim, nvar = sim->particles.nvar, bs = sim->particles.nstate;
  PetscReal maxd2 = 0.0;

  for (PetscInt p = 0; p < sim->particles.nown; p++) {
    PetscReal       *r = &rec[p * nvar], d2 = 0.0;
    const PetscReal *up = &u[p * bs];
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal dd = up[d] - sim->lists.nbr.xref[p * dim + d];
      r[d]         = up[d] + sim->particles.offset[p * dim + d];
      d2 += dd * dd;
    }
    for (PetscInt k = dim; k < nvar; k++) r[k] = up[k];
    maxd2 = PetscMax(maxd2, d2);
  }
  return maxd2;
}

/* The sum over the ranks a term's per-particle part may ask of the sequencer (SpamStage.sum). */
static PetscErrorCode StageSum(void *ctx, const PetscReal loc[], PetscReal glob[], PetscInt n)
{
  PetscFunctionBegin;
  PetscCall(MPIU_Allreduce(loc, glob, n, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)ctx)));
  PetscFunctionReturn(0);
}

/* A stage's views of the particles: counts, state stride, lists, types and groups (owned, then ghosts). */
static void StageViews(SpamSim sim, SpamStage *st)
{
  st->nown     = sim->particles.nown;
  st->nghost   = sim->particles.halo.nghost;
  st->nstate   = sim->particles.nstate;
  st->nbr      = &sim->lists.nbr;
  st->nbr_wide = sim->model.rwide > sim->model.rcut ? &sim->lists.wide : NULL;
  st->ncarrier = sim->particles.ncarrier_local;
  st->gslot    = sim->particles.gslot;
  st->sum      = StageSum;
  st->sumctx   = sim;
  if (st != &sim->stage) {
    st->ptype  = sim->stage.ptype;
    st->pgroup = sim->stage.pgroup;
  }
}

/* The RHS's owned records at the state u. */
PetscErrorCode SpamPipelineLoadOwned(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  StageViews(sim, &sim->stage);
  /* a stage beyond half the skin makes the lists stale: the step is redone after a rebuild */
  if (LoadRecords(sim, u, sim->stage.rec) > 0.25 * sim->lists.skin * sim->lists.skin) sim->list_overrun = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* ... and the ghosts'. */
static PetscErrorCode SpamPipelineLoad(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(SpamPipelineLoadOwned(sim, u));
  PetscCall(SpamHaloRefreshRecords(sim, sim->stage.rec));
  PetscFunctionReturn(0);
}

/* The pair table, then the passes the rates read: densities (and the terms' fields of pass 1) and gradients, each
   refreshed on the ghosts; on the RHS's stage or an observer's. */
static PetscErrorCode PassesBeforeRates(SpamSim sim, SpamStage *st)
{
  const SpamModel *model = &sim->model;

  PetscFunctionBegin;
  PetscCall(SpamPairTableFill(model, st, model->has_fluid));
  if (model->has_fluid) {
    PetscCall(SpamPassDensity(model, st));
    for (PetscInt t = 0; t < model->nterms; t++)
      if (model->terms[t]->ops.density) PetscCall((*model->terms[t]->ops.density)(model->terms[t], model, st));
    PetscCall(SpamHaloRefreshAux(sim, st));
  }
  if (model->transport) {
    PetscCall(SpamPassGradients(model, st));
    PetscCall(SpamHaloRefreshFlux(sim, st));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPipelineRHS(SpamSim sim, const PetscReal u[], PetscReal f[])
{
  const SpamStage *rhs = &sim->stage; /* what the terms' per-particle parts read */

  PetscFunctionBegin;
  PetscCall(SpamGlobalSlotsShare(sim, u, sim->particles.gslot));
  PetscCall(SpamPipelineLoad(sim, u));
  PetscCall(PassesBeforeRates(sim, &sim->stage));
  sim->pair_evals += sim->stage.pairs.npairs;
  PetscCall(SpamPassRates(&sim->model, &sim->stage, f));
  for (PetscInt t = 0; t < sim->model.nterms; t++)
    if (sim->model.terms[t]->ops.particle) PetscCall((*sim->model.terms[t]->ops.particle)(sim->model.terms[t], &sim->model, rhs, f));
  /* slots past the ledger (integrator history, module slots) are their owners' */
  for (PetscInt p = 0; p < sim->particles.nown; p++)
    for (PetscInt k = sim->particles.nvar + sim->model.nledger; k < sim->particles.nstate; k++) f[p * sim->particles.nstate + k] = 0.0;
  if (sim->particles.nglobal_slots) { /* the terms' global slots, in the records after rank 0's particles */
    for (PetscInt k = 0; k < sim->particles.nglobal_slots; k++) sim->particles.gdot[k] = 0.0;
    for (PetscInt t = 0; t < sim->model.nterms; t++)
      if (sim->model.terms[t]->ops.global) PetscCall((*sim->model.terms[t]->ops.global)(sim->model.terms[t], &sim->model, &sim->stage, sim->particles.gdot));
    for (PetscInt k = 0; k < sim->particles.ncarrier_local * sim->particles.nstate; k++) f[sim->particles.nown * sim->particles.nstate + k] = k < sim->particles.nglobal_slots ? sim->particles.gdot[k] : 0.0;
  }
  PetscFunctionReturn(0);
}

/* The exact Jacobian-vector product of the pair passes for the K tangent vectors of lin (their owned records filled
   by the caller) at the state whose RHS was just evaluated (the RHS's stage is current): the linearised passes in
   the RHS's order, each refreshed on the ghosts, then the terms' per-particle linearisations, into
   rate[(p K + k) nvar + c]. Collective (ghost refreshes). */
PetscErrorCode SpamPipelineJVP(SpamSim sim, SpamLinearStage *lin, PetscReal rate[])
{
  const SpamModel *model = &sim->model;
  const SpamStage *st    = &sim->stage;
  const PetscInt   K = lin->K, nv = sim->particles.nvar, ntot = sim->particles.nown + sim->particles.halo.nghost;

  PetscFunctionBegin;
  PetscCall(SpamHaloRefreshBlock(sim, K * nv, lin->tan));
  if (model->has_fluid) {
    PetscCall(SpamPassDensityJVP(model, st, lin));
    PetscCall(SpamHaloRefreshBlock(sim, 3 * K, lin->dd));
  } else PetscCall(PetscArrayzero(lin->dd, ntot * K * 3));
  if (model->transport) {
    PetscCall(SpamPassGradientsJVP(model, st, lin));
    PetscCall(SpamHaloRefreshBlock(sim, K * model->nflux, lin->dflux));
  }
  PetscCall(SpamPassRatesJVP(model, st, lin, rate));
  for (PetscInt t = 0; t < model->nterms; t++) PetscCall((*model->terms[t]->ops.jvp)(model->terms[t], model, st, K, lin->tan, rate));
  sim->pair_evals += K * st->pairs.npairs; /* its pair work, beside the RHS's */
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimRHSFunction(TS ts, PetscReal t, Vec X, Vec F, void *ctx)
{
  SpamSim          sim = (SpamSim)ctx;
  const PetscReal *u;
  PetscReal       *f;

  PetscFunctionBegin;
  (void)ts;
  sim->stage.time = t;
  PetscCall(PetscLogEventBegin(SPAM_RHSEval, 0, 0, 0, 0));
  sim->rhs_evals++;
  PetscCall(VecGetArrayRead(X, &u));
  PetscCall(VecGetArray(F, &f));
  PetscCall(SpamPipelineRHS(sim, u, f));
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(X, &u));
  PetscCall(PetscLogEventEnd(SPAM_RHSEval, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* The observers' own records, owned and ghosts, at the state u. */
static PetscErrorCode ObserveLoad(SpamSim sim, const PetscReal u[])
{
  PetscInt ntot = sim->particles.nown + sim->particles.halo.nghost;

  PetscFunctionBegin;
  if (sim->obs.cap < ntot) {
    PetscCall(PetscFree3(sim->obs.rec, sim->obs.rho, sim->obs.T));
    sim->obs.cap = ntot + ntot / 4 + 1;
    PetscCall(PetscMalloc3(sim->obs.cap * sim->particles.nvar, &sim->obs.rec, sim->obs.cap, &sim->obs.rho, sim->obs.cap, &sim->obs.T));
  }
  (void)LoadRecords(sim, u, sim->obs.rec);
  PetscCall(SpamHaloRefreshRecords(sim, sim->obs.rec));
  StageViews(sim, &sim->obs.stage);
  sim->obs.stage.rec = sim->obs.rec;
  PetscFunctionReturn(0);
}

/* Densities and kT of the owned particles at the state u, into sim->obs.rho and sim->obs.T. Collective. */
PetscErrorCode SpamPipelineObserveDensity(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(ObserveLoad(sim, u));
  PetscCall(SpamPairsSweepDensity(&sim->model, &sim->obs.stage, sim->obs.rec, sim->obs.rho));
  for (PetscInt p = 0; p < sim->particles.nown; p++) {
    PetscReal Prho2, P;
    (void)sim->model.eos->state(sim->model.eos, sim->obs.rho[p], sim->obs.rec[p * sim->particles.nvar + SPAM_E(sim->model.dim)], &Prho2, &P, &sim->obs.T[p]);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode PrivateAlloc(SpamSim sim)
{
  PetscInt ntot = sim->particles.nown + sim->particles.halo.nghost;

  PetscFunctionBegin;
  if (sim->obs.pcap < ntot) {
    PetscCall(PetscFree5(sim->obs.prho, sim->obs.pu, sim->obs.pkT, sim->obs.pvir, sim->obs.pw2));
    sim->obs.pcap = ntot + ntot / 4 + 1;
    PetscCall(PetscMalloc5(sim->obs.pcap, &sim->obs.prho, sim->obs.pcap * sim->model.dim, &sim->obs.pu, sim->obs.pcap, &sim->obs.pkT, sim->obs.pcap, &sim->obs.pvir, sim->obs.pcap, &sim->obs.pw2));
  }
  PetscFunctionReturn(0);
}

/* Section 10's private density, smoothed velocity and kT of every owned particle at the state u (pairs/passes.c
   states them), into sim->obs.prho, pu, pkT. Collective. */
PetscErrorCode SpamPipelineObservePrivate(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(ObserveLoad(sim, u));
  PetscCall(PrivateAlloc(sim));
  PetscCall(SpamPairsSweepPrivate(&sim->model, &sim->obs.stage, sim->obs.rec, sim->obs.prho, sim->obs.pu, sim->obs.pkT, sim->obs.pw2));
  PetscFunctionReturn(0);
}

/* Each owned particle's half of its md pairs' virials r_ij . F_ij, into sim->obs.pvir. Collective. */
PetscErrorCode SpamPipelineObserveVirialShares(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(ObserveLoad(sim, u));
  PetscCall(PrivateAlloc(sim));
  PetscCall(SpamPairsSweepVirialShares(&sim->model, &sim->obs.stage, sim->obs.rec, sim->obs.pvir));
  PetscFunctionReturn(0);
}

/* Each owned particle's phi/2 of its md pairs at the state u, into share (owned + ghosts). Collective. */
PetscErrorCode SpamPipelineObservePotentialShares(SpamSim sim, const PetscReal u[], PetscReal share[])
{
  PetscFunctionBegin;
  PetscCall(ObserveLoad(sim, u));
  PetscCall(SpamPairsSweepPotentialShares(&sim->model, &sim->obs.stage, sim->obs.rec, share));
  PetscFunctionReturn(0);
}

/* ... and the ghosts' densities too (sim->obs.rho, owned then ghosts), for sweeps over the pairs. Collective. */
PetscErrorCode SpamPipelineObserveDensityHalo(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(SpamPipelineObserveDensity(sim, u));
  PetscCall(SpamHaloRefreshReal(sim, sim->obs.rho));
  PetscFunctionReturn(0);
}

/* The global energy of the terms at the state u: the pair potential and each term's own (gravity). Collective. */
PetscErrorCode SpamPipelineObservePotential(SpamSim sim, const PetscReal u[], PetscReal *epair, PetscReal *eterms)
{
  PetscReal loc[2] = {0.0, 0.0}, glob[2];

  PetscBool load = sim->model.has_atoms; /* the observers' records: for the pair potential, and terms' energies may sweep them */

  PetscFunctionBegin;
  for (PetscInt t = 0; t < sim->model.nterms; t++)
    if (sim->model.terms[t]->ops.energy) load = PETSC_TRUE;
  if (load) PetscCall(ObserveLoad(sim, u));
  if (sim->model.has_atoms) { PetscCall(SpamPairsSweepPotential(&sim->model, &sim->obs.stage, sim->obs.rec, &loc[0])); }
  for (PetscInt t = 0; t < sim->model.nterms; t++)
    if (sim->model.terms[t]->ops.energy) {
      PetscReal e;
      PetscCall((*sim->model.terms[t]->ops.energy)(sim->model.terms[t], &sim->model, &sim->obs.stage, u, &e));
      loc[1] += e;
    }
  PetscCall(MPIU_Allreduce(loc, glob, 2, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  *epair  = glob[0];
  *eterms = glob[1];
  PetscFunctionReturn(0);
}

/* The pair virial sum_pairs r_ij . F_ij of the terms at the state u (the md pairs'), for the MD pressure
   P V = N kT + (1/d) sum r.F. Collective. */
PetscErrorCode SpamPipelineObserveVirial(SpamSim sim, const PetscReal u[], PetscReal *virial)
{
  PetscReal loc = 0.0;

  PetscFunctionBegin;
  PetscCall(ObserveLoad(sim, u));
  for (PetscInt t = 0; t < sim->model.nterms; t++)
    if (sim->model.terms[t]->ops.virial) {
      PetscReal w;
      PetscCall((*sim->model.terms[t]->ops.virial)(sim->model.terms[t], &sim->model, &sim->obs.stage, u, &w));
      loc += w;
    }
  PetscCall(MPIU_Allreduce(&loc, virial, 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscFunctionReturn(0);
}

/* Smoothed fields on the nodes of a grid of n[0] x n[1] (x n[2]) cells over the box (the nodes at the cells'
   centres, x fastest): the density rho(X) = sum_j m_j w(|X - x_j|) and the momentum density (mom may be NULL;
   dim values a node), at the state u, on every rank. A stage with non-particle destinations: each rank sweeps the
   nodes in its subdomain over the observers' records and their ghosts, and the sums are gathered. Collective. */
PetscErrorCode SpamPipelineObserveGrid(SpamSim sim, const PetscReal u[], const PetscInt n[], PetscReal rho[], PetscReal mom[])
{
  const PetscInt dim = sim->model.dim;
  PetscInt       N = 1, nmine = 0, *mine;
  PetscReal     *pts, *r, *m;
  MPI_Comm       comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt    rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  for (PetscInt d = 0; d < dim; d++) N *= n[d];
  PetscCall(ObserveLoad(sim, u));
  PetscCall(PetscMalloc4(N * dim + 1, &pts, N + 1, &mine, N + 1, &r, N * dim + 1, &m));
  for (PetscInt g = 0; g < N; g++) { /* this rank's nodes: those in its subdomain */
    PetscInt    c = g;
    PetscReal   X[SPAM_MAX_DIM];
    PetscMPIInt owner;
    for (PetscInt d = 0; d < dim; d++) {
      X[d] = sim->particles.box_lo[d] + (c % n[d] + 0.5) * (sim->particles.box_hi[d] - sim->particles.box_lo[d]) / n[d];
      c /= n[d];
    }
    PetscCall(SpamOwnerRank(sim, X, &owner));
    if (owner != rank) continue;
    for (PetscInt d = 0; d < dim; d++) pts[nmine * dim + d] = X[d];
    mine[nmine++] = g;
  }
  PetscCall(SpamPairsSweepPoints(&sim->model, &sim->obs.stage, nmine, pts, r, m));
  PetscCall(PetscArrayzero(rho, N));
  if (mom) PetscCall(PetscArrayzero(mom, N * dim));
  for (PetscInt k = 0; k < nmine; k++) {
    rho[mine[k]] = r[k];
    if (mom)
      for (PetscInt d = 0; d < dim; d++) mom[mine[k] * dim + d] = m[k * dim + d];
  }
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, rho, N, MPIU_REAL, MPIU_SUM, comm));
  if (mom) PetscCall(MPIU_Allreduce(MPI_IN_PLACE, mom, N * dim, MPIU_REAL, MPIU_SUM, comm));
  PetscCall(PetscFree4(pts, mine, r, m));
  PetscFunctionReturn(0);
}

/* The exchange observer's stage: arrays of its own, so that observing leaves what the RHS built (and its stage
   figures) as it was. */
typedef struct {
  PetscInt  cap, ng;
  SpamStage stage;
} ObserveWork;

/* The exchange of every interacting pair at the state u (force and power, pairs/kinds.h), through the passes
   the RHS runs up to its pair rates, on a stage of the observer's own. Collective. */
PetscErrorCode SpamPipelineObserveExchange(SpamSim sim, const PetscReal u[], void **work, SpamPairVisit visit, void *ctx)
{
  ObserveWork *w;
  SpamStage   *st;
  PetscInt     cap = sim->particles.nalloc, ng = sim->model.dim * sim->model.dim + sim->model.dim;

  PetscFunctionBegin;
  if (!*work) PetscCall(PetscNew((ObserveWork **)work));
  w  = (ObserveWork *)*work;
  st = &w->stage;
  if (w->cap < cap || w->ng != ng) {
    PetscCall(PetscFree5(st->rec, st->aux, st->xaux, st->flux, st->grad));
    PetscCall(PetscMalloc5(cap * sim->particles.nvar, &st->rec, cap * SPAM_NAUX, &st->aux, cap * sim->model.nxaux + 1, &st->xaux, cap * (sim->model.nflux + 1), &st->flux, cap * ng, &st->grad));
    w->cap = cap;
    w->ng  = ng;
  }
  if (st->pairs.cap < sim->stage.pairs.cap) {
    PetscCall(PetscFree3(st->pairs.i, st->pairs.j, st->pairs.dwr));
    st->pairs.cap = sim->stage.pairs.cap;
    PetscCall(PetscMalloc3(st->pairs.cap, &st->pairs.i, st->pairs.cap, &st->pairs.j, st->pairs.cap, &st->pairs.dwr));
  }
  st->pairs.npairs = st->pairs.nsym = 0;
  StageViews(sim, st);
  (void)LoadRecords(sim, u, st->rec);
  PetscCall(SpamHaloRefreshRecords(sim, st->rec));
  PetscCall(PassesBeforeRates(sim, st));
  PetscCall(SpamPairsVisitExchange(&sim->model, st, visit, ctx));
  PetscFunctionReturn(0);
}

/* The caller's copies of SpamPipelineObserveExchange, freed. */
PetscErrorCode SpamPipelineObserveExchangeFree(void **work)
{
  ObserveWork *w = (ObserveWork *)*work;

  PetscFunctionBegin;
  if (!w) PetscFunctionReturn(0);
  PetscCall(PetscFree5(w->stage.rec, w->stage.aux, w->stage.xaux, w->stage.flux, w->stage.grad));
  PetscCall(PetscFree3(w->stage.pairs.i, w->stage.pairs.j, w->stage.pairs.dwr));
  PetscCall(PetscFree(*work));
  PetscFunctionReturn(0);
}

/* The RHS's stage before its first density pass: no density seen yet. */
PetscErrorCode SpamStageInitialize(SpamStage *st)
{
  PetscFunctionBegin;
  st->rhomin = PETSC_MAX_REAL;
  PetscFunctionReturn(0);
}

/* The observers' records and fields, and the densities handed out by SpamSimGetDensity(). */
PetscErrorCode SpamPipelineDestroy(SpamSim sim)
{
  PetscFunctionBegin;
  PetscCall(PetscFree3(sim->obs.rec, sim->obs.rho, sim->obs.T));
  PetscCall(PetscFree5(sim->obs.prho, sim->obs.pu, sim->obs.pkT, sim->obs.pvir, sim->obs.pw2));
  sim->obs.cap = sim->obs.pcap = 0;
  PetscCall(PetscFree(sim->obs.density));
  sim->obs.density_cap = 0;
  PetscFunctionReturn(0);
}

/* An RHS evaluation made outside the sequencer (the tangent vectors' finite differences) counts in the cost. */
void SpamPipelineCountRHS(SpamSim sim)
{
  sim->rhs_evals++;
}
