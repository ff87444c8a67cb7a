/* Energies and momentum of a state: kinetic and internal from the records, potential from a pair pass. */
#include <spam/impl/simimpl.h>
#include "../interact/body.h"

PetscErrorCode SpamComputeEnergies(SpamSim sim, const PetscReal u[], SpamEnergies *en)
{
  PetscInt  dim = sim->model.dim, bs = sim->nstate;
  PetscReal loc[3 + SPAM_MAX_DIM] = {0, 0, 0, 0, 0, 0}, glob[3 + SPAM_MAX_DIM], m = sim->model.mass, epair, eterms;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < sim->nown; p++) {
    const PetscReal *up = &u[p * bs];
    if (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_WALL) continue;
    if (sim->model.mass_typed) m = sim->model.type_mass[sim->stage.ptype[p]];
    for (PetscInt d = 0; d < dim; d++) {
      loc[0] += 0.5 * m * up[SPAM_V(dim) + d] * up[SPAM_V(dim) + d];
      loc[3 + d] += m * up[SPAM_V(dim) + d];
    }
    if (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_FLUID) loc[1] += m * up[SPAM_E(dim)];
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
