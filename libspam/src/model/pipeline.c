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
  PetscInt  dim = sim->model.dim, nvar = sim->nvar, bs = sim->nstate;
  PetscReal maxd2 = 0.0;

  for (PetscInt p = 0; p < sim->nown; p++) {
    PetscReal       *r = &rec[p * nvar], d2 = 0.0;
    const PetscReal *up = &u[p * bs];
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal dd = up[d] - sim->nbr.xref[p * dim + d];
      r[d]         = up[d] + sim->offset[p * dim + d];
      d2 += dd * dd;
    }
    for (PetscInt k = dim; k < nvar; k++) r[k] = up[k];
    maxd2 = PetscMax(maxd2, d2);
  }
  return maxd2;
}

/* The RHS's owned records at the state u. */
PetscErrorCode SpamPipelineLoadOwned(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  /* a stage beyond half the skin makes the lists stale: the step is redone after a rebuild */
  if (LoadRecords(sim, u, sim->stage.rec) > 0.25 * sim->skin * sim->skin) sim->list_overrun = PETSC_TRUE;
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
   refreshed on the ghosts. */
static PetscErrorCode PassesBeforeRates(SpamSim sim)
{
  PetscFunctionBegin;
  PetscCall(SpamPairTableFill(sim, sim->model.has_fluid));
  if (sim->model.has_fluid) {
    PetscCall(SpamPassDensity(sim));
    for (PetscInt t = 0; t < sim->model.nterms; t++)
      if (sim->model.terms[t]->ops.density) PetscCall((*sim->model.terms[t]->ops.density)(sim->model.terms[t], sim));
    PetscCall(SpamHaloRefreshAux(sim));
  }
  if (sim->model.transport) {
    PetscCall(SpamPassGradients(sim));
    PetscCall(SpamHaloRefreshFlux(sim));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPipelineRHS(SpamSim sim, const PetscReal u[], PetscReal f[])
{
  PetscFunctionBegin;
  PetscCall(SpamGlobalSlotsShare(sim, u, sim->gslot));
  PetscCall(SpamPipelineLoad(sim, u));
  PetscCall(PassesBeforeRates(sim));
  sim->pair_evals += sim->stage.pairs.npairs;
  PetscCall(SpamPassRates(sim, f));
  for (PetscInt t = 0; t < sim->model.nterms; t++)
    if (sim->model.terms[t]->ops.particle) PetscCall((*sim->model.terms[t]->ops.particle)(sim->model.terms[t], sim, f));
  /* slots past the ledger (integrator history, module slots) are their owners' */
  for (PetscInt p = 0; p < sim->nown; p++)
    for (PetscInt k = sim->nvar + sim->model.nledger; k < sim->nstate; k++) f[p * sim->nstate + k] = 0.0;
  if (sim->nglobal_slots) { /* the terms' global slots, in the records after rank 0's particles */
    for (PetscInt k = 0; k < sim->nglobal_slots; k++) sim->gdot[k] = 0.0;
    for (PetscInt t = 0; t < sim->model.nterms; t++)
      if (sim->model.terms[t]->ops.global) PetscCall((*sim->model.terms[t]->ops.global)(sim->model.terms[t], sim, sim->gdot));
    for (PetscInt k = 0; k < sim->ncarrier_local * sim->nstate; k++) f[sim->nown * sim->nstate + k] = k < sim->nglobal_slots ? sim->gdot[k] : 0.0;
  }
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
  PetscInt ntot = sim->nown + sim->halo.nghost;

  PetscFunctionBegin;
  if (sim->obs.cap < ntot) {
    PetscCall(PetscFree3(sim->obs.rec, sim->obs.rho, sim->obs.T));
    sim->obs.cap = ntot + ntot / 4 + 1;
    PetscCall(PetscMalloc3(sim->obs.cap * sim->nvar, &sim->obs.rec, sim->obs.cap, &sim->obs.rho, sim->obs.cap, &sim->obs.T));
  }
  (void)LoadRecords(sim, u, sim->obs.rec);
  PetscCall(SpamHaloRefreshRecords(sim, sim->obs.rec));
  PetscFunctionReturn(0);
}

/* Densities and kT of the owned particles at the state u, into sim->obs.rho and sim->obs.T. Collective. */
PetscErrorCode SpamPipelineObserveDensity(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(ObserveLoad(sim, u));
  PetscCall(SpamPairsSweepDensity(sim, sim->obs.rec, sim->obs.rho));
  for (PetscInt p = 0; p < sim->nown; p++) {
    PetscReal Prho2, P;
    (void)sim->model.eos->state(sim->model.eos, sim->obs.rho[p], sim->obs.rec[p * sim->nvar + SPAM_E(sim->model.dim)], &Prho2, &P, &sim->obs.T[p]);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode PrivateAlloc(SpamSim sim)
{
  PetscInt ntot = sim->nown + sim->halo.nghost;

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
  PetscCall(SpamPairsSweepPrivate(sim, sim->obs.rec, sim->obs.prho, sim->obs.pu, sim->obs.pkT, sim->obs.pw2));
  PetscFunctionReturn(0);
}

/* Each owned particle's half of its md pairs' virials r_ij . F_ij, into sim->obs.pvir. Collective. */
PetscErrorCode SpamPipelineObserveVirialShares(SpamSim sim, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(ObserveLoad(sim, u));
  PetscCall(PrivateAlloc(sim));
  PetscCall(SpamPairsSweepVirialShares(sim, sim->obs.rec, sim->obs.pvir));
  PetscFunctionReturn(0);
}

/* Each owned particle's phi/2 of its md pairs at the state u, into share (owned + ghosts). Collective. */
PetscErrorCode SpamPipelineObservePotentialShares(SpamSim sim, const PetscReal u[], PetscReal share[])
{
  PetscFunctionBegin;
  PetscCall(ObserveLoad(sim, u));
  PetscCall(SpamPairsSweepPotentialShares(sim, sim->obs.rec, share));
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

  PetscFunctionBegin;
  if (sim->model.has_atoms) {
    PetscCall(ObserveLoad(sim, u));
    PetscCall(SpamPairsSweepPotential(sim, sim->obs.rec, &loc[0]));
  }
  for (PetscInt t = 0; t < sim->model.nterms; t++)
    if (sim->model.terms[t]->ops.energy) {
      PetscReal e;
      PetscCall((*sim->model.terms[t]->ops.energy)(sim->model.terms[t], sim, u, &e));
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
      PetscCall((*sim->model.terms[t]->ops.virial)(sim->model.terms[t], sim, u, &w));
      loc += w;
    }
  PetscCall(MPIU_Allreduce(&loc, virial, 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscFunctionReturn(0);
}

/* The observers' copies of the RHS's work arrays, swapped in while an observer runs the passes, so that
   observing leaves what the RHS built (and its stage figures) as it was. */
typedef struct {
  PetscInt      cap, capx, ng;
  PetscReal    *rec, *aux, *xaux, *flux, *grad;
  SpamPairTable pairs;
} ObserveWork;

static void SwapWork(SpamSim sim, ObserveWork *w)
{
  PetscReal    *p;
  SpamPairTable t;

#define SWAP(a, b) (p = (a), (a) = (b), (b) = p)
  SWAP(sim->stage.rec, w->rec);
  SWAP(sim->stage.aux, w->aux);
  SWAP(sim->stage.xaux, w->xaux);
  SWAP(sim->stage.flux, w->flux);
  SWAP(sim->stage.grad, w->grad);
#undef SWAP
  t                = sim->stage.pairs;
  sim->stage.pairs = w->pairs;
  w->pairs         = t;
}

/* The exchange of every interacting pair at the state u (force and power, pairs/passes.c), through the passes
   the RHS runs up to its pair rates, on arrays of the observer's own. Collective. */
PetscErrorCode SpamPipelineObserveExchange(SpamSim sim, const PetscReal u[], void **work, SpamPairVisit visit, void *ctx)
{
  ObserveWork *wp;
  PetscInt     cap = sim->nalloc, ng = sim->model.dim * sim->model.dim + sim->model.dim;
  PetscBool    overrun = sim->list_overrun;
  PetscReal    c2 = sim->stage.c2max, rhomin = sim->stage.rhomin, irho = sim->stage.eos_invalid_rho, ie = sim->stage.eos_invalid_e;
  PetscInt     inv = sim->stage.eos_invalid, invi = sim->stage.eos_invalid_index;

  PetscFunctionBegin;
  if (!*work) PetscCall(PetscNew((ObserveWork **)work));
  wp = (ObserveWork *)*work;
#define w (*wp)
  if (w.cap < cap || w.ng != ng) {
    PetscCall(PetscFree5(w.rec, w.aux, w.xaux, w.flux, w.grad));
    PetscCall(PetscMalloc5(cap * sim->nvar, &w.rec, cap * SPAM_NAUX, &w.aux, cap * sim->model.nxaux + 1, &w.xaux, cap * (sim->model.nflux + 1), &w.flux, cap * ng, &w.grad));
    w.cap = cap;
    w.ng  = ng;
  }
  if (w.pairs.cap < sim->stage.pairs.cap) {
    PetscCall(PetscFree3(w.pairs.i, w.pairs.j, w.pairs.dwr));
    w.pairs.cap = sim->stage.pairs.cap;
    PetscCall(PetscMalloc3(w.pairs.cap, &w.pairs.i, w.pairs.cap, &w.pairs.j, w.pairs.cap, &w.pairs.dwr));
  }
  w.pairs.npairs = w.pairs.nsym = 0;
  SwapWork(sim, &w);
  (void)LoadRecords(sim, u, sim->stage.rec);
  PetscCall(SpamHaloRefreshRecords(sim, sim->stage.rec));
  PetscCall(PassesBeforeRates(sim));
  PetscCall(SpamPairsVisitExchange(sim, visit, ctx));
  SwapWork(sim, &w);
#undef w
  sim->list_overrun            = overrun;
  sim->stage.c2max             = c2;
  sim->stage.rhomin            = rhomin;
  sim->stage.eos_invalid       = inv;
  sim->stage.eos_invalid_index = invi;
  sim->stage.eos_invalid_rho   = irho;
  sim->stage.eos_invalid_e     = ie;
  PetscFunctionReturn(0);
}

/* The caller's copies of SpamPipelineObserveExchange, freed. */
PetscErrorCode SpamPipelineObserveExchangeFree(void **work)
{
  ObserveWork *w = (ObserveWork *)*work;

  PetscFunctionBegin;
  if (!w) PetscFunctionReturn(0);
  PetscCall(PetscFree5(w->rec, w->aux, w->xaux, w->flux, w->grad));
  PetscCall(PetscFree3(w->pairs.i, w->pairs.j, w->pairs.dwr));
  PetscCall(PetscFree(*work));
  PetscFunctionReturn(0);
}
