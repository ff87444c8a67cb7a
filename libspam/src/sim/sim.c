/* SpamSim: create, options, set-up, view, destroy. Defaults live in SpamSimCreate only. */
#include <spam/impl/simimpl.h>
#include <spam/impl/utilimpl.h>

/*@C
  SpamSimCreate - Creates a simulation: a scene of particles, its physics, a TS, its monitors

  Collective

  Input Parameter:
. comm - the communicator of the ranks that share the particles

  Output Parameter:
. sim - the new simulation

  Level: beginner

.seealso: SpamSimSetFromOptions(), SpamSimSetUp(), SpamSimSolve(), SpamSimDestroy()
@*/
PetscErrorCode SpamSimCreate(MPI_Comm comm, SpamSim *simout)
{
  SpamSim sim;

  PetscFunctionBegin;
  PetscValidPointer(simout, 2);
  PetscCall(SpamInitializePackage());
  PetscCall(PetscHeaderCreate(sim, SPAM_SIM_CLASSID, "SpamSim", "Smoothed-particle applied mechanics", "SpamSim", comm, SpamSimDestroy, SpamSimView));
  PetscCall(SpamModelInitialize(&sim->model));
  PetscCall(SpamStageInitialize(&sim->stage));
  PetscCall(SpamSceneInitialize(sim));
  PetscCall(SpamMonitoringInitialize(&sim->mon));
  PetscCall(PetscStrncpy(sim->twin_type, "none", SPAM_NAME_LEN));
  sim->twin_offset          = 1e-12;
  sim->twin_tol             = 1e-6;
  sim->checkpoint_last_step = -1;
  *simout                   = sim;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetOptionsPrefix - Sets the prefix of the simulation's options

  Logically collective

  Input Parameters:
+ sim - the simulation
- prefix - the prefix, without the leading dash

  Level: intermediate

.seealso: SpamSimSetFromOptions()
@*/
PetscErrorCode SpamSimSetOptionsPrefix(SpamSim sim, const char prefix[])
{
  PetscFunctionBegin;
  PetscCall(PetscObjectSetOptionsPrefix((PetscObject)sim, prefix));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetFromOptions - Reads the simulation's options: scene, kernel, EOS, potential, terms and their parameters, pair rules, monitors

  Collective

  Input Parameter:
. sim - the simulation

  Level: beginner

.seealso: SpamSimCreate(), SpamSimSetUp()
@*/
PetscErrorCode SpamSimSetFromOptions(SpamSim sim)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscBool   eos_known, pot_known, scene_known;
  PetscInt    model = sim->model.default_type == SPAM_TYPE_ATOM ? 1 : 0, which = 0;
  PetscBool   flg;
  const char *twins[] = {"none", "chaos", "isomorph"};

  PetscFunctionBegin;
  /* a restart's or a frame's options not given here (sim/carry.c); a twin's and an ensemble member's databases are
     copies of one that took them, and the file's names carry no prefix */
  if (!sim->is_twin && !sim->ensemble_member && !((PetscObject)sim)->prefix) PetscCall(SpamOptionsCarry(PetscObjectComm((PetscObject)sim), ((PetscObject)sim)->options));
  for (PetscInt k = 0; k < 3; k++) {
    PetscBool same;
    PetscCall(PetscStrcmp(sim->twin_type, twins[k], &same));
    if (same) which = k;
  }
  PetscObjectOptionsBegin((PetscObject)sim);
  PetscCall(SpamSceneSetFromOptions(sim, PetscOptionsObject)); /* the scene's type, seed and initial energies */
  PetscCall(PetscOptionsString("-spam_name", "Name of the experiment, for the summary", "SpamSimSetFromOptions", sim->run_name, sim->run_name, sizeof(sim->run_name), NULL));
  PetscCall(SpamModelSetFromOptions(sim, PetscOptionsObject, &model, &eos_known, &pot_known)); /* the physics: model/model.c */
  PetscCall(SpamSkinSetFromOptions(sim, PetscOptionsObject));
  PetscCall(SpamMonitoringSetFromOptions(sim, PetscOptionsObject)); /* the monitors' settings */
  PetscCall(PetscOptionsString("-spam_summary", "JSON summary file", "SpamSimWriteSummary", sim->summary_file, sim->summary_file, sizeof(sim->summary_file), NULL));
  if (!sim->ensemble_member) {
    PetscCall(PetscOptionsInt("-spam_ensemble", "Run K independent starts (seeds -spam_seed, +1, ...) and report the between-start statistics of the headline figures (0: one run)", "SpamSimSolve", sim->ensemble, &sim->ensemble, NULL));
    sim->ensemble_groups = 0;
    PetscCall(PetscOptionsInt("-spam_ensemble_groups", "Groups of ranks that run members at once (default: as many as members and ranks allow)", "SpamSimSolve", sim->ensemble_groups, &sim->ensemble_groups, NULL));
    PetscCall(PetscOptionsBool("-spam_ensemble_member_files", "Each member writes its summary and output, named FILE-mK.EXT", "SpamSimSolve", sim->ensemble_files, &sim->ensemble_files, NULL));
  }
  for (PetscInt k = 0; k < sim->nheadline; k++) PetscCall(PetscFree(sim->headline[k]));
  sim->nheadline = (PetscInt)(sizeof(sim->headline) / sizeof(sim->headline[0]));
  PetscCall(PetscOptionsStringArray("-spam_headline", "The figures the scene leads with, in the summary and the printed table (names, comma-separated)", "SpamSimViewFigures", sim->headline, &sim->nheadline, &flg));
  if (!flg) sim->nheadline = 0;
  PetscCall(PetscOptionsString("-spam_output", "HDF5 particle output file (with an XDMF sidecar)", "SpamSimSetFromOptions", sim->output_file, sim->output_file, sizeof(sim->output_file), NULL));
  PetscCall(PetscOptionsString("-spam_output_xyz", "Extended-XYZ particle output file (.xyz or .extxyz), at the frames of -spam_output", "SpamSimSetFromOptions", sim->output_xyz_file, sim->output_xyz_file, sizeof(sim->output_xyz_file), NULL));
  PetscCall(PetscOptionsString("-spam_checkpoint", "HDF5 checkpoint file: the whole state, for -spam_restart (written as FILE.part, then renamed)", "SpamSimCheckpoint", sim->checkpoint_file, sim->checkpoint_file, sizeof(sim->checkpoint_file), NULL));
  PetscCall(PetscOptionsInt("-spam_checkpoint_every", "Write the -spam_checkpoint file every N steps (0: never)", "SpamSimCheckpoint", sim->checkpoint_every, &sim->checkpoint_every, NULL));
  PetscCall(PetscOptionsString("-spam_restart", "Continue from this checkpoint of a run with the same options (see SpamSimCheckpoint())", "SpamSimCheckpoint", sim->restart_file, sim->restart_file, sizeof(sim->restart_file), NULL));
  PetscCall(PetscOptionsEList("-spam_twin", "A second run in lockstep: none, chaos (offset copy) or isomorph (MD with phi = w)", "SpamSimSetFromOptions", twins, 3, twins[which], &which, NULL));
  PetscCall(PetscStrncpy(sim->twin_type, twins[which], SPAM_NAME_LEN));
  PetscCall(PetscOptionsReal("-spam_twin_offset", "Initial offset of the chaos twin", "SpamSimSetFromOptions", sim->twin_offset, &sim->twin_offset, NULL));
  PetscCall(PetscOptionsReal("-spam_twin_tol", "Separation below which the twins count as together", "SpamSimSetFromOptions", sim->twin_tol, &sim->twin_tol, NULL));
  PetscCall(SpamModelSetFromOptionsTerms(sim, PetscOptionsObject)); /* the pair rules and every registered term */
  PetscCall(SpamLyapunovSetFromOptions(sim, PetscOptionsObject));
  PetscCall(SpamSceneSetFromOptionsBuilder(sim, PetscOptionsObject, &scene_known)); /* the scene's own options */
  PetscOptionsEnd();

  /* checked after the options block, so that a bad value leaves nothing half-read behind */
  if (!scene_known) {
    char names[512];
    PetscCall(SpamRegistryNames(SpamSceneList, "or", names, sizeof(names)));
    SETERRQ(comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown scene -spam_scene %s: use %s", sim->scene.type, names);
  }
  PetscCheck(sim->checkpoint_every >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_checkpoint_every must not be negative (0: never), got %" PetscInt_FMT, sim->checkpoint_every);
  PetscCheck(!sim->checkpoint_every || sim->checkpoint_file[0], comm, PETSC_ERR_ARG_WRONG, "-spam_checkpoint_every %" PetscInt_FMT " needs the file to write: -spam_checkpoint FILE.h5", sim->checkpoint_every);
  PetscCheck(!sim->restart_file[0] || !sim->ensemble, comm, PETSC_ERR_SUP, "-spam_restart %s: an ensemble (-spam_ensemble %" PetscInt_FMT ") does not restart from a checkpoint", sim->restart_file, sim->ensemble);
  PetscCheck(!sim->checkpoint_file[0] || !sim->ensemble, comm, PETSC_ERR_SUP, "-spam_checkpoint %s: an ensemble (-spam_ensemble %" PetscInt_FMT ") is not checkpointed (its members would share the file)", sim->checkpoint_file, sim->ensemble);
  PetscCheck(!(sim->restart_file[0] || sim->checkpoint_file[0]) || !which, comm, PETSC_ERR_SUP, "-spam_checkpoint and -spam_restart do not carry the twin (-spam_twin %s): not supported", twins[which]);
  PetscCall(SpamModelSetFromOptionsEnd(sim, model, eos_known, pot_known));
  if (sim->output_xyz_file[0]) PetscCall(SpamOutputXYZCheckName(comm, "-spam_output_xyz", sim->output_xyz_file));
  /* the bound keeps the per-member tables small; 10^5 starts are far more than a standard error needs */
  PetscCheck(sim->ensemble == 0 || (sim->ensemble >= 2 && sim->ensemble <= 100000), comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_ensemble takes 0 (one run) or a member count >= 2 (the between-start error needs two starts) and at most 100000, got %" PetscInt_FMT,
             sim->ensemble);
  /* each member would need its own twin, made on the member's ranks: not implemented, so said up front */
  PetscCheck(!sim->ensemble || !strcmp(sim->twin_type, "none"), comm, PETSC_ERR_SUP, "-spam_ensemble %" PetscInt_FMT " does not combine with -spam_twin %s (a twin per member is not implemented): use -spam_twin none, or -spam_ensemble 0 and one run per -spam_seed",
             sim->ensemble, sim->twin_type);
  if (sim->ensemble) {
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(comm, &size));
    PetscCheck(sim->ensemble_groups >= 0 && sim->ensemble_groups <= PetscMin(sim->ensemble, (PetscInt)size), comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_ensemble_groups takes 0 (automatic) or 1 to %" PetscInt_FMT " (at most one per member and per rank), got %" PetscInt_FMT,
               PetscMin(sim->ensemble, (PetscInt)size), sim->ensemble_groups);
    if (!sim->ensemble_groups) sim->ensemble_groups = PetscMin(sim->ensemble, (PetscInt)size);
  }
  /* the checks with messages of their own first; then no option may be nan or inf (-ts_dt, temperatures, ...) */
  PetscCall(SpamOptionsCheckFinite(comm, ((PetscObject)sim)->options));
  PetscFunctionReturn(0);
}

/* A twin reads the options of its parent plus a few overrides, from an options database of its own. */
static PetscErrorCode SpamSimCreateTwin(SpamSim sim)
{
  PetscOptions opts;
  PetscBool    iso;

  PetscFunctionBegin;
  PetscCall(PetscStrcmp(sim->twin_type, "isomorph", &iso));
  if (iso) {
    PetscBool isen;
    PetscCall(PetscStrcmp(sim->model.eos_type, "isentropic", &isen));
    PetscCheck(isen && sim->model.default_type == SPAM_TYPE_FLUID, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_twin isomorph compares an isentropic SPAM fluid with MD: it needs -spam_model spam -spam_eos isentropic");
  }
  PetscCall(PetscOptionsCreate(&opts));
  PetscCall(SpamOptionsCopy(((PetscObject)sim)->options, opts)); /* pairs, not text: a value with blanks stays one value */
  PetscCall(PetscOptionsClearValue(opts, "-spam_summary"));
  PetscCall(PetscOptionsClearValue(opts, "-spam_output"));
  PetscCall(PetscOptionsClearValue(opts, "-spam_output_xyz"));
  PetscCall(PetscOptionsClearValue(opts, "-spam_monitor"));
  PetscCall(PetscOptionsClearValue(opts, "-log_view"));
  PetscCall(PetscOptionsSetValue(opts, "-spam_twin", "none"));
  PetscCall(PetscOptionsClearValue(opts, "-spam_lyapunov")); /* the twin runs without tangent vectors */
  if (iso) {
    PetscCall(PetscOptionsSetValue(opts, "-spam_model", "md"));
    PetscCall(PetscOptionsSetValue(opts, "-spam_potential", "kernel"));
    PetscCall(PetscOptionsSetValue(opts, "-spam_potential_eps", "1"));
  } else {
    char off[64];
    PetscCall(PetscSNPrintf(off, sizeof(off), "%.17g", (double)(sim->scene.perturb + sim->twin_offset)));
    PetscCall(PetscOptionsSetValue(opts, "-spam_perturb", off));
  }
  PetscCall(SpamSimCreate(PetscObjectComm((PetscObject)sim), &sim->twin));
  sim->twin->is_twin     = PETSC_TRUE;
  sim->twin->own_options = opts;
  PetscCall(PetscObjectSetOptions((PetscObject)sim->twin, opts));
  PetscCall(SpamSimSetFromOptions(sim->twin));
  PetscCall(SpamSimSetUp(sim->twin));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetCheckUnused - Makes SpamSimSetUp() stop with an error naming the options given directly that nothing read (misspellings), once every object has read its options and before any output is opened

  Logically collective

  Input Parameters:
+ sim - the simulation
. n - the number of names
. names - the options given directly (command line, keywords), with or without the dash
- print - print a warning for each unused option that is not an error (those of options files)

  Options Database Key:
. -spam_unused <error,warn,ignore> - an unused option of names is an error (the default), a warning, or nothing

  Level: intermediate

.seealso: SpamOptionsCheckUnused(), SpamSimSetUp()
@*/
PetscErrorCode SpamSimSetCheckUnused(SpamSim sim, PetscInt n, const char *const names[], PetscBool print)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sim, SPAM_SIM_CLASSID, 1);
  for (PetscInt k = 0; k < sim->nstrict; k++) PetscCall(PetscFree(sim->strict[k]));
  PetscCall(PetscFree(sim->strict));
  sim->nstrict = 0;
  if (n > 0) PetscCall(PetscMalloc1(n, &sim->strict));
  for (PetscInt k = 0; k < n; k++) PetscCall(PetscStrallocpy(names[k], &sim->strict[sim->nstrict++]));
  sim->check_unused       = PETSC_TRUE;
  sim->check_unused_print = print;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetUp - Builds the scene, lays out the state, decomposes the box, makes ghosts and lists and observes step 0

  Collective

  Input Parameter:
. sim - the simulation

  Level: beginner

.seealso: SpamSimSetFromOptions(), SpamSimSolve()
@*/
PetscErrorCode SpamSimSetUp(SpamSim sim)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sim);
  PetscInt  nloc;
  PetscBool continuum;
  PetscBool notwin;

  PetscFunctionBegin;
  if (sim->setupcalled) PetscFunctionReturn(0);
  PetscCheck(sim->scene.ops.build, comm, PETSC_ERR_ORDER, "Call SpamSimSetFromOptions() before SpamSimSetUp()");
  if (sim->ensemble) { /* the members set themselves up, one by one, in SpamSimSolve() */
    PetscCall(SpamSummaryPrepare(sim, sim->summary_file, PETSC_TRUE));
    sim->setupcalled = PETSC_TRUE;
    PetscFunctionReturn(0);
  }
  PetscCall(SpamModelSetUpPhysics(sim));
  /* the integrator first: a multistep type keeps its history in per-particle slots of the state, so that
     migration carries it and re-neighbouring does not restart the scheme */
  PetscCall(TSCreate(comm, &sim->ts));
  PetscCall(PetscObjectSetOptions((PetscObject)sim->ts, ((PetscObject)sim)->options));
  PetscCall(TSSetProblemType(sim->ts, TS_NONLINEAR));
  PetscCall(TSSetType(sim->ts, TSRK));
  PetscCall(TSRKSetType(sim->ts, TSRK4));
  PetscCall(TSSetRHSFunction(sim->ts, NULL, SpamSimRHSFunction, sim));
  PetscCall(TSSetTime(sim->ts, 0.0));
  PetscCall(TSSetTimeStep(sim->ts, 0.05));
  PetscCall(TSSetMaxSteps(sim->ts, 100));
  PetscCall(TSSetMaxTime(sim->ts, PETSC_MAX_REAL));
  PetscCall(TSSetExactFinalTime(sim->ts, TS_EXACTFINALTIME_STEPOVER));
  PetscCall(TSSetFromOptions(sim->ts));
  {
    /* a zero step never reaches -ts_max_time, a negative count or time runs no step: say so instead */
    PetscReal dt, tmax;
    PetscInt  nmax;
    PetscCall(TSGetTimeStep(sim->ts, &dt));
    PetscCall(TSGetMaxSteps(sim->ts, &nmax));
    PetscCall(TSGetMaxTime(sim->ts, &tmax));
    PetscCheck(dt > 0.0 && !PetscIsInfOrNanReal(dt), comm, PETSC_ERR_ARG_OUTOFRANGE, "The time step -ts_dt must be positive and finite, got %g", (double)dt);
    PetscCheck(nmax >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-ts_max_steps takes a step count >= 0, got %" PetscInt_FMT, nmax);
    PetscCheck(tmax > 0.0 && !PetscIsNanReal(tmax), comm, PETSC_ERR_ARG_OUTOFRANGE, "-ts_max_time must be positive, got %g", (double)tmax);
  }

  sim->particles.nvar  = 2 * sim->model.dim + 1;
  sim->layout.dim      = sim->model.dim;
  sim->layout.x        = SPAM_X(sim->dim);
  sim->layout.v        = SPAM_V(sim->model.dim);
  sim->layout.e        = SPAM_E(sim->model.dim);
  sim->layout.nrec     = sim->particles.nvar;
  sim->layout.ledger   = sim->particles.nvar;
  sim->layout.nledger  = sim->model.nledger;
  sim->layout.history  = sim->particles.nvar + sim->model.nledger;
  sim->layout.nhistory = 0;
  PetscCall(SpamTSSetLayout(sim->ts, &sim->layout));
  PetscTryMethod(sim->ts, "SpamTSGetStateSlots_C", (TS, const SpamLayout *, PetscInt *), (sim->ts, &sim->layout, &sim->layout.nhistory));
  {
    PetscInt ntangent;
    PetscCall(SpamLyapunovGetStateSlots(sim, &ntangent));
    sim->particles.nstate = sim->particles.nvar + sim->model.nledger + sim->layout.nhistory + ntangent;
  }
  sim->layout.nstate = sim->particles.nstate;

  PetscCall(DMCreate(comm, &sim->particles.swarm));
  PetscCall(PetscObjectSetOptions((PetscObject)sim->particles.swarm, ((PetscObject)sim)->options));
  PetscCall(DMSetType(sim->particles.swarm, DMSWARM));
  PetscCall(DMSetDimension(sim->particles.swarm, sim->model.dim));
  PetscCall(DMSwarmSetType(sim->particles.swarm, DMSWARM_BASIC));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sim->particles.swarm, "u", sim->particles.nstate, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sim->particles.swarm, "id", 1, PETSC_INT));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sim->particles.swarm, "type", 1, PETSC_INT));
  PetscCall(DMSwarmRegisterPetscDatatypeField(sim->particles.swarm, "group", 1, PETSC_INT));
  PetscCall(DMSwarmFinalizeFieldRegister(sim->particles.swarm));
  PetscCall(DMSwarmSetLocalSizes(sim->particles.swarm, 0, 16));

  PetscCall(SpamMassesSetUp(sim));
  PetscCall((*sim->scene.ops.build)(sim));
  PetscCall(DMSwarmGetLocalSize(sim->particles.swarm, &nloc));
  PetscCall(MPIU_Allreduce(&nloc, &sim->particles.nglobal, 1, MPIU_INT, MPI_SUM, comm));
  PetscCheck(sim->particles.nglobal > 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "The scene -spam_scene %s made no particles: check its size options", sim->scene.type);
  for (PetscInt d = 0; d < sim->model.dim; d++) {
    sim->particles.L[d] = sim->particles.box_hi[d] - sim->particles.box_lo[d];
    PetscCheck(sim->particles.L[d] > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "The box is empty in direction %" PetscInt_FMT " (-spam_box)", d);
    PetscCheck(!sim->particles.periodic[d] || sim->particles.L[d] >= 2.0 * sim->model.h, comm, PETSC_ERR_ARG_OUTOFRANGE, "The periodic box is %g wide in direction %" PetscInt_FMT ", narrower than 2h = %g: reduce -spam_h or enlarge the box",
               (double)sim->particles.L[d], d, (double)(2.0 * sim->model.h));
  }

  /* what the pair loops must model: the types present, the terms that act, the ranges */
  PetscCall(SpamTermsClearGlobalSlots(sim));
  PetscCall(SpamModelSetUpPresent(sim));
  /* the records of the global slots the terms registered, on rank 0 after the particles */
  sim->particles.ncarrier = sim->particles.nglobal_slots ? (sim->particles.nglobal_slots + sim->particles.nstate - 1) / sim->particles.nstate : 0;
  PetscCall(SpamParticlesSetCarriers(sim, 0));
  if (sim->particles.ncarrier) {
    PetscMPIInt rank;
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    if (!rank) {
      PetscReal *uc;
      PetscInt  *idc, *tc;
      PetscCall(PetscCalloc3(sim->particles.ncarrier * sim->particles.nvar, &uc, sim->particles.ncarrier, &idc, sim->particles.ncarrier, &tc));
      for (PetscInt k = 0; k < sim->particles.ncarrier; k++) {
        idc[k] = -1 - k;
        tc[k]  = SPAM_TYPE_CARRIER;
      }
      PetscCall(SpamSimAddParticles(sim, sim->particles.ncarrier, uc, idc, tc, NULL));
      PetscCall(PetscFree3(uc, idc, tc));
      PetscCall(SpamParticlesSetCarriers(sim, sim->particles.ncarrier));
    }
  }
  sim->layout.nglobal_slots          = sim->particles.nglobal_slots;
  sim->layout.ncarrier_local         = sim->particles.ncarrier_local;
  /* what the integrators need to know of the forces */
  sim->layout.velocity_rates         = (PetscBool)(sim->model.has_fluid || sim->model.nledger > 0);
  sim->layout.position_forces_why[0] = 0;
  continuum                          = SpamTypesContinuumPresent(sim);
  if (!continuum) {
  } else if (sim->model.artvisc_params->on)
    PetscCall(PetscSNPrintf(sim->layout.position_forces_why, sizeof(sim->layout.position_forces_why), "the artificial viscosity (-spam_artvisc_alpha %g -spam_artvisc_beta %g) makes them depend on velocities: set both to 0, or use -ts_type rk",
                            (double)sim->model.artvisc_params->alpha, (double)sim->model.artvisc_params->beta));
  else if (sim->model.transport)
    PetscCall(PetscSNPrintf(sim->layout.position_forces_why, sizeof(sim->layout.position_forces_why), "viscosity or heat conduction (-spam_eta %g -spam_eta_v %g -spam_kappa %g%s) makes them depend on velocities and e: set them to 0, or use -ts_type rk",
                            (double)sim->model.transport_params->eta, (double)sim->model.transport_params->eta_v, (double)sim->model.transport_params->kappa, sim->model.transport_params->always ? " -spam_transport_always" : ""));
  else if (sim->model.has_fluid && sim->model.eos->energy_dependent)
    PetscCall(PetscSNPrintf(sim->layout.position_forces_why, sizeof(sim->layout.position_forces_why), "-spam_eos %s makes the pressure depend on e: use -spam_eos isentropic, -spam_model md, or -ts_type rk", sim->model.eos_type));

  /* the chaos experiment's offset, applied whichever rank holds particle 0 */
  if (sim->scene.perturb != 0.0) {
    PetscInt  *id, bs;
    PetscReal *u;
    PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&id));
    PetscCall(DMSwarmGetField(sim->particles.swarm, "u", &bs, NULL, (void **)&u));
    for (PetscInt p = 0; p < nloc; p++)
      if (id[p] == 0) u[p * bs] += sim->scene.perturb;
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "u", &bs, NULL, (void **)&u));
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&id));
  }

  PetscCall(SpamLyapunovSetUp(sim));
  PetscCall(SpamDecompositionSetUp(sim));
  PetscCall(SpamSkinSetUp(sim));

  PetscCall(SpamRebuild(sim));
  PetscCall(SpamNeighborsCheckCoincident(sim));
  if (sim->restart_file[0]) {
    SpamRestartCounts counts;
    PetscCall(SpamCheckpointRestart(sim, sim->restart_file, &counts));
    PetscCall(SpamSimMonitorsRestore(sim, counts.observed_steps, counts.last_observed_step, counts.vmax2));
  }
  if (sim->checkpoint_file[0]) PetscCall(SpamCheckpointProbe(sim, sim->checkpoint_file));
  PetscCall(PetscStrcmp(sim->twin_type, "none", &notwin));
  if (!notwin && !sim->is_twin) PetscCall(SpamSimCreateTwin(sim));
  /* every object has read its options now, and nothing is written yet: a mistake leaves no output behind */
  if (sim->check_unused) PetscCall(SpamOptionsCheckUnused(comm, ((PetscObject)sim)->options, sim->nstrict, (const char *const *)sim->strict, sim->check_unused_print));
  if (!sim->is_twin) PetscCall(SpamSummaryPrepare(sim, sim->summary_file, PETSC_FALSE));
  if (!sim->is_twin && (sim->output_file[0] || sim->output_xyz_file[0])) PetscCall(SpamOutputOpen(sim));
  /* the run starts: an earlier summary of the same name goes, so that none can pass for this run's */
  if (!sim->is_twin) PetscCall(SpamSummaryPrepare(sim, sim->summary_file, PETSC_TRUE));
  sim->setupcalled = PETSC_TRUE;
  PetscCall(PetscTime(&sim->wall_start));
  PetscCall(SpamSimMonitorsStart(sim));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimView - Prints the configuration: scene, kernel, EOS, the terms that act, the pair rules, the TS

  Collective

  Input Parameters:
+ sim - the simulation
- viewer - an ASCII viewer, or NULL for stdout

  Level: beginner

.seealso: SpamSimViewFigures()
@*/
PetscErrorCode SpamSimView(SpamSim sim, PetscViewer viewer)
{
  PetscBool isascii;

  PetscFunctionBegin;
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PetscObjectComm((PetscObject)sim), &viewer));
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &isascii));
  if (!isascii) PetscFunctionReturn(0);
  PetscCall(PetscObjectPrintClassNamePrefixType((PetscObject)sim, viewer));
  PetscCall(PetscViewerASCIIPushTab(viewer));
  PetscCall(PetscViewerASCIIPrintf(viewer, "scene %s, %" PetscInt_FMT "D, %" PetscInt_FMT " particles, mass %g\n", sim->scene.type, sim->model.dim, sim->particles.nglobal, (double)sim->model.mass));
  for (PetscInt d = 0; d < sim->model.dim; d++) PetscCall(PetscViewerASCIIPrintf(viewer, "box %c in [%g, %g]%s\n", (char)('x' + d), (double)sim->particles.box_lo[d], (double)sim->particles.box_hi[d], sim->particles.periodic[d] ? ", periodic" : ""));
  if (sim->model.kernel) PetscCall(SpamKernelView(sim->model.kernel, viewer));
  if (sim->model.has_fluid && sim->model.eos) PetscCall(SpamEOSView(sim->model.eos, viewer));
  for (PetscInt t = 0; t < sim->model.nterms; t++) {
    PetscCall(PetscViewerASCIIPrintf(viewer, "term %s\n", sim->model.terms[t]->name));
    if (sim->model.terms[t]->ops.view) {
      PetscCall(PetscViewerASCIIPushTab(viewer));
      PetscCall((*sim->model.terms[t]->ops.view)(sim->model.terms[t], sim, viewer));
      PetscCall(PetscViewerASCIIPopTab(viewer));
    }
  }
  if (sim->setupcalled) PetscCall(SpamRuleTableView(&sim->model.rules, sim->model.type_present, viewer));
  if (sim->setupcalled) PetscCall(SpamTypesView(sim, viewer));
  PetscCall(PetscViewerASCIIPrintf(viewer, "interaction range %g, Verlet skin %g, ranks %" PetscInt_FMT " x %" PetscInt_FMT " x %" PetscInt_FMT "\n", (double)sim->model.rcut, (double)sim->lists.skin, sim->particles.proc_grid[0],
                                   sim->model.dim > 1 ? sim->particles.proc_grid[1] : 1, sim->model.dim > 2 ? sim->particles.proc_grid[2] : 1));
  if (sim->scene.ops.view) PetscCall((*sim->scene.ops.view)(sim, viewer));
  if (sim->twin) PetscCall(PetscViewerASCIIPrintf(viewer, "twin run: %s\n", sim->twin_type));
  if (sim->ts) PetscCall(TSView(sim->ts, viewer));
  PetscCall(PetscViewerASCIIPopTab(viewer));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimDestroy - Destroys a simulation; its output is kept unless a step failed

  Collective

  Input Parameter:
. sim - the simulation (set to NULL)

  Level: beginner

.seealso: SpamSimCreate()
@*/
PetscErrorCode SpamSimDestroy(SpamSim *simp)
{
  SpamSim sim;

  PetscFunctionBegin;
  if (!simp || !*simp) PetscFunctionReturn(0);
  sim = *simp;
  if (--((PetscObject)sim)->refct > 0) {
    *simp = NULL;
    PetscFunctionReturn(0);
  }
  /* a run stepped by hand (SpamSimStep, Python) keeps its output unless a step failed */
  if (sim->output) PetscCall(SpamOutputClose(sim, sim->failed ? PETSC_FALSE : PETSC_TRUE));
  PetscCall(SpamSimDestroy(&sim->twin));
  PetscCall(SpamSimSetCheckUnused(sim, 0, NULL, PETSC_FALSE));
  sim->check_unused = PETSC_FALSE;
  PetscCall(SpamSceneDestroy(sim));
  PetscCall(SpamRebuildDestroy(sim));
  PetscCall(TSDestroy(&sim->ts));
  PetscCall(DMDestroy(&sim->particles.swarm));
  PetscCall(SpamDecompositionDestroy(sim));
  PetscCall(SpamModelDestroy(sim));
  PetscCall(SpamHaloDestroy(&sim->particles.halo));
  PetscCall(SpamNeighborsDestroy(&sim->lists.nbr));
  PetscCall(SpamNeighborsDestroy(&sim->lists.wide));
  PetscCall(SpamPairTableDestroy(&sim->stage.pairs));
  PetscCall(SpamWorkDestroy(sim));
  PetscCall(SpamPipelineDestroy(sim));
  PetscCall(PetscFree(sim->uprev));
  PetscCall(SpamSimMonitorsDestroy(sim));
  PetscCall(SpamSimFiguresDestroy(sim));
  PetscCall(SpamLyapunovDestroy(&sim->lyap));
  for (PetscInt k = 0; k < sim->nheadline; k++) PetscCall(PetscFree(sim->headline[k]));
  if (sim->own_options) {
    PetscCall(PetscObjectSetOptions((PetscObject)sim, NULL));
    PetscCall(PetscOptionsDestroy(&sim->own_options));
  }
  PetscCall(PetscHeaderDestroy(simp));
  PetscFunctionReturn(0);
}
