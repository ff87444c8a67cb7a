/* Time stepping: TSStep one step at a time, so that re-neighbouring (which may migrate particles and
   resize the state) happens between steps, observers see every step, and a twin run keeps lockstep. */
#include <spam/impl/simimpl.h>

/* One accepted step. The state before it is kept: if a stage moved some particle past half the skin,
   the lists were stale, so the step is taken again from that state after a rebuild. */
static PetscErrorCode SpamSimOneStep(SpamSim sim)
{
  TSConvergedReason reason;
  PetscInt          step0, step, nloc;
  PetscReal         t0, dt0, t;
  PetscBool         redo = PETSC_TRUE, fixed;
  TSAdapt           adapt;

  PetscFunctionBegin;
  PetscCall(TSGetStepNumber(sim->ts, &step0));
  PetscCall(TSGetTime(sim->ts, &t0));
  PetscCall(TSGetTimeStep(sim->ts, &dt0));
  PetscCall(TSGetAdapt(sim->ts, &adapt));
  PetscCall(PetscObjectTypeCompare((PetscObject)adapt, TSADAPTNONE, &fixed));
  if (!fixed && sim->mon.vmax2 > 0.0) {
    /* adaptive steps no longer than the skin allows at the present speeds: a longer proposal of the
       controller would be found stale and redone, at half the size, step after step */
    dt0 = PetscMin(dt0, 0.4 * sim->lists.skin / PetscSqrtReal(sim->mon.vmax2));
    PetscCall(TSSetTimeStep(sim->ts, dt0));
  }
  for (PetscInt attempt = 0; redo; attempt++) {
    /* a second overrun right after a rebuild means the step itself is longer than the skin allows:
       an adaptive scheme retries with half the step; with a fixed step the skin grows (the step is the
       user's), and only once it is as large as the subdomains allow does the run stop as unstable */
    PetscCheck(fixed || attempt < 10, PetscObjectComm((PetscObject)sim), PETSC_ERR_NOT_CONVERGED, "A particle moves more than half the Verlet skin -spam_skin %g within one step of %g: increase -spam_skin", (double)sim->lists.skin, (double)dt0);
    if (fixed && attempt >= 2) {
      PetscBool grown;
      PetscCall(SpamSkinGrow(sim, step0 + 1, &grown));
      if (!grown) {
        {
          const PetscReal *u;
          PetscCall(VecGetArrayRead(sim->X, &u));
          PetscCall(SpamStabilityStop(sim, step0 + 1, 4, u)); /* reason 4: the jump past the skin */
          PetscCall(VecRestoreArrayRead(sim->X, &u));
        }
        PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "UNSTABLE at step %" PetscInt_FMT ": a particle jumps more than half the Verlet skin %g (-spam_skin %g, grown to the most the subdomains allow) in one step of %g; the run stops here\n", step0 + 1,
                              (double)sim->lists.skin, (double)sim->lists.skin_start, (double)dt0));
        break;
      }
    }
    if (!fixed && attempt >= 2) dt0 *= 0.5;
    if (attempt) {
      PetscReal *u;
      /* the whole local state as saved (no rebuild since): the particles and the global slots' carrier
         records (a thermostat's zeta and reservoir), which would otherwise keep the rejected step's values */
      PetscCall(VecGetLocalSize(sim->X, &nloc));
      PetscCall(VecGetArray(sim->X, &u));
      PetscCall(PetscArraycpy(u, sim->uprev, nloc));
      PetscCall(VecRestoreArray(sim->X, &u));
      PetscCall(TSSetTime(sim->ts, t0));
      PetscCall(TSSetStepNumber(sim->ts, step0));
      PetscCall(TSSetTimeStep(sim->ts, dt0));
      sim->redos++;
    }
    if (sim->needs_rebuild) PetscCall(SpamRebuild(sim));
    PetscCall(VecGetLocalSize(sim->X, &nloc));
    if (nloc > sim->uprev_cap) {
      PetscCall(PetscFree(sim->uprev));
      sim->uprev_cap = nloc + nloc / 4 + 1;
      PetscCall(PetscMalloc1(sim->uprev_cap, &sim->uprev));
    }
    {
      const PetscReal *u;
      PetscCall(VecGetArrayRead(sim->X, &u));
      PetscCall(PetscArraycpy(sim->uprev, u, nloc));
      PetscCall(VecRestoreArrayRead(sim->X, &u));
    }
    PetscCall(SpamLyapunovPreStep(sim));
    PetscCall(TSStep(sim->ts));
    PetscCall(TSGetConvergedReason(sim->ts, &reason));
    PetscCheck(reason >= 0, PetscObjectComm((PetscObject)sim), PETSC_ERR_NOT_CONVERGED, "The time step failed (%s): reduce -ts_dt or loosen -ts_rtol", TSConvergedReasons[reason]);
    PetscCall(SpamCheckDisplacement(sim, &redo));
  }
  if (fixed && !sim->mon.unstable) PetscCall(SpamSkinAfterStep(sim, step0 + 1));
  PetscCall(TSPostStep(sim->ts));
  PetscCall(TSGetStepNumber(sim->ts, &step));
  PetscCall(TSGetTime(sim->ts, &t));
  PetscCall(TSMonitor(sim->ts, step, t, sim->X));
  PetscFunctionReturn(0);
}

/* The post-mortem checkpoint of a run stopped as unstable: FILE.unstable.h5 beside -spam_checkpoint FILE.h5
   (FILE.h5.unstable.h5 when the name does not end in .h5), so that the last good one stays. */
static PetscErrorCode SpamSimCheckpointUnstable(SpamSim sim)
{
  char   name[PETSC_MAX_PATH_LEN];
  size_t len;

  PetscFunctionBegin;
  if (!sim->checkpoint_file[0] || sim->unstable_ckpt_written) PetscFunctionReturn(0);
  PetscCall(PetscStrncpy(name, sim->checkpoint_file, sizeof(name)));
  PetscCall(PetscStrlen(name, &len));
  if (len > 3 && !strcmp(name + len - 3, ".h5")) name[len - 3] = 0;
  PetscCall(PetscStrlcat(name, ".unstable.h5", sizeof(name)));
  PetscCall(SpamSimCheckpointWrite(sim, name));
  sim->unstable_ckpt_written = PETSC_TRUE;
  PetscCall(SpamSimSetFigureString(sim, "unstable_checkpoint", name));
  PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "the state at the unstable step is in the checkpoint %s\n", name));
  PetscFunctionReturn(0);
}

/* Advance nsteps steps, or until tmax; both runs of a twin pair advance together. A signal (sim/signals.c)
   stops it before the next step, on every rank, with the final checkpoint written when -spam_checkpoint is set. */
static PetscErrorCode SpamSimAdvance_Private(SpamSim sim, PetscInt nsteps, PetscReal tmax)
{
  PetscLogDouble t0, t1;
  PetscBool      stop = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCheck(sim->setupcalled, PetscObjectComm((PetscObject)sim), PETSC_ERR_ORDER, "Call SpamSimSetUp() first");
  PetscCall(PetscTime(&t0));
  sim->stop_signal = 0;
  for (PetscInt k = 0; k < nsteps; k++) {
    PetscReal t;
    PetscInt  step;

    PetscCall(TSGetTime(sim->ts, &t));
    if (t >= tmax * (1.0 - 1e-14) || sim->mon.unstable) break;
    PetscCall(SpamSignalsCheck(sim, &stop));
    if (stop) break;
    PetscCall(SpamSimOneStep(sim));
    if (sim->twin) PetscCall(SpamSimOneStep(sim->twin));
    if (!sim->mon.unstable) PetscCall(SpamLyapunovPostStep(sim)); /* re-orthonormalise the tangent vectors, sum their growth */
    PetscCall(TSGetStepNumber(sim->ts, &step));
    PetscCall(TSGetTime(sim->ts, &t));
    PetscCall(SpamSimMonitorsObserve(sim, step, t));
    if (sim->checkpoint_every > 0 && step % sim->checkpoint_every == 0 && step != sim->checkpoint_last_step && !sim->mon.unstable) PetscCall(SpamSimCheckpointWrite(sim, sim->checkpoint_file));
  }
  if (sim->mon.unstable) PetscCall(SpamSimCheckpointUnstable(sim)); /* also when the start itself was unstable */
  if (stop && sim->checkpoint_file[0]) {
    PetscInt step;
    PetscCall(TSGetStepNumber(sim->ts, &step));
    if (step != sim->checkpoint_last_step) PetscCall(SpamSimCheckpointWrite(sim, sim->checkpoint_file));
  }
  PetscCall(PetscTime(&t1));
  sim->wall_seconds += t1 - t0;
  PetscFunctionReturn(0);
}

/* A run that fails midway is marked, and its output files are removed rather than left half-written. */
PetscErrorCode SpamSimAdvance(SpamSim sim, PetscInt nsteps, PetscReal tmax)
{
  PetscErrorCode ierr;

  PetscFunctionBegin;
  ierr = SpamSimAdvance_Private(sim, nsteps, tmax);
  if (ierr) {
    sim->failed = PETSC_TRUE;
    if (sim->output) (void)SpamOutputClose(sim, PETSC_FALSE);
  }
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

/* The figures, the last frame and the summary of a finished run. */
static PetscErrorCode SpamSimFinish_Private(SpamSim sim)
{
  PetscInt step;

  PetscFunctionBegin;
  PetscCall(SpamSimMonitorsFinish(sim));
  if (sim->stop_signal) {
    char why[64];
    PetscCall(PetscSNPrintf(why, sizeof(why), "%s at step %" PetscInt_FMT, SpamSignalName(sim->stop_signal), sim->stop_step));
    PetscCall(SpamSimSetFigureString(sim, "stopped", why));
    sim->stop_reported = PETSC_TRUE;
  } else if (sim->stop_reported) PetscCall(SpamSimSetFigureString(sim, "stopped", "no: continued to the end"));
  if (sim->output) {
    PetscCall(TSGetStepNumber(sim->ts, &step));
    if (step != sim->mon.output_last_step) PetscCall(SpamOutputWrite(sim)); /* the final state is always a frame */
    PetscCall(SpamOutputClose(sim, PETSC_TRUE));
  }
  if (sim->summary_file[0]) PetscCall(SpamSimWriteSummary(sim, sim->summary_file));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSolve - Runs to -ts_max_steps or -ts_max_time, computes the run's figures and writes the summary and output

  Collective

  Input Parameter:
. sim - the simulation

  Options Database Keys:
+ -spam_ensemble K - instead, run K independent starts (seeds -spam_seed, +1, ..., +K-1) and set the between-start
                     statistics of the headline figures: <f>_ensemble_mean, <f>_ensemble_err (from the scatter
                     between starts), <f>_within_err (what the members' own errors predict), <f>_ensemble_chi2,
                     <f>_members
. -spam_ensemble_groups G - groups of ranks that run members at once (default: as many as members and ranks allow)
- -spam_ensemble_member_files - each member writes its summary and output too, as FILE-mK.EXT

  Level: beginner

.seealso: SpamSimStep(), SpamSimGetFigure(), SpamSimWriteSummary()
@*/
PetscErrorCode SpamSimSolve(SpamSim sim)
{
  PetscInt       maxsteps, step;
  PetscReal      maxtime;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  PetscCall(SpamSimSetUp(sim));
  if (sim->ensemble) {
    PetscCall(SpamSimSolveEnsemble(sim));
    if (sim->summary_file[0]) PetscCall(SpamSimWriteSummary(sim, sim->summary_file));
    PetscFunctionReturn(0);
  }
  PetscCall(TSGetMaxSteps(sim->ts, &maxsteps));
  PetscCall(TSGetMaxTime(sim->ts, &maxtime));
  PetscCall(TSGetStepNumber(sim->ts, &step));
  PetscCall(SpamSimAdvance(sim, maxsteps - step, maxtime));
  ierr = SpamSimFinish_Private(sim);
  if (ierr) { /* the output is not the run's: its .part files go */
    sim->failed = PETSC_TRUE;
    if (sim->output) (void)SpamOutputClose(sim, PETSC_FALSE);
  }
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

/*@C
  SpamSimWrite - Writes the present state as a one-frame particle file: extended XYZ (the layout of -spam_output_xyz)
  when the name ends in .xyz or .extxyz, otherwise HDF5 (the layout of -spam_output) with its XDMF sidecar; the
  files appear under their final names only once complete

  Collective

  Input Parameters:
+ sim  - the simulation (set up first if it is not)
- file - the file's name; an HDF5 file's sidecar replaces .h5 by .xmf

  Level: beginner

.seealso: SpamSimSolve(), SpamSimStep()
@*/
PetscErrorCode SpamSimWrite(SpamSim sim, const char file[])
{
  size_t len;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sim, SPAM_SIM_CLASSID, 1);
  PetscCall(PetscStrlen(file, &len));
  PetscCheck(len > 0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONG, "SpamSimWrite() needs a file name");
  PetscCall(SpamSimSetUp(sim));
  PetscCheck(!sim->ensemble, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONGSTATE, "An ensemble (-spam_ensemble %" PetscInt_FMT ") holds no particles of its own to write: use -spam_ensemble_member_files", sim->ensemble);
  PetscCall(SpamOutputWriteFile(sim, file));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimStep - Takes n steps (setting the simulation up first if needed)

  Collective

  Input Parameters:
+ sim - the simulation
- n - the step count, >= 0

  Level: beginner

.seealso: SpamSimSolve()
@*/
PetscErrorCode SpamSimStep(SpamSim sim, PetscInt nsteps)
{
  PetscFunctionBegin;
  PetscCall(SpamSimSetUp(sim));
  PetscCheck(!sim->ensemble, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONGSTATE, "An ensemble (-spam_ensemble %" PetscInt_FMT ") is not stepped by hand: SpamSimSolve() runs its members", sim->ensemble);
  PetscCheck(nsteps >= 0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "The step count must not be negative, got %" PetscInt_FMT, nsteps);
  PetscCall(SpamSimAdvance(sim, nsteps, PETSC_MAX_REAL));
  PetscFunctionReturn(0);
}
