/* The time-step monitor: after every step, the terms' estimates of the largest stable step (SpamTermOps.timestep:
   sound for the continuum, the diffusion limits of viscosity and conduction, ...) from the run's largest sound
   speed and speed and smallest density; the smallest of each met in the run, and a warning when -ts_dt exceeds
   one. It also records the largest speed, with which the step control caps adaptive steps. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

#define MAX_NAMES 8

typedef struct {
  PetscInt  n;
  char      name[MAX_NAMES][32];
  PetscReal dt[MAX_NAMES];
  PetscBool warned;
} Estimates;

static PetscErrorCode Fold(Estimates *est, const char name[], PetscReal dt)
{
  PetscBool same = PETSC_FALSE;
  PetscInt  k;

  PetscFunctionBegin;
  for (k = 0; k < est->n; k++) {
    PetscCall(PetscStrcmp(est->name[k], name, &same));
    if (same) break;
  }
  if (!same) {
    if (dt >= PETSC_MAX_REAL || est->n == MAX_NAMES) PetscFunctionReturn(0);
    PetscCall(PetscStrncpy(est->name[est->n], name, sizeof(est->name[0])));
    est->dt[est->n++] = dt;
    PetscFunctionReturn(0);
  }
  est->dt[k] = PetscMin(est->dt[k], dt);
  PetscFunctionReturn(0);
}

static PetscReal Smallest(const Estimates *est)
{
  PetscReal m = PETSC_MAX_REAL;

  for (PetscInt k = 0; k < est->n; k++) m = PetscMin(m, est->dt[k]);
  return m;
}

static PetscErrorCode TimeStepObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  SpamParticles  *particles  = SpamSimParticles(sim);
  SpamModel      *model      = SpamSimModel(sim);
  SpamStage      *stage      = SpamSimStage(sim);
  SpamMonitoring *monitoring = SpamSimMonitoring(sim);
  Estimates      *est        = (Estimates *)mon->ctx;
  PetscReal       loc[3]     = {stage->c2max, 0.0, -stage->rhomin}, glob[3], dt;
  SpamStepScales  s;
  TS              ts;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < particles->nown; p++) {
    PetscReal v2 = 0.0;
    if (SpamModelTypeClass(model, stage->ptype[p]) == SPAM_TYPE_WALL) continue;
    for (PetscInt d = 0; d < model->dim; d++) v2 += PetscSqr(o->u[p * particles->nstate + SPAM_V(model->dim) + d]);
    loc[1] = PetscMax(loc[1], v2);
  }
  PetscCall(MPIU_Allreduce(loc, glob, 3, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sim)));
  monitoring->vmax2 = glob[1];                                                 /* for the step control's cap on adaptive steps */
  if (!model->has_fluid || -glob[2] >= PETSC_MAX_REAL) PetscFunctionReturn(0); /* no pass 1 yet */
  s.c2max  = glob[0];
  s.v2max  = glob[1];
  s.rhomin = -glob[2];
  s.h      = model->h;
  s.mass   = model->type_mass[SPAM_TYPE_FLUID];
  for (PetscInt t = 0; t < model->nterms; t++) {
    const char *names[SPAM_MAX_STEP_ESTIMATES];
    PetscReal   dts[SPAM_MAX_STEP_ESTIMATES];
    PetscInt    n = 0;
    if (!model->terms[t]->ops.timestep) continue;
    PetscCall((*model->terms[t]->ops.timestep)(model->terms[t], model, &s, &n, names, dts));
    for (PetscInt k = 0; k < n; k++) PetscCall(Fold(est, names[k], dts[k]));
  }
  PetscCall(SpamSimGetTS(sim, &ts));
  PetscCall(TSGetTimeStep(ts, &dt));
  if (!est->warned && dt > Smallest(est)) {
    MPI_Comm comm = PetscObjectComm((PetscObject)sim);
    est->warned   = PETSC_TRUE;
    PetscCall(PetscPrintf(comm, "WARNING: -ts_dt %g exceeds the time-step estimate %g (", (double)dt, (double)Smallest(est)));
    for (PetscInt k = 0; k < est->n; k++) PetscCall(PetscPrintf(comm, "%s%s %g", k ? ", " : "", est->name[k], (double)est->dt[k]));
    PetscCall(PetscPrintf(comm, ")\n"));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode TimeStepFinish(SpamMonitor mon, SpamSim sim)
{
  Estimates *est = (Estimates *)mon->ctx;
  PetscReal  dt, smallest = Smallest(est);
  TS         ts;

  PetscFunctionBegin;
  PetscCall(SpamSimGetTS(sim, &ts));
  PetscCall(TSGetTimeStep(ts, &dt));
  PetscCall(SpamSimSetFigure(sim, "dt", dt));
  if (smallest < PETSC_MAX_REAL) {
    PetscCall(SpamSimSetFigure(sim, "dt_estimate", smallest));
    PetscCall(SpamSimSetFigure(sim, "dt_over_estimate", dt / smallest));
    for (PetscInt k = 0; k < est->n; k++) {
      char name[SPAM_NAME_LEN];
      PetscCall(PetscSNPrintf(name, sizeof(name), "dt_estimate_%s", est->name[k]));
      PetscCall(SpamSimSetFigure(sim, name, est->dt[k]));
    }
  }
  PetscFunctionReturn(0);
}

/* For a checkpoint: n, warned, the n smallest estimates, then their names, a real per character. */
static PetscErrorCode TimeStepSave(SpamMonitor mon, SpamSim sim, PetscInt *n, PetscReal **buf)
{
  Estimates *est = (Estimates *)mon->ctx;
  PetscInt   len = sizeof(est->name[0]);
  PetscReal *b;

  PetscFunctionBegin;
  (void)sim;
  PetscCall(PetscMalloc1(2 + est->n * (1 + len), &b));
  b[0] = (PetscReal)est->n;
  b[1] = est->warned ? 1.0 : 0.0;
  for (PetscInt k = 0; k < est->n; k++) {
    b[2 + k] = est->dt[k];
    for (PetscInt c = 0; c < len; c++) b[2 + est->n + k * len + c] = (PetscReal)(unsigned char)est->name[k][c];
  }
  *n   = 2 + est->n * (1 + len);
  *buf = b;
  PetscFunctionReturn(0);
}

static PetscErrorCode TimeStepLoad(SpamMonitor mon, SpamSim sim, PetscInt n, const PetscReal b[])
{
  Estimates *est = (Estimates *)mon->ctx;
  PetscInt   len = sizeof(est->name[0]);

  PetscFunctionBegin;
  (void)sim;
  PetscCheck(n >= 2 && b[0] >= 0 && b[0] <= MAX_NAMES && n == 2 + (PetscInt)b[0] * (1 + len), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The time-step monitor's record in the checkpoint is damaged");
  est->n      = (PetscInt)b[0];
  est->warned = (PetscBool)(b[1] != 0.0);
  for (PetscInt k = 0; k < est->n; k++) {
    est->dt[k] = b[2 + k];
    for (PetscInt c = 0; c < len; c++) est->name[k][c] = (char)(unsigned char)b[2 + est->n + k * len + c];
    est->name[k][len - 1] = 0;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddTimeStep(SpamSim sim)
{
  Estimates     *est;
  SpamMonitorOps ops = {TimeStepObserve, TimeStepFinish, NULL, NULL, TimeStepSave, TimeStepLoad};

  PetscFunctionBegin;
  PetscCall(PetscNew(&est));
  PetscCall(SpamSimMonitorAdd(sim, "timestep", &ops, est));
  PetscFunctionReturn(0);
}
