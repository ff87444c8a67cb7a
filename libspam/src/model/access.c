/* The public accessors of a simulation: its PETSc objects, sizes, time, energies, cost and borrowed views of the
   owned particles. */
#include <spam/impl/simimpl.h>

PetscErrorCode SpamSimGetTS(SpamSim sim, TS *ts)
{
  PetscFunctionBegin;
  *ts = sim->ts;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetSwarm(SpamSim sim, DM *sw)
{
  PetscFunctionBegin;
  *sw = sim->swarm;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetSolution(SpamSim sim, Vec *X)
{
  PetscFunctionBegin;
  *X = sim->X;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetDimension(SpamSim sim, PetscInt *dim)
{
  PetscFunctionBegin;
  *dim = sim->dim;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetLocalSize(SpamSim sim, PetscInt *n)
{
  PetscFunctionBegin;
  *n = sim->nown;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetGlobalSize(SpamSim sim, PetscInt *n)
{
  PetscFunctionBegin;
  *n = sim->nglobal;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetTime(SpamSim sim, PetscReal *t)
{
  PetscFunctionBegin;
  PetscCall(TSGetTime(sim->ts, t));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetStepNumber(SpamSim sim, PetscInt *step)
{
  PetscFunctionBegin;
  PetscCall(TSGetStepNumber(sim->ts, step));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetEnergies(SpamSim sim, SpamEnergies *en)
{
  const PetscReal *u;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(sim->X, &u));
  PetscCall(SpamComputeEnergies(sim, u, en));
  PetscCall(VecRestoreArrayRead(sim->X, &u));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetCost(SpamSim sim, PetscReal *wall, PetscInt64 *rhs, PetscInt64 *pairs)
{
  PetscInt64 loc[2] = {sim->rhs_evals, sim->pair_evals}, glob[2];

  PetscFunctionBegin;
  PetscCallMPI(MPI_Allreduce(loc, glob, 2, MPIU_INT64, MPI_SUM, PetscObjectComm((PetscObject)sim)));
  if (wall) *wall = sim->wall_seconds;
  if (rhs) *rhs = sim->rhs_evals;
  if (pairs) *pairs = glob[1];
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetStateArray(SpamSim sim, const PetscReal **u, PetscInt *stride)
{
  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(sim->X, u));
  if (stride) *stride = sim->nstate;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimRestoreStateArray(SpamSim sim, const PetscReal **u)
{
  PetscFunctionBegin;
  PetscCall(VecRestoreArrayRead(sim->X, u));
  PetscFunctionReturn(0);
}

/* Densities at the current state, in a work array valid until the next evaluation (stride 1). */
PetscErrorCode SpamSimGetDensity(SpamSim sim, const PetscReal **rho)
{
  const PetscReal *u;
  static PetscReal dummy = 0.0;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(sim->X, &u));
  PetscCall(SpamPipelineObserveDensity(sim, u));
  PetscCall(VecRestoreArrayRead(sim->X, &u));
  if (sim->density_cap < sim->nown) {
    PetscCall(PetscFree(sim->density));
    sim->density_cap = sim->nown;
    PetscCall(PetscMalloc1(sim->density_cap, &sim->density));
  }
  for (PetscInt p = 0; p < sim->nown; p++) sim->density[p] = sim->obs.rho[p];
  *rho = sim->nown ? sim->density : &dummy;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetParticleIds(SpamSim sim, const PetscInt **id)
{
  PetscInt *f;

  PetscFunctionBegin;
  /* the swarm's field memory stays put between migrations; no field is held active */
  PetscCall(DMSwarmGetField(sim->swarm, "id", NULL, NULL, (void **)&f));
  *id = f;
  PetscCall(DMSwarmRestoreField(sim->swarm, "id", NULL, NULL, (void **)&f));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimGetParticleTypes(SpamSim sim, const PetscInt **type)
{
  PetscFunctionBegin;
  *type = sim->ptype;
  PetscFunctionReturn(0);
}
