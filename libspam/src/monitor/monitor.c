/* The monitor list: added in order, observed in order after every step, finished in order at the end. */
#include <spam/impl/simimpl.h>

/* The defaults, at SpamSimCreate. */
PetscErrorCode SpamMonitoringInitialize(SpamMonitoring *mon)
{
  PetscFunctionBegin;
  mon->private_every = 10;
  mon->flux_interval = 1.0;
  mon->flux_every    = 10;
  mon->blowup_energy = 0.5;
  PetscFunctionReturn(0);
}

/* Inside the simulation's options block: the monitors' settings, checked as they are read. */
PetscErrorCode SpamMonitoringSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  MPI_Comm        comm = PetscObjectComm((PetscObject)sim);
  SpamMonitoring *mon  = &sim->mon;

  PetscFunctionBegin;
  PetscCall(PetscOptionsReal("-spam_average_after", "Time after which averages and fluctuations are taken", "SpamSimSetFromOptions", mon->average_after, &mon->average_after, NULL));
  PetscCall(PetscOptionsInt("-spam_private_every", "Steps between samples of the private densities, temperatures and subsystem pressures (section 10)", "SpamSimSetFromOptions", mon->private_every, &mon->private_every, NULL));
  PetscCall(PetscOptionsInt("-spam_private_bins", "Bins of the profiles of private kT and density across y (0: none)", "SpamSimSetFromOptions", mon->private_bins, &mon->private_bins, NULL));
  {
    PetscInt n2 = 2, m2 = 2;
    PetscCall(PetscOptionsInt("-spam_flux_planes", "Planes y = const of the Irving-Kirkwood fluxes (0: none)", "SpamSimSetFromOptions", mon->flux_planes, &mon->flux_planes, NULL));
    PetscCall(PetscOptionsInt("-spam_flux_every", "Sample the Irving-Kirkwood fluxes every N steps", "SpamSimSetFromOptions", mon->flux_every, &mon->flux_every, NULL));
    PetscCall(PetscOptionsBool("-spam_flux_check", "Test: each particle's phi of the fluxes' pair visit against the potential energy's own sweep at every sample (figures ik_phi_check_err, _scale)", "SpamSimSetFromOptions", mon->flux_check, &mon->flux_check, NULL));
    PetscCall(PetscOptionsRealArray("-spam_flux_range", "lo,hi: the planes' span (default: between the wall rows)", "SpamSimSetFromOptions", mon->flux_range, &n2, &mon->flux_range_given));
    PetscCheck(!mon->flux_range_given || n2 == 2, comm, PETSC_ERR_ARG_WRONG, "-spam_flux_range: give lo,hi (two numbers), got %" PetscInt_FMT, n2);
    PetscCall(PetscOptionsRealArray("-spam_flux_interfaces", "y0,y1: interfaces at which the flux jumps are measured", "SpamSimSetFromOptions", mon->flux_interfaces, &m2, &mon->flux_interfaces_given));
    PetscCheck(!mon->flux_interfaces_given || m2 == 2, comm, PETSC_ERR_ARG_WRONG, "-spam_flux_interfaces: give y0,y1 (two numbers), got %" PetscInt_FMT, m2);
  }
  {
    PetscInt emax = mon->energy_series_max ? mon->energy_series_max : 65536; /* 7 MB: every shipped scene is shorter */
    PetscCall(PetscOptionsInt("-spam_energy_series_max", "Most points the energy series keeps; beyond, every second one goes and the stride doubles (drift and maxima stay exact)", "SpamSimSetFromOptions", emax, &emax, NULL));
    PetscCheck(emax >= 16, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_energy_series_max must be at least 16, got %" PetscInt_FMT, emax);
    mon->energy_series_max = emax - emax % 2; /* even: a halved series stays evenly spaced */
  }
  PetscCall(PetscOptionsReal("-spam_flux_interval", "Interval over which wall rates are averaged for their fluctuations", "SpamSimSetFromOptions", mon->flux_interval, &mon->flux_interval, NULL));
  PetscCall(PetscOptionsReal("-spam_blowup_energy", "Relative energy change that stops the run as unstable", "SpamSimSetFromOptions", mon->blowup_energy, &mon->blowup_energy, NULL));
  PetscCall(PetscOptionsInt("-spam_monitor", "Print energies every N steps (0: never)", "SpamSimSetFromOptions", mon->monitor_every, &mon->monitor_every, NULL));
  PetscCall(PetscOptionsString("-spam_monitor_columns", "The -spam_monitor line's columns, comma-separated: step, t, kinetic, internal, potential, total, energy_error, momentum, temperature, pressure, density, wall_heat, wall_work, twin", "SpamSimSetFromOptions",
                               mon->monitor_columns, mon->monitor_columns, sizeof(mon->monitor_columns), NULL));
  PetscCall(PetscOptionsString("-spam_log", "Write the -spam_monitor lines to this file instead of stdout", "SpamSimSetFromOptions", mon->log_file, mon->log_file, sizeof(mon->log_file), NULL));
  PetscCall(PetscOptionsInt("-spam_output_every", "Write particles every N steps (0: the first and last states only)", "SpamSimSetFromOptions", mon->output_every, &mon->output_every, NULL));
  PetscCheck(mon->monitor_every >= 0 && mon->output_every >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_monitor and -spam_output_every take a step count >= 0");
  PetscCheck(mon->private_every >= 1 && mon->private_bins >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_private_every takes a step count >= 1 and -spam_private_bins a bin count >= 0, got %" PetscInt_FMT " and %" PetscInt_FMT, mon->private_every, mon->private_bins);
  PetscCheck(mon->blowup_energy > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_blowup_energy must be positive, got %g", (double)mon->blowup_energy);
  PetscCheck(mon->flux_planes >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_flux_planes: the number of planes must be >= 0 (0: no fluxes), got %" PetscInt_FMT, mon->flux_planes);
  PetscCheck(mon->flux_every >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_flux_every: a step count >= 1, got %" PetscInt_FMT, mon->flux_every);
  PetscCheck(!mon->flux_range_given || mon->flux_range[1] > mon->flux_range[0], comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_flux_range: needs lo < hi, got %g,%g", (double)mon->flux_range[0], (double)mon->flux_range[1]);
  PetscCheck(mon->flux_interval >= 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_flux_interval must not be negative");
  PetscCall(SpamFigureReferencesCheck(sim)); /* a malformed -spam_ref_<figure>_at stops the run before it costs anything */
  PetscFunctionReturn(0);
}

/* Appends a monitor; ctx belongs to it from now on (its destroy op frees it). */
PetscErrorCode SpamSimMonitorAdd(SpamSim sim, const char name[], const SpamMonitorOps *ops, void *ctx)
{
  SpamMonitor m;

  PetscFunctionBegin;
  PetscCheck(sim->mon.nmonitors < (PetscInt)(sizeof(sim->mon.monitors) / sizeof(sim->mon.monitors[0])), PetscObjectComm((PetscObject)sim), PETSC_ERR_SUP, "Too many monitors");
  PetscCall(PetscNew(&m));
  PetscCall(PetscStrncpy(m->name, name, sizeof(m->name)));
  m->ops                                  = *ops;
  m->ctx                                  = ctx;
  sim->mon.monitors[sim->mon.nmonitors++] = m;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimMonitorsDestroy(SpamSim sim)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < sim->mon.nmonitors; k++) {
    if (sim->mon.monitors[k]->ops.destroy) PetscCall((*sim->mon.monitors[k]->ops.destroy)(sim->mon.monitors[k]));
    else PetscCall(PetscFree(sim->mon.monitors[k]->ctx));
    PetscCall(PetscFree(sim->mon.monitors[k]));
  }
  sim->mon.nmonitors = 0;
  PetscCall(SpamWallsDestroy(&sim->mon.walls)); /* the wall series; its settings (groups, profile bins) stay */
  sim->mon.walls.profile_samples = 0;
  PetscFunctionReturn(0);
}

/* A restart: the observations made before it and the largest speed at the last one. */
PetscErrorCode SpamSimMonitorsRestore(SpamSim sim, PetscInt observed_steps, PetscInt last_observed_step, PetscReal vmax2)
{
  PetscFunctionBegin;
  sim->mon.observed_steps     = observed_steps;
  sim->mon.last_observed_step = last_observed_step;
  sim->mon.vmax2              = vmax2;
  PetscFunctionReturn(0);
}

/* The first observation of a run's monitors, even at a step observed before (a new state). Collective. */
PetscErrorCode SpamSimMonitorsObserveFirst(SpamSim sim, PetscInt step, PetscReal t)
{
  PetscFunctionBegin;
  sim->mon.observed_steps = 0;
  PetscCall(SpamSimMonitorsObserve(sim, step, t));
  PetscFunctionReturn(0);
}

/* Every monitor sees the state after step `step` once. Collective. */
PetscErrorCode SpamSimMonitorsObserve(SpamSim sim, PetscInt step, PetscReal t)
{
  SpamObservation obs;

  PetscFunctionBegin;
  if (sim->mon.observed_steps && sim->mon.last_observed_step >= step) PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(SPAM_Observe, 0, 0, 0, 0));
  PetscCall(PetscMemzero(&obs, sizeof(obs)));
  obs.step = step;
  obs.t    = t;
  PetscCall(VecGetArrayRead(sim->X, &obs.u));
  for (PetscInt k = 0; k < sim->mon.nmonitors; k++)
    if (sim->mon.monitors[k]->ops.observe) PetscCall((*sim->mon.monitors[k]->ops.observe)(sim->mon.monitors[k], sim, &obs));
  PetscCall(VecRestoreArrayRead(sim->X, &obs.u));
  sim->mon.observed_steps++;
  sim->mon.last_observed_step = step;
  PetscCall(PetscLogEventEnd(SPAM_Observe, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* The run's figures. Collective. */
PetscErrorCode SpamSimMonitorsFinish(SpamSim sim)
{
  PetscFunctionBegin;
  if (!sim->mon.observed_steps) PetscFunctionReturn(0);
  for (PetscInt k = 0; k < sim->mon.nmonitors; k++)
    if (sim->mon.monitors[k]->ops.finish) PetscCall((*sim->mon.monitors[k]->ops.finish)(sim->mon.monitors[k], sim));
  PetscFunctionReturn(0);
}

/* The monitors' members of the JSON summary; fp is NULL except on rank 0. Collective. */
PetscErrorCode SpamSimMonitorsJSON(SpamSim sim, FILE *fp)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < sim->mon.nmonitors; k++)
    if (sim->mon.monitors[k]->ops.json) PetscCall((*sim->mon.monitors[k]->ops.json)(sim->mon.monitors[k], sim, fp));
  PetscFunctionReturn(0);
}

/* A monitor's statistics of a series starting at t0 and averaged from -spam_average_after on (the start chosen by
   rule at or after it), and the TS step, the series' interval of one sample per step. */
PetscErrorCode SpamMonitorStatsOptions(SpamSim sim, PetscReal t0, SpamStatsStartRule start, SpamStatsOptions *opt, PetscReal *dt)
{
  PetscFunctionBegin;
  PetscCall(TSGetTimeStep(sim->ts, dt));
  PetscCall(SpamStatsOptionsDefault(opt));
  opt->t0    = t0;
  opt->t_min = sim->mon.average_after;
  opt->start = start;
  PetscFunctionReturn(0);
}
