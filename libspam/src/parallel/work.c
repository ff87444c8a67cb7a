/* The per-particle work arrays of owned particles and ghosts (records, pass-1 fields, offsets, types, fluxes),
   grown with some slack as the halo or the local count grows. */
#include <spam/impl/simimpl.h>

PetscErrorCode SpamWorkGrow(SpamSim sim, PetscInt ntotal)
{
  PetscFunctionBegin;
  if (ntotal <= sim->nalloc) PetscFunctionReturn(0);
  PetscInt cap = PetscMax(ntotal + ntotal / 4, 64);
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * sim->nvar, &sim->rec));
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * SPAM_NAUX, &sim->aux));
  if (sim->nxaux) PetscCall(PetscRealloc(sizeof(PetscReal) * cap * sim->nxaux, &sim->xaux));
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * sim->dim, &sim->offset));
  PetscCall(PetscRealloc(sizeof(PetscInt) * cap, &sim->ptype));
  PetscCall(PetscRealloc(sizeof(PetscInt) * cap, &sim->pgroup));
  if (sim->transport) {
    PetscCall(PetscRealloc(sizeof(PetscReal) * cap * sim->nflux, &sim->flux));
    PetscCall(PetscRealloc(sizeof(PetscReal) * cap * (sim->dim * sim->dim + sim->dim), &sim->grad));
  }
  sim->nalloc = cap;
  PetscFunctionReturn(0);
}
