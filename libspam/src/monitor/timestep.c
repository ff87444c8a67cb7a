/* The time-step monitor: estimates from the last pass 1 and the present speeds, sound (CFL 0.25 h / (c + |v|))
   and the diffusion limits of viscosity (0.125 rho h^2 / eta) and conduction (0.125 rho h^2 / (m kappa)), h the
   range; the smallest met in the run, and a warning when -ts_dt exceeds them. It also records the largest
   speed, with which the step control caps adaptive steps. */
#include <spam/impl/simimpl.h>

static PetscErrorCode TimeStepObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  PetscReal loc[3] = {sim->stage_c2max, 0.0, -sim->stage_rhomin}, glob[3], h = sim->h, c, dt;

  PetscFunctionBegin;
  (void)mon;
  for (PetscInt p = 0; p < sim->nown; p++) {
    PetscReal v2 = 0.0;
    if (sim->ptype[p] == SPAM_TYPE_WALL) continue;
    for (PetscInt d = 0; d < sim->dim; d++) v2 += PetscSqr(o->u[p * sim->nstate + SPAM_V(sim->dim) + d]);
    loc[1] = PetscMax(loc[1], v2);
  }
  PetscCall(MPIU_Allreduce(loc, glob, 3, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sim)));
  sim->vmax2 = glob[1];                                                      /* for the step control's cap on adaptive steps */
  if (!sim->has_fluid || -glob[2] >= PETSC_MAX_REAL) PetscFunctionReturn(0); /* no pass 1 yet */
  c = PetscSqrtReal(glob[0]) + PetscSqrtReal(glob[1]);
  if (c > 0.0) sim->dt_sound = PetscMin(sim->dt_sound, 0.25 * h / c);
  if (sim->eta > 0.0) sim->dt_viscous = PetscMin(sim->dt_viscous, 0.125 * (-glob[2]) * h * h / sim->eta);
  if (sim->kappa > 0.0) sim->dt_conductive = PetscMin(sim->dt_conductive, 0.125 * (-glob[2]) * h * h / (sim->mass * sim->kappa));
  PetscCall(TSGetTimeStep(sim->ts, &dt));
  if (!sim->dt_warned && dt > PetscMin(sim->dt_sound, PetscMin(sim->dt_viscous, sim->dt_conductive))) {
    sim->dt_warned = PETSC_TRUE;
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "WARNING: -ts_dt %g exceeds the time-step estimate %g (sound %g, viscous %g, conductive %g)\n", (double)dt, (double)PetscMin(sim->dt_sound, PetscMin(sim->dt_viscous, sim->dt_conductive)),
                          (double)sim->dt_sound, (double)sim->dt_viscous, (double)sim->dt_conductive));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode TimeStepFinish(SpamMonitor mon, SpamSim sim)
{
  PetscReal dt, est = PetscMin(sim->dt_sound, PetscMin(sim->dt_viscous, sim->dt_conductive));

  PetscFunctionBegin;
  (void)mon;
  PetscCall(TSGetTimeStep(sim->ts, &dt));
  PetscCall(SpamSimSetFigure(sim, "dt", dt));
  if (est < PETSC_MAX_REAL) {
    PetscCall(SpamSimSetFigure(sim, "dt_estimate", est));
    PetscCall(SpamSimSetFigure(sim, "dt_over_estimate", dt / est));
    if (sim->dt_sound < PETSC_MAX_REAL) PetscCall(SpamSimSetFigure(sim, "dt_estimate_sound", sim->dt_sound));
    if (sim->dt_viscous < PETSC_MAX_REAL) PetscCall(SpamSimSetFigure(sim, "dt_estimate_viscous", sim->dt_viscous));
    if (sim->dt_conductive < PETSC_MAX_REAL) PetscCall(SpamSimSetFigure(sim, "dt_estimate_conductive", sim->dt_conductive));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddTimeStep(SpamSim sim)
{
  SpamMonitorOps ops = {TimeStepObserve, TimeStepFinish, NULL, NULL};

  PetscFunctionBegin;
  PetscCall(SpamSimMonitorAdd(sim, "timestep", &ops, NULL));
  PetscFunctionReturn(0);
}
