/* The per-particle work arrays of owned particles and ghosts (records, pass-1 fields, offsets, types, fluxes),
   grown with some slack as the halo or the local count grows: the stage's storage, which the passes fill. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>

PetscErrorCode SpamWorkGrow(SpamSim sim, PetscInt ntotal)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamStage     *stage     = SpamSimStage(sim);

  PetscFunctionBegin;
  if (ntotal <= particles->nalloc) PetscFunctionReturn(0);
  PetscInt cap = PetscMax(ntotal + ntotal / 4, 64);
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * particles->nvar, &stage->rec));
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * SPAM_NAUX, &stage->aux));
  if (model->nxaux) PetscCall(PetscRealloc(sizeof(PetscReal) * cap * model->nxaux, &stage->xaux));
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * model->dim, &particles->offset));
  PetscCall(PetscRealloc(sizeof(PetscInt) * cap, &stage->ptype));
  PetscCall(PetscRealloc(sizeof(PetscInt) * cap, &stage->pgroup));
  if (model->transport) {
    PetscCall(PetscRealloc(sizeof(PetscReal) * cap * model->nflux, &stage->flux));
    PetscCall(PetscRealloc(sizeof(PetscReal) * cap * (model->dim * model->dim + model->dim), &stage->grad));
  }
  particles->nalloc = cap;
  PetscFunctionReturn(0);
}

/* The owned particles' wrap offsets (positions stay unwrapped in the state) and their type and group views, at
   a rebuild: u the swarm's records of stride bs. */
PetscErrorCode SpamWorkLoadOwned(SpamSim sim, PetscInt n, PetscInt bs, const PetscReal u[], const PetscInt type[], const PetscInt group[])
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamStage     *stage     = SpamSimStage(sim);
  const PetscInt dim       = model->dim;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < n; p++) {
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal x = u[p * bs + d], off = 0.0;
      if (particles->periodic[d]) off = -particles->L[d] * PetscFloorReal((x - particles->box_lo[d]) / particles->L[d]);
      particles->offset[p * dim + d] = off;
    }
    stage->ptype[p]  = type[p];
    stage->pgroup[p] = group[p];
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamWorkDestroy(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamStage     *stage     = SpamSimStage(sim);

  PetscFunctionBegin;
  PetscCall(PetscFree(stage->rec));
  PetscCall(PetscFree(stage->aux));
  PetscCall(PetscFree(stage->xaux));
  PetscCall(PetscFree(particles->offset));
  PetscCall(PetscFree(stage->ptype));
  PetscCall(PetscFree(stage->pgroup));
  PetscCall(PetscFree(stage->flux));
  PetscCall(PetscFree(stage->grad));
  particles->nalloc = 0;
  PetscFunctionReturn(0);
}
