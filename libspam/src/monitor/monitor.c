/* The monitor list: added in order, observed in order after every step, finished in order at the end. */
#include <spam/impl/simimpl.h>

/* Appends a monitor; ctx belongs to it from now on (its destroy op frees it). */
PetscErrorCode SpamSimMonitorAdd(SpamSim sim, const char name[], const SpamMonitorOps *ops, void *ctx)
{
  SpamMonitor m;

  PetscFunctionBegin;
  PetscCheck(sim->nmonitors < (PetscInt)(sizeof(sim->monitors) / sizeof(sim->monitors[0])), PetscObjectComm((PetscObject)sim), PETSC_ERR_SUP, "Too many monitors");
  PetscCall(PetscNew(&m));
  PetscCall(PetscStrncpy(m->name, name, sizeof(m->name)));
  m->ops                          = *ops;
  m->ctx                          = ctx;
  sim->monitors[sim->nmonitors++] = m;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSimMonitorsDestroy(SpamSim sim)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < sim->nmonitors; k++) {
    if (sim->monitors[k]->ops.destroy) PetscCall((*sim->monitors[k]->ops.destroy)(sim->monitors[k]));
    else PetscCall(PetscFree(sim->monitors[k]->ctx));
    PetscCall(PetscFree(sim->monitors[k]));
  }
  sim->nmonitors = 0;
  PetscFunctionReturn(0);
}

/* Every monitor sees the state after step `step` once. Collective. */
PetscErrorCode SpamSimMonitorsObserve(SpamSim sim, PetscInt step, PetscReal t)
{
  SpamObservation obs;

  PetscFunctionBegin;
  if (sim->observed_steps && sim->last_observed_step >= step) PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(SPAM_Observe, 0, 0, 0, 0));
  PetscCall(PetscMemzero(&obs, sizeof(obs)));
  obs.step = step;
  obs.t    = t;
  PetscCall(VecGetArrayRead(sim->X, &obs.u));
  for (PetscInt k = 0; k < sim->nmonitors; k++)
    if (sim->monitors[k]->ops.observe) PetscCall((*sim->monitors[k]->ops.observe)(sim->monitors[k], sim, &obs));
  PetscCall(VecRestoreArrayRead(sim->X, &obs.u));
  sim->observed_steps++;
  sim->last_observed_step = step;
  PetscCall(PetscLogEventEnd(SPAM_Observe, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* The run's figures. Collective. */
PetscErrorCode SpamSimMonitorsFinish(SpamSim sim)
{
  PetscFunctionBegin;
  if (!sim->observed_steps) PetscFunctionReturn(0);
  for (PetscInt k = 0; k < sim->nmonitors; k++)
    if (sim->monitors[k]->ops.finish) PetscCall((*sim->monitors[k]->ops.finish)(sim->monitors[k], sim));
  PetscFunctionReturn(0);
}

/* The monitors' members of the JSON summary; fp is NULL except on rank 0. Collective. */
PetscErrorCode SpamSimMonitorsJSON(SpamSim sim, FILE *fp)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < sim->nmonitors; k++)
    if (sim->monitors[k]->ops.json) PetscCall((*sim->monitors[k]->ops.json)(sim->monitors[k], sim, fp));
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
  opt->t_min = sim->average_after;
  opt->start = start;
  PetscFunctionReturn(0);
}
