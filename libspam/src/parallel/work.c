/* The per-particle work arrays of owned particles and ghosts (records, pass-1 fields, offsets, types, fluxes),
   grown with some slack as the halo or the local count grows. */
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
