/* Energies and momentum of a state: kinetic and internal from the records, potential from a pair pass. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>
#include "../interact/body.h"

PetscErrorCode SpamComputeEnergies(SpamSim sim, const PetscReal u[], SpamEnergies *en)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamStage     *stage     = SpamSimStage(sim);
  PetscInt       dim = model->dim, bs = particles->nstate;
  PetscReal      loc[3 + SPAM_MAX_DIM] = {0, 0, 0, 0, 0, 0}, glob[3 + SPAM_MAX_DIM], m = model->mass, epair, eterms;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < particles->nown; p++) {
    const PetscReal *up = &u[p * bs];
    if (SpamModelTypeClass(model, stage->ptype[p]) == SPAM_TYPE_WALL) continue;
    if (model->mass_typed) m = model->type_mass[stage->ptype[p]];
    for (PetscInt d = 0; d < dim; d++) {
      loc[0] += 0.5 * m * up[SPAM_V(dim) + d] * up[SPAM_V(dim) + d];
      loc[3 + d] += m * up[SPAM_V(dim) + d];
    }
    if (SpamModelTypeClass(model, stage->ptype[p]) == SPAM_TYPE_FLUID) loc[1] += m * up[SPAM_E(dim)];
  }
  PetscCall(MPIU_Allreduce(loc, glob, 3 + SPAM_MAX_DIM, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(SpamPipelineObservePotential(sim, u, &epair, &eterms));
  en->kinetic   = glob[0];
  en->internal  = glob[1];
  en->potential = eterms + epair; /* the terms' (gravity) and the pair potential's */
  en->total     = en->kinetic + en->internal + en->potential;
  for (PetscInt d = 0; d < 3; d++) en->momentum[d] = d < dim ? glob[3 + d] : 0.0;
  PetscFunctionReturn(0);
}
