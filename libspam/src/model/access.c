/* The public accessors of a simulation: its PETSc objects, sizes, time, energies, cost and borrowed views of the
   owned particles. */
#include <spam/impl/simimpl.h>

/* An ensemble (-spam_ensemble) runs its members and keeps only their figures. */
static PetscErrorCode CheckParticles(SpamSim sim, const char what[])
{
  PetscFunctionBegin;
  PetscCheck(!sim->ensemble, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONGSTATE, "An ensemble (-spam_ensemble %" PetscInt_FMT ") holds no %s of its own: read its figures, or have the members write theirs with -spam_ensemble_member_files",
             sim->ensemble, what);
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetTS - Gets the TS that advances the simulation

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. ts - the TS (owned by the simulation; PETSc's TS options act on it)

  Level: intermediate

.seealso: SpamSimGetSolution()
@*/
PetscErrorCode SpamSimGetTS(SpamSim sim, TS *ts)
{
  PetscFunctionBegin;
  *ts = sim->ts;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetSwarm - Gets the DMSwarm that holds the particles

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. sw - the swarm (its field "u" holds the state, borrowed by the TS between re-neighbourings)

  Level: intermediate

.seealso: SpamSimGetSolution()
@*/
PetscErrorCode SpamSimGetSwarm(SpamSim sim, DM *sw)
{
  PetscFunctionBegin;
  *sw = sim->particles.swarm;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetSolution - Gets the TS state vector: the swarm's field "u", nstate reals a particle

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. X - the vector, replaced at every re-neighbouring: take it again after each step

  Level: intermediate

.seealso: SpamSimGetStateArray()
@*/
PetscErrorCode SpamSimGetSolution(SpamSim sim, Vec *X)
{
  PetscFunctionBegin;
  *X = sim->X;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetDimension - Gets the space dimension

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. dim - 1, 2 or 3

  Level: beginner

.seealso: SpamSimGetLocalSize()
@*/
PetscErrorCode SpamSimGetDimension(SpamSim sim, PetscInt *dim)
{
  PetscFunctionBegin;
  *dim = sim->model.dim;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetLocalSize - Gets the number of particles this rank owns

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. n - the owned count (the global state slots' records are not counted)

  Level: beginner

.seealso: SpamSimGetGlobalSize()
@*/
PetscErrorCode SpamSimGetLocalSize(SpamSim sim, PetscInt *n)
{
  PetscFunctionBegin;
  *n = sim->particles.nown;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetGlobalSize - Gets the number of particles on all ranks

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. n - the global count

  Level: beginner

.seealso: SpamSimGetLocalSize()
@*/
PetscErrorCode SpamSimGetGlobalSize(SpamSim sim, PetscInt *n)
{
  PetscFunctionBegin;
  *n = sim->particles.nglobal;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetTime - Gets the simulated time

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. t - the time

  Level: beginner

.seealso: SpamSimGetStepNumber()
@*/
PetscErrorCode SpamSimGetTime(SpamSim sim, PetscReal *t)
{
  PetscFunctionBegin;
  if (sim->ensemble) { /* its members' final time (0 before they ran) */
    *t = sim->ensemble_time;
    PetscFunctionReturn(0);
  }
  PetscCall(TSGetTime(sim->ts, t));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetStepNumber - Gets the number of steps taken

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. step - the step count

  Level: beginner

.seealso: SpamSimGetTime()
@*/
PetscErrorCode SpamSimGetStepNumber(SpamSim sim, PetscInt *step)
{
  PetscFunctionBegin;
  if (sim->ensemble) { /* its members' step count (0 before they ran) */
    *step = sim->ensemble_steps;
    PetscFunctionReturn(0);
  }
  PetscCall(TSGetStepNumber(sim->ts, step));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetEnergies - Computes the energies and momentum of the present state

  Collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. en - kinetic, internal, potential and total energy and the momentum, over all ranks

  Level: beginner

.seealso: SpamSimGetFigure()
@*/
PetscErrorCode SpamSimGetEnergies(SpamSim sim, SpamEnergies *en)
{
  const PetscReal *u;

  PetscFunctionBegin;
  PetscCall(CheckParticles(sim, "energies"));
  PetscCall(VecGetArrayRead(sim->X, &u));
  PetscCall(SpamComputeEnergies(sim, u, en));
  PetscCall(VecRestoreArrayRead(sim->X, &u));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetBox - Gets the box the particles live in

  Not Collective

  Input Parameter:
. sim - the simulation (set up)

  Output Parameters:
+ lo - its lower corner, one value per dimension
- hi - its upper corner

  Level: beginner

.seealso: SpamSimGetDimension(), SpamSimGetGridFields()
@*/
PetscErrorCode SpamSimGetBox(SpamSim sim, PetscReal lo[], PetscReal hi[])
{
  PetscFunctionBegin;
  PetscCall(CheckParticles(sim, "box"));
  for (PetscInt d = 0; d < sim->model.dim; d++) {
    lo[d] = sim->particles.box_lo[d];
    hi[d] = sim->particles.box_hi[d];
  }
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetPeriodic - Gets whether the box is periodic in each direction

  Not Collective

  Input Parameter:
. sim - the simulation (set up)

  Output Parameter:
. periodic - one value per dimension

  Level: beginner

.seealso: SpamSimGetBox()
@*/
PetscErrorCode SpamSimGetPeriodic(SpamSim sim, PetscBool periodic[])
{
  PetscFunctionBegin;
  PetscCall(CheckParticles(sim, "box"));
  for (PetscInt d = 0; d < sim->model.dim; d++) periodic[d] = sim->particles.periodic[d];
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetGridFields - Computes smoothed fields of the present state on the nodes of a grid over the box

  Collective

  Input Parameters:
+ sim - the simulation
- n - the cells of the grid in each direction (one per dimension); its nodes are the cells' centres

  Output Parameters:
+ rho - the density rho(X) = sum_j m_j w(|X - x_j|) at each node, x fastest (n[0] n[1] ... values), on every rank
- mom - the momentum density sum_j m_j v_j w(|X - x_j|), dim values a node, or NULL

  Notes:
  Each rank sweeps the nodes of its subdomain over its particles and their ghosts; the fields do not depend on
  the number of ranks beyond rounding.

  Level: intermediate

.seealso: SpamSimGetDensity(), SpamSimGetEnergies()
@*/
PetscErrorCode SpamSimGetGridFields(SpamSim sim, const PetscInt n[], PetscReal rho[], PetscReal mom[])
{
  const PetscReal *u;

  PetscFunctionBegin;
  PetscCall(CheckParticles(sim, "grid fields"));
  for (PetscInt d = 0; d < sim->model.dim; d++)
    PetscCheck(n[d] >= 1, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "SpamSimGetGridFields: the grid needs at least one cell in each direction, got %" PetscInt_FMT " in direction %" PetscInt_FMT, n[d], d);
  PetscCall(VecGetArrayRead(sim->X, &u));
  PetscCall(SpamPipelineObserveGrid(sim, u, n, rho, mom));
  PetscCall(VecRestoreArrayRead(sim->X, &u));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetCost - Gets what the run has cost so far

  Collective

  Input Parameter:
. sim - the simulation

  Output Parameters:
+ wall - wall seconds spent stepping
. rhs - RHS evaluations
- pairs - pair evaluations over all ranks

  Level: beginner

.seealso: SpamSimViewFigures()
@*/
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

/*@C
  SpamSimGetStateArray - Borrows the owned particles' state, stride nstate: positions (dim), velocities (dim), e, then ledgers and slots

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameters:
+ u - the array, valid until SpamSimRestoreStateArray() and the next step
- stride - the reals per particle

  Level: intermediate

.seealso: SpamSimRestoreStateArray()
@*/
PetscErrorCode SpamSimGetStateArray(SpamSim sim, const PetscReal **u, PetscInt *stride)
{
  PetscFunctionBegin;
  PetscCall(CheckParticles(sim, "particle state"));
  PetscCall(VecGetArrayRead(sim->X, u));
  if (stride) *stride = sim->particles.nstate;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimRestoreStateArray - Returns the array of SpamSimGetStateArray()

  Not collective

  Input Parameters:
+ sim - the simulation
- u - the array

  Level: intermediate

.seealso: SpamSimGetStateArray()
@*/
PetscErrorCode SpamSimRestoreStateArray(SpamSim sim, const PetscReal **u)
{
  PetscFunctionBegin;
  PetscCall(VecRestoreArrayRead(sim->X, u));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetDensity - Computes the densities of the owned particles at the present state

  Collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. rho - the densities, valid until the next call

  Level: beginner

.seealso: SpamSimGetStateArray()
@*/
/* Densities at the current state, in a work array valid until the next evaluation (stride 1). */
PetscErrorCode SpamSimGetDensity(SpamSim sim, const PetscReal **rho)
{
  const PetscReal *u;
  static PetscReal dummy = 0.0;

  PetscFunctionBegin;
  PetscCall(CheckParticles(sim, "densities"));
  PetscCall(VecGetArrayRead(sim->X, &u));
  PetscCall(SpamPipelineObserveDensity(sim, u));
  PetscCall(VecRestoreArrayRead(sim->X, &u));
  if (sim->obs.density_cap < sim->particles.nown) {
    PetscCall(PetscFree(sim->obs.density));
    sim->obs.density_cap = sim->particles.nown;
    PetscCall(PetscMalloc1(sim->obs.density_cap, &sim->obs.density));
  }
  for (PetscInt p = 0; p < sim->particles.nown; p++) sim->obs.density[p] = sim->obs.rho[p];
  *rho = sim->particles.nown ? sim->obs.density : &dummy;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetParticleIds - Gets the ids of the owned particles, in state order

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. id - the ids (0 to N-1), valid until the next re-neighbouring

  Level: beginner

.seealso: SpamSimGetParticleTypes()
@*/
PetscErrorCode SpamSimGetParticleIds(SpamSim sim, const PetscInt **id)
{
  PetscInt *f;

  PetscFunctionBegin;
  PetscCall(CheckParticles(sim, "particles"));
  /* the swarm's field memory stays put between migrations; no field is held active */
  PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&f));
  *id = f;
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&f));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetParticleTypes - Gets the types of the owned particles (SpamParticleType), in state order

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. type - the types, valid until the next re-neighbouring

  Level: beginner

.seealso: SpamSimGetParticleIds()
@*/
PetscErrorCode SpamSimGetParticleTypes(SpamSim sim, const PetscInt **type)
{
  PetscFunctionBegin;
  PetscCall(CheckParticles(sim, "particles"));
  *type = sim->stage.ptype;
  PetscFunctionReturn(0);
}
