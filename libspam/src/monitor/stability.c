/* The stability monitor: instability detected by the run itself (energy growth past -spam_blowup_energy, or,
   with walls, growth of the energy balance's residual; a NaN; a particle leaving the box across a wall-bounded
   side; a state outside the EOS's range). The run then stops cleanly and says why. */
#include <spam/impl/simimpl.h>

static const char *const SpamUnstableWhy[] =
  {"", "energy growth past -spam_blowup_energy", "a NaN in the state", "a particle left the box", "a particle jumped past the skin", "a density and energy outside the range of the equation of state -spam_eos"};

/* Which particle the EOS could not hold, and its state: the lowest id over the ranks; collective. */
static PetscErrorCode EOSInvalidDetail(SpamSim sim)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sim);
  PetscInt  id = PETSC_MAX_INT, gid, count = sim->stage.eos_invalid, gcount, *pid;
  PetscReal st[2] = {PETSC_MIN_REAL, PETSC_MIN_REAL}, gst[2];

  PetscFunctionBegin;
  if (sim->stage.eos_invalid) {
    PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&pid));
    id = pid[sim->stage.eos_invalid_index];
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&pid));
  }
  PetscCall(MPIU_Allreduce(&id, &gid, 1, MPIU_INT, MPI_MIN, comm));
  PetscCall(MPIU_Allreduce(&count, &gcount, 1, MPIU_INT, MPI_SUM, comm));
  if (id == gid) {
    st[0] = sim->stage.eos_invalid_rho;
    st[1] = sim->stage.eos_invalid_e;
  }
  PetscCall(MPIU_Allreduce(st, gst, 2, MPIU_REAL, MPIU_MAX, comm));
  sim->mon.unstable_particle = gid;
  sim->mon.unstable_e        = gst[1];
  PetscCall(PetscSNPrintf(sim->mon.unstable_detail, sizeof(sim->mon.unstable_detail), " %s: particle %" PetscInt_FMT " has internal energy e = %g at density rho = %g (%" PetscInt_FMT " particle%s so)", sim->model.eos_type, gid, (double)gst[1], (double)gst[0], gcount, gcount == 1 ? "" : "s"));
  PetscFunctionReturn(0);
}

/* The name of state slot k (positions, velocities, e, then the layout's further slots). */
static void SlotName(SpamSim sim, PetscInt k, char name[], size_t len)
{
  static const char xyz[] = "xyz";
  if (k < sim->model.dim) (void)PetscSNPrintf(name, len, "%c", xyz[k]);
  else if (k < 2 * sim->model.dim) (void)PetscSNPrintf(name, len, "v%c", xyz[k - sim->model.dim]);
  else if (k == 2 * sim->model.dim) (void)PetscSNPrintf(name, len, "e");
  else (void)PetscSNPrintf(name, len, "state[%" PetscInt_FMT "]", k);
}

/* The run stops as unstable at step for a reason found outside the monitors' observation (4: a particle jumps past
   the largest skin the subdomains allow), at the state u; the particle and quantity are located. Collective. */
PetscErrorCode SpamStabilityStop(SpamSim sim, PetscInt step, PetscInt reason, const PetscReal u[])
{
  PetscFunctionBegin;
  sim->mon.unstable        = PETSC_TRUE;
  sim->mon.unstable_step   = step;
  sim->mon.unstable_reason = reason;
  PetscCall(SpamStabilityLocate(sim, u, reason, 0.0));
  PetscFunctionReturn(0);
}

/* The post-mortem of a verdict: the particle (its id) and the quantity that gave it away, with its value.
   A NaN or a particle out of the box: the lowest id with a non-finite slot or a coordinate beyond a wall; energy
   growth and a jump past the skin: the fastest particle (where the energy went), with its speed; the EOS: the
   particle EOSInvalidDetail() names. total is the energy (or the balance's residual) for growth. Collective. */
PetscErrorCode SpamStabilityLocate(SpamSim sim, const PetscReal u[], PetscInt reason, PetscReal total)
{
  MPI_Comm  comm = PetscObjectComm((PetscObject)sim);
  PetscInt *pid, id = PETSC_MAX_INT, gid, slot = -1;
  PetscReal val[2] = {0.0, 0.0}, gval[2];

  PetscFunctionBegin;
  if (reason == 5) { /* EOSInvalidDetail() named the particle */
    PetscCall(PetscStrncpy(sim->mon.unstable_quantity, "e", sizeof(sim->mon.unstable_quantity)));
    sim->mon.unstable_value = sim->mon.unstable_e;
    PetscFunctionReturn(0);
  }
  sim->mon.unstable_particle = -1;
  sim->mon.unstable_value    = total;
  PetscCall(PetscStrncpy(sim->mon.unstable_quantity, reason == 1 ? "E" : "", sizeof(sim->mon.unstable_quantity)));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&pid));
  if (reason == 2 || reason == 3) {
    for (PetscInt p = 0; p < sim->particles.nown; p++)
      for (PetscInt k = 0; k < (reason == 2 ? sim->particles.nstate : sim->model.dim); k++) {
        PetscReal x   = u[p * sim->particles.nstate + k];
        PetscBool bad = reason == 2 ? PetscIsInfOrNanReal(x) : (PetscBool)(!sim->particles.periodic[k] && (x < sim->particles.box_lo[k] - sim->lists.rlist || x > sim->particles.box_hi[k] + sim->lists.rlist));
        if (bad && pid[p] < id) {
          id     = pid[p];
          slot   = k;
          val[0] = x;
          break;
        }
      }
    PetscCall(MPIU_Allreduce(&id, &gid, 1, MPIU_INT, MPI_MIN, comm));
    if (id != gid) val[0] = 0.0; /* ids are unique: the owner alone adds its value (a sum keeps NaN and inf) */
    val[1] = id == gid ? (PetscReal)slot : 0.0;
    PetscCall(MPIU_Allreduce(val, gval, 2, MPIU_REAL, MPIU_SUM, comm));
    if (gid != PETSC_MAX_INT) {
      sim->mon.unstable_particle = gid;
      sim->mon.unstable_value    = gval[0];
      SlotName(sim, (PetscInt)gval[1], sim->mon.unstable_quantity, sizeof(sim->mon.unstable_quantity));
    } else PetscCall(PetscStrncpy(sim->mon.unstable_quantity, "E", sizeof(sim->mon.unstable_quantity))); /* the total alone */
  } else {                                                                                               /* the fastest particle; ties: the lowest id */
    PetscReal v2   = -1.0, gv2;
    PetscInt  best = -1;
    for (PetscInt p = 0; p < sim->particles.nown; p++) {
      PetscReal s = 0.0;
      for (PetscInt d = 0; d < sim->model.dim; d++) s += PetscSqr(u[p * sim->particles.nstate + sim->model.dim + d]);
      if (s > v2 || (s == v2 && pid[p] < pid[best])) {
        v2   = s;
        best = p;
      }
    }
    PetscCall(MPIU_Allreduce(&v2, &gv2, 1, MPIU_REAL, MPIU_MAX, comm));
    if (best >= 0 && v2 == gv2) id = pid[best];
    PetscCall(MPIU_Allreduce(&id, &gid, 1, MPIU_INT, MPI_MIN, comm));
    if (gid != PETSC_MAX_INT) sim->mon.unstable_particle = gid;
    if (reason == 4) {
      PetscCall(PetscStrncpy(sim->mon.unstable_quantity, "speed", sizeof(sim->mon.unstable_quantity)));
      sim->mon.unstable_value = PetscSqrtReal(gv2);
    }
  }
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&pid));
  PetscFunctionReturn(0);
}

static PetscErrorCode StabilityObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  const SpamEnergies *en  = &o->en;
  PetscInt            loc = 0, glob;

  PetscFunctionBegin;
  (void)mon;
  if (sim->mon.unstable) PetscFunctionReturn(0);
  if (PetscIsInfOrNanReal(en->total)) loc = 2;
  else if (o->has_balance) { /* walls do work and take heat: judge the energy balance instead */
    if (PetscIsInfOrNanReal(o->balance_residual)) loc = 2;
    else if (PetscAbsReal(o->balance_residual) > sim->mon.blowup_energy * o->balance_scale) loc = 1;
  } else if (o->has_initial && PetscAbsReal(en->total - o->energy_initial) > sim->mon.blowup_energy * PetscAbsReal(o->energy_initial)) loc = 1;
  if (!loc && sim->stage.eos_invalid) loc = 5; /* the last pass 1 met a state its EOS cannot hold */
  for (PetscInt p = 0; p < sim->particles.nown && !loc; p++)
    for (PetscInt d = 0; d < sim->model.dim; d++) {
      PetscReal x = o->u[p * sim->particles.nstate + d];
      if (PetscIsInfOrNanReal(x)) loc = 2;
      else if (!sim->particles.periodic[d] && (x < sim->particles.box_lo[d] - sim->lists.rlist || x > sim->particles.box_hi[d] + sim->lists.rlist)) loc = 3;
    }
  PetscCall(MPIU_Allreduce(&loc, &glob, 1, MPIU_INT, MPI_MAX, PetscObjectComm((PetscObject)sim)));
  if (glob) {
    sim->mon.unstable           = PETSC_TRUE;
    sim->mon.unstable_step      = o->step;
    sim->mon.unstable_reason    = glob;
    sim->mon.unstable_detail[0] = 0;
    if (glob == 5) PetscCall(EOSInvalidDetail(sim));
    PetscCall(SpamStabilityLocate(sim, o->u, glob, en->total));
    if ((glob == 1 || (glob == 2 && sim->mon.unstable_particle < 0 && !PetscIsInfOrNanReal(en->total))) && o->has_balance) {
      /* with walls the verdict is the energy balance's */
      PetscCall(PetscStrncpy(sim->mon.unstable_quantity, "energy_balance_residual", sizeof(sim->mon.unstable_quantity)));
      sim->mon.unstable_value = o->balance_residual;
    }
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "UNSTABLE at step %" PetscInt_FMT ": %s%s; the run stops here\n", o->step, SpamUnstableWhy[glob], sim->mon.unstable_detail));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode StabilityFinish(SpamMonitor mon, SpamSim sim)
{
  PetscFunctionBegin;
  (void)mon;
  PetscCall(SpamSimSetFigure(sim, "unstable", sim->mon.unstable ? 1.0 : 0.0));
  if (sim->mon.unstable) {
    PetscCall(SpamSimSetFigure(sim, "unstable_step", (PetscReal)sim->mon.unstable_step));
    PetscCall(SpamSimSetFigure(sim, "unstable_reason", (PetscReal)sim->mon.unstable_reason));
    PetscCall(SpamSimSetFigureString(sim, "unstable_why", SpamUnstableWhy[sim->mon.unstable_reason]));
    /* the post-mortem: which particle (id; -1 when none is to blame), which quantity, its value */
    PetscCall(SpamSimSetFigure(sim, "unstable_particle", (PetscReal)sim->mon.unstable_particle));
    PetscCall(SpamSimSetFigureString(sim, "unstable_quantity", sim->mon.unstable_quantity));
    PetscCall(SpamSimSetFigure(sim, "unstable_value", sim->mon.unstable_value));
    if (sim->mon.unstable_reason == 5) PetscCall(SpamSimSetFigure(sim, "unstable_e", sim->mon.unstable_e));
  }
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetUnstable - Whether the run has stopped as unstable, and where: the verdict of the stability monitor as
  soon as it is given (after the step that broke), before the run's figures are computed

  Not collective

  Input Parameter:
. sim - the simulation

  Output Parameters:
+ unstable - whether the run stopped as unstable
. step     - the step at which it did (-1 if it did not)
. particle - the id of the particle to blame (-1 when none is)
. quantity - the quantity that gave it away (x, vy, e, E, energy_balance_residual, speed, ...; "" if not unstable); borrowed
. value    - its value
- why      - the reason in words ("" if not unstable); borrowed

  Notes:
  Any output argument may be NULL. The figures unstable, unstable_step, unstable_particle, unstable_quantity,
  unstable_value and unstable_why give the same once SpamSimSolve() has computed the figures.

  Level: intermediate

.seealso: SpamSimStep(), SpamSimSolve(), SpamSimGetFigure()
@*/
PetscErrorCode SpamSimGetUnstable(SpamSim sim, PetscBool *unstable, PetscInt *step, PetscInt *particle, const char **quantity, PetscReal *value, const char **why)
{
  PetscBool u;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sim, SPAM_SIM_CLASSID, 1);
  u = sim->mon.unstable;
  if (unstable) *unstable = u;
  if (step) *step = u ? sim->mon.unstable_step : -1;
  if (particle) *particle = u ? sim->mon.unstable_particle : -1;
  if (quantity) *quantity = u ? sim->mon.unstable_quantity : "";
  if (value) *value = u ? sim->mon.unstable_value : 0.0;
  if (why) *why = u ? SpamUnstableWhy[sim->mon.unstable_reason] : "";
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddStability(SpamSim sim)
{
  SpamMonitorOps ops = {StabilityObserve, StabilityFinish, NULL, NULL, NULL, NULL};

  PetscFunctionBegin;
  PetscCall(SpamSimMonitorAdd(sim, "stability", &ops, NULL));
  PetscFunctionReturn(0);
}
