/* A new state for a running simulation: positions, velocities and internal energies by particle id. The lists,
   the decomposition and the integrator restart from it as after a rebuild, and the observation starts anew, so
   that energy drifts, averages and balances refer to the new state, not to the scene's first one. */
#include <spam/impl/simimpl.h>
#include <petsc/private/hashmapi.h>
#include <string.h>

/* A restart: each monitor that can takes its record from the checkpoint */
static PetscErrorCode MonitorsLoad(SpamSim sim)
{
  PetscFunctionBegin;
  for (PetscInt m = 0; m < sim->mon.nmonitors; m++) {
    SpamMonitor mon = sim->mon.monitors[m];
    PetscInt    k;
    if (!mon->ops.load) continue;
    for (k = 0; k < sim->ckpt_nblob; k++)
      if (!strcmp(sim->ckpt_blob_name[k], mon->name)) break;
    PetscCheck(k < sim->ckpt_nblob, PetscObjectComm((PetscObject)sim), PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s has no record of the %s monitor: it was written by a run with other options", sim->restart_file, mon->name);
    PetscCall((*mon->ops.load)(mon, sim, sim->ckpt_blob_n[k], sim->ckpt_blob[k]));
  }
  PetscFunctionReturn(0);
}

/* The monitors, in observation order, and their first observation: at set-up and after a new state. */
PetscErrorCode SpamSimMonitorsStart(SpamSim sim)
{
  PetscInt  step;
  PetscReal t;

  PetscFunctionBegin;
  PetscCall(SpamSimMonitorsDestroy(sim)); /* the list, and the wall series (its settings stay) */
  PetscCall(SpamMonitorAddTwin(sim));
  PetscCall(SpamMonitorAddEnergy(sim));
  PetscCall(SpamMonitorAddThermo(sim));
  PetscCall(SpamMonitorAddPrivate(sim));
  PetscCall(SpamMonitorAddWalls(sim));
  PetscCall(SpamMonitorAddFluxes(sim));
  PetscCall(SpamMonitorAddStability(sim));
  PetscCall(SpamMonitorAddTimeStep(sim));
  PetscCall(SpamMonitorAddPrint(sim));
  PetscCall(SpamMonitorAddOutput(sim));
  PetscCall(SpamLyapunovStart(sim)); /* new tangent vectors at this state (a restart's own), and the module's monitor */
  sim->keep_tangent = PETSC_FALSE;
  PetscCall(TSGetStepNumber(sim->ts, &step));
  PetscCall(TSGetTime(sim->ts, &t));
  if (sim->ckpt_restore) { /* a restart: the monitors continue from their records; this step was observed */
    PetscErrorCode ierr;
    sim->ckpt_restore = PETSC_FALSE;
    ierr              = MonitorsLoad(sim);
    for (PetscInt k = 0; k < sim->ckpt_nblob; k++) PetscCall(PetscFree(sim->ckpt_blob[k]));
    sim->ckpt_nblob = 0;
    PetscCall(ierr);
    if (sim->output) { /* the restarted run's output begins with the restart's state */
      PetscCall(SpamOutputWrite(sim));
      PetscCall(SpamMonitorOutputWritten(sim, step));
    }
    PetscFunctionReturn(0);
  }
  PetscCall(SpamSimMonitorsObserveFirst(sim, step, t)); /* a new first observation, even at a step observed before */
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetState - Replaces the particles' positions, velocities and specific internal energies, by id

  Collective

  Input Parameters:
+ sim - the simulation, set up
. n - the number of particles given, on rank 0 (every particle of the run; ignored on the other ranks)
. id - their ids, n, or NULL for the ids 0, ..., n - 1 in order
. x - positions, n x dim, or NULL to keep them
. v - velocities, n x dim, or NULL to keep them
- e - specific internal energies, n, or NULL to keep them

  Notes:
  Only rank 0's arrays are read. The neighbour lists, the decomposition and the integrator restart from the new
  state, and so does the observation: energy drifts, averages and wall balances are taken from here on.

  Level: intermediate

.seealso: SpamSimSetParticles(), SpamSimGetStateArray()
@*/
PetscErrorCode SpamSimSetState(SpamSim sim, PetscInt n, const PetscInt id[], const PetscReal x[], const PetscReal v[], const PetscReal e[])
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt rank;
  PetscInt    dim = sim->model.dim, nloc, bs, *pid, *lid, flags[3], missing = 0;
  PetscReal  *buf, *u;
  PetscHMapI  where;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sim, SPAM_SIM_CLASSID, 1);
  PetscCheck(sim->setupcalled && !sim->ensemble, comm, PETSC_ERR_ORDER, "SpamSimSetState() needs a simulation that is set up (and not an ensemble): before set-up, give the particles with SpamSimSetParticles()");
  PetscCheck(!sim->twin, comm, PETSC_ERR_SUP, "SpamSimSetState() would leave the twin (-spam_twin %s) behind: not supported", sim->twin_type);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) {
    flags[0] = x != NULL;
    flags[1] = v != NULL;
    flags[2] = e != NULL;
    PetscCheck(n == sim->particles.nglobal, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "SpamSimSetState() takes every particle of the run, %" PetscInt_FMT ", got %" PetscInt_FMT, sim->particles.nglobal, n);
  }
  PetscCallMPI(MPI_Bcast(flags, 3, MPIU_INT, 0, comm));
  n = sim->particles.nglobal;
  /* rank 0's arrays, everywhere: ids, then x, v, e */
  PetscCall(PetscMalloc2(n, &pid, n * (2 * dim + 1), &buf));
  if (!rank)
    for (PetscInt p = 0; p < n; p++) {
      pid[p] = id ? id[p] : p;
      for (PetscInt d = 0; d < dim; d++) {
        buf[p * (2 * dim + 1) + d]       = x ? x[p * dim + d] : 0.0;
        buf[p * (2 * dim + 1) + dim + d] = v ? v[p * dim + d] : 0.0;
      }
      buf[p * (2 * dim + 1) + 2 * dim] = e ? e[p] : 0.0;
    }
  PetscCallMPI(MPI_Bcast(pid, (PetscMPIInt)n, MPIU_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(buf, (PetscMPIInt)(n * (2 * dim + 1)), MPIU_REAL, 0, comm));
  PetscCall(PetscHMapICreate(&where));
  for (PetscInt p = 0; p < n; p++) PetscCall(PetscHMapISet(where, pid[p], p));
  /* this rank's own particles (not the ghosts, not the carrier records) */
  PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&lid));
  PetscCall(VecGetArray(sim->X, &u));
  bs   = sim->particles.nstate;
  nloc = sim->particles.nown;
  for (PetscInt p = 0; p < nloc; p++) {
    PetscInt k;
    PetscCall(PetscHMapIGet(where, lid[p], &k)); /* -1: not given */
    if (k < 0) {
      missing++;
      continue;
    }
    for (PetscInt d = 0; d < dim; d++) {
      if (flags[0]) u[p * bs + SPAM_X(dim) + d] = buf[k * (2 * dim + 1) + d];
      if (flags[1]) u[p * bs + SPAM_V(dim) + d] = buf[k * (2 * dim + 1) + dim + d];
    }
    if (flags[2]) u[p * bs + SPAM_E(dim)] = buf[k * (2 * dim + 1) + 2 * dim];
  }
  PetscCall(VecRestoreArray(sim->X, &u));
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&lid));
  PetscCall(PetscHMapIDestroy(&where));
  PetscCall(PetscFree2(pid, buf));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &missing, 1, MPIU_INT, MPI_SUM, comm));
  PetscCheck(!missing, comm, PETSC_ERR_ARG_WRONG, "SpamSimSetState(): %" PetscInt_FMT " particles of the run have no entry among the ids given", missing);
  sim->needs_rebuild = PETSC_TRUE;
  PetscCall(SpamRebuild(sim));
  PetscCall(SpamSimMonitorsStart(sim));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimCheckpoint - Writes the whole state of the run to an HDF5 checkpoint, from which -spam_restart continues

  Collective

  Input Parameters:
+ sim  - the simulation (set up first if it is not)
- file - the checkpoint's name; written as FILE.part and renamed when complete, so that an earlier checkpoint of
         the name stays whole until the new one is

  Options Database Keys:
+ -spam_checkpoint FILE.h5 - the file that -spam_checkpoint_every writes
. -spam_checkpoint_every N - write it after every N-th step (0, the default: never)
- -spam_restart FILE.h5 - set the scene up as usual, then continue from the checkpoint's state

  Notes:
  The checkpoint holds every slot of every particle's state (positions, velocities, e, wall ledgers, integrator
  history, Lyapunov tangent vectors) with its id, type and wall group, the records of the global slots (a
  thermostat's friction), the positions at the last re-neighbouring, the TS's time, step number and step size,
  the Verlet skin and its adaptive state, the pending rebuild, the cost counters, and the writing run's options.
  A restart on as many ranks as wrote the checkpoint rebuilds the same lists in the same order and continues bit
  for bit; on another number of ranks it continues to rounding.

  A restart must be given the options of the run that wrote the checkpoint. Checked, with an error naming the
  file: the scene, -spam_dim, -spam_kernel, -spam_eos, -spam_potential, -spam_model, -spam_h, -spam_mass,
  -spam_seed, -ts_type, -ts_adapt_type, the particle count and the state slots per particle (integrator history,
  -spam_lyapunov vectors, ledgers). The step size is the checkpoint's (-ts_dt is not read again). What may change:
  -ts_max_steps and -ts_max_time (counted from the run's start, not the restart), -spam_output, -spam_output_xyz,
  -spam_output_every, -spam_summary, -spam_monitor, -spam_log and the checkpoint options.

  The monitors' records are in the checkpoint too (the energy series and the internal energy's statistics, the
  wall series, profiles and rate statistics, the time-step estimates, the Lyapunov sums, series and statistics),
  so that the restarted run's summary figures are those of the uninterrupted run: bit for bit on as many ranks
  (the wall profiles, summed onto rank 0 in the checkpoint, may differ in rounding on several). The -spam_monitor
  lines continue without a new first line; -spam_output starts a new file at the restart's state. A twin
  (-spam_twin) and an ensemble are not checkpointed.

  Level: intermediate

.seealso: SpamSimSolve(), SpamSimWrite()
@*/
PetscErrorCode SpamSimCheckpoint(SpamSim sim, const char file[])
{
  size_t len;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sim, SPAM_SIM_CLASSID, 1);
  PetscCall(PetscStrlen(file, &len));
  PetscCheck(len > 0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONG, "SpamSimCheckpoint() needs a file name");
  PetscCall(SpamSimSetUp(sim));
  PetscCheck(!sim->ensemble, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONGSTATE, "An ensemble (-spam_ensemble %" PetscInt_FMT ") holds no particles of its own to checkpoint", sim->ensemble);
  PetscCheck(!sim->twin, PetscObjectComm((PetscObject)sim), PETSC_ERR_SUP, "SpamSimCheckpoint() does not carry the twin (-spam_twin %s): not supported", sim->twin_type);
  PetscCall(SpamCheckpointProbe(sim, file));
  PetscCall(SpamSimCheckpointWrite(sim, file));
  PetscFunctionReturn(0);
}

/* A checkpoint with the monitors' records: each monitor that can save gives its record, which io/ writes with the
   state. Collective. */
PetscErrorCode SpamSimCheckpointWrite(SpamSim sim, const char file[])
{
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  sim->ckpt_nblob = 0;
  for (PetscInt m = 0; m < sim->mon.nmonitors && !ierr; m++) {
    SpamMonitor mon = sim->mon.monitors[m];
    if (!mon->ops.save) continue;
    PetscCheck(sim->ckpt_nblob < 16, PetscObjectComm((PetscObject)sim), PETSC_ERR_SUP, "More than 16 monitors with checkpoint records");
    PetscCall(PetscStrncpy(sim->ckpt_blob_name[sim->ckpt_nblob], mon->name, sizeof(sim->ckpt_blob_name[0])));
    ierr = (*mon->ops.save)(mon, sim, &sim->ckpt_blob_n[sim->ckpt_nblob], &sim->ckpt_blob[sim->ckpt_nblob]);
    if (!ierr) sim->ckpt_nblob++;
  }
  if (!ierr) ierr = SpamCheckpointWrite(sim, file);
  for (PetscInt k = 0; k < sim->ckpt_nblob; k++) PetscCall(PetscFree(sim->ckpt_blob[k]));
  sim->ckpt_nblob = 0;
  PetscCall(ierr);
  PetscFunctionReturn(0);
}
