/* The per-particle work arrays of owned particles and ghosts (records, pass-1 fields, offsets, types, fluxes),
   grown with some slack as the halo or the local count grows: the stage's storage, which the passes fill. */
#include <spam/impl/simimpl.h>

PetscErrorCode SpamWorkGrow(SpamSim sim, PetscInt ntotal)
{
  PetscFunctionBegin;
  if (ntotal <= sim->nalloc) PetscFunctionReturn(0);
  PetscInt cap = PetscMax(ntotal + ntotal / 4, 64);
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * sim->nvar, &sim->stage.rec));
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * SPAM_NAUX, &sim->stage.aux));
  if (sim->model.nxaux) PetscCall(PetscRealloc(sizeof(PetscReal) * cap * sim->model.nxaux, &sim->stage.xaux));
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * sim->model.dim, &sim->offset));
  PetscCall(PetscRealloc(sizeof(PetscInt) * cap, &sim->stage.ptype));
  PetscCall(PetscRealloc(sizeof(PetscInt) * cap, &sim->stage.pgroup));
  if (sim->model.transport) {
    PetscCall(PetscRealloc(sizeof(PetscReal) * cap * sim->model.nflux, &sim->stage.flux));
    PetscCall(PetscRealloc(sizeof(PetscReal) * cap * (sim->model.dim * sim->model.dim + sim->model.dim), &sim->stage.grad));
  }
  sim->nalloc = cap;
  PetscFunctionReturn(0);
}

/* The owned particles' wrap offsets (positions stay unwrapped in the state) and their type and group views, at
   a rebuild: u the swarm's records of stride bs. */
PetscErrorCode SpamWorkLoadOwned(SpamSim sim, PetscInt n, PetscInt bs, const PetscReal u[], const PetscInt type[], const PetscInt group[])
{
  const PetscInt dim = sim->model.dim;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < n; p++) {
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal x = u[p * bs + d], off = 0.0;
      if (sim->periodic[d]) off = -sim->L[d] * PetscFloorReal((x - sim->box_lo[d]) / sim->L[d]);
      sim->offset[p * dim + d] = off;
    }
    sim->stage.ptype[p]  = type[p];
    sim->stage.pgroup[p] = group[p];
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamWorkDestroy(SpamSim sim)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(sim->stage.rec));
  PetscCall(PetscFree(sim->stage.aux));
  PetscCall(PetscFree(sim->stage.xaux));
  PetscCall(PetscFree(sim->offset));
  PetscCall(PetscFree(sim->stage.ptype));
  PetscCall(PetscFree(sim->stage.pgroup));
  PetscCall(PetscFree(sim->stage.flux));
  PetscCall(PetscFree(sim->stage.grad));
  sim->nalloc = 0;
  PetscFunctionReturn(0);
}
