/* The print monitor: a line every -spam_monitor N steps, of the columns -spam_monitor_columns names (default: the
   energies and |P|), then the speed and, for runs bounded by -ts_max_steps, the time left. To -spam_log FILE
   (rank 0 writes it) instead of stdout when given. */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

typedef enum {
  COL_STEP,
  COL_T,
  COL_KINETIC,
  COL_INTERNAL,
  COL_POTENTIAL,
  COL_TOTAL,
  COL_ENERGY_ERROR,
  COL_MOMENTUM,
  COL_TEMPERATURE,
  COL_PRESSURE,
  COL_DENSITY,
  COL_WALL_HEAT,
  COL_WALL_WORK,
  COL_TWIN,
  COL_N
} Column;

static const char *const ColumnNames[COL_N] = {"step", "t", "kinetic", "internal", "potential", "total", "energy_error", "momentum", "temperature", "pressure", "density", "wall_heat", "wall_work", "twin"};
static const char *const ColumnHelp = "step, t, kinetic, internal, potential, total, energy_error (relative), momentum (|P|), temperature, pressure, density (means over smoothed particles), wall_heat (the heat the walls took so far), wall_work (the "
                                      "work they did on the bulk so far), twin";

typedef struct {
  Column         col[COL_N];
  PetscInt       ncol;
  PetscBool      custom; /* -spam_monitor_columns given: a header line, and only these */
  PetscViewer    log;    /* -spam_log, or NULL for stdout */
  PetscLogDouble wall_last;
  PetscInt       step_last;
  PetscBool      started;
} Print;

/* The means of kT, P and rho over the smoothed particles at the state o->u. Collective. */
static PetscErrorCode FluidMeans(SpamSim sim, SpamObservation *o, PetscReal means[3])
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamStage     *stage     = SpamSimStage(sim);
  SpamObservers *observers = SpamSimObservers(sim);
  PetscReal      loc[4]    = {0, 0, 0, 0}, glob[4];

  PetscFunctionBegin;
  PetscCall(SpamPipelineObserveDensity(sim, o->u));
  for (PetscInt p = 0; p < particles->nown; p++) {
    PetscReal Prho2, P, kT;
    if (SpamModelTypeClass(model, stage->ptype[p]) != SPAM_TYPE_FLUID) continue;
    (void)model->eos->state(model->eos, observers->rho[p], o->u[p * particles->nstate + SPAM_E(model->dim)], &Prho2, &P, &kT);
    loc[0] += kT;
    loc[1] += P;
    loc[2] += observers->rho[p];
    loc[3] += 1.0;
  }
  PetscCall(MPIU_Allreduce(loc, glob, 4, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  for (PetscInt k = 0; k < 3; k++) means[k] = glob[3] > 0 ? glob[k] / glob[3] : 0.0;
  PetscFunctionReturn(0);
}

static PetscErrorCode PrintText(Print *pr, SpamSim sim, const char text[])
{
  PetscFunctionBegin;
  if (pr->log) PetscCall(PetscViewerASCIIPrintf(pr->log, "%s", text));
  else PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "%s", text));
  PetscFunctionReturn(0);
}

static PetscErrorCode PrintObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  SpamModel          *model      = SpamSimModel(sim);
  SpamMonitoring     *monitoring = SpamSimMonitoring(sim);
  Print              *pr         = (Print *)mon->ctx;
  const SpamEnergies *en         = &o->en;
  PetscReal           pmax = PetscMax(PetscAbsReal(en->momentum[0]), PetscMax(PetscAbsReal(en->momentum[1]), PetscAbsReal(en->momentum[2]))), means[3] = {0, 0, 0};
  PetscBool           fluid = PETSC_FALSE;
  char                line[1024];
  size_t              len = 0;
  PetscInt            maxsteps;
  TS                  ts;
  PetscLogDouble      now;

  PetscFunctionBegin;
  if (o->step % monitoring->monitor_every) PetscFunctionReturn(0);
  for (PetscInt c = 0; c < pr->ncol; c++)
    if (pr->col[c] == COL_TEMPERATURE || pr->col[c] == COL_PRESSURE || pr->col[c] == COL_DENSITY) fluid = PETSC_TRUE;
  if (fluid && model->has_fluid) PetscCall(FluidMeans(sim, o, means)); /* collective: every rank, whatever it prints */
  if (pr->custom && !pr->started) {
    for (PetscInt c = 0; c < pr->ncol; c++) {
      PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, c ? " %21s" : "%8s", ColumnNames[pr->col[c]]));
      len = strlen(line);
    }
    PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, "\n"));
    PetscCall(PrintText(pr, sim, line));
    len = 0;
  }
  for (PetscInt c = 0; c < pr->ncol; c++) {
    PetscReal v = 0.0;
    switch (pr->col[c]) {
    case COL_STEP:
      PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, pr->custom ? (c ? " %21" PetscInt_FMT : "%8" PetscInt_FMT) : "%6" PetscInt_FMT, o->step));
      len = strlen(line);
      continue;
    case COL_T: v = o->t; break;
    case COL_KINETIC: v = en->kinetic; break;
    case COL_INTERNAL: v = en->internal; break;
    case COL_POTENTIAL: v = en->potential; break;
    case COL_TOTAL: v = en->total; break;
    case COL_ENERGY_ERROR: v = o->has_initial && o->energy_initial != 0.0 ? (en->total - o->energy_initial) / PetscAbsReal(o->energy_initial) : 0.0; break;
    case COL_MOMENTUM: v = pmax; break;
    case COL_TEMPERATURE: v = means[0]; break;
    case COL_PRESSURE: v = means[1]; break;
    case COL_DENSITY: v = means[2]; break;
    case COL_WALL_HEAT:
    case COL_WALL_WORK:
      /* the ledgers hold the heat the walls took and the work done on them; the column is the walls' work on the
         bulk, as the summary's wall_work, so that the bulk's energy changes by wall_work - wall_heat */
      if (monitoring->walls.n > 0)
        for (PetscInt g = 0; g < monitoring->walls.ngroups; g++)
          v += pr->col[c] == COL_WALL_HEAT ? monitoring->walls.heat[(monitoring->walls.n - 1) * monitoring->walls.ngroups + g] : -monitoring->walls.work[(monitoring->walls.n - 1) * monitoring->walls.ngroups + g];
      break;
    case COL_TWIN: v = o->twin_separation; break;
    default: break;
    }
    if (pr->custom) PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, " %21.14e", (double)v));
    else if (pr->col[c] == COL_T) PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, " t %10.4f", (double)v));
    else if (pr->col[c] == COL_TOTAL) PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, "  total %.15e", (double)v));
    else if (pr->col[c] == COL_MOMENTUM) PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, "  |P| %.3e", (double)v));
    else PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, "  %s %.12e", ColumnNames[pr->col[c]], (double)v));
    len = strlen(line);
  }
  /* the speed since the last line, and the time left to -ts_max_steps */
  PetscCall(PetscTime(&now));
  PetscCall(SpamSimGetTS(sim, &ts));
  PetscCall(TSGetMaxSteps(ts, &maxsteps));
  if (pr->started && o->step > pr->step_last && now > pr->wall_last) {
    PetscReal rate = (PetscReal)(o->step - pr->step_last) / (PetscReal)(now - pr->wall_last);
    PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, "  %.4g steps/s", (double)rate));
    len = strlen(line);
    if (maxsteps > o->step && maxsteps < PETSC_MAX_INT) {
      PetscReal left = (maxsteps - o->step) / rate;
      PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, "  ETA %02d:%02d:%02d", (int)(left / 3600), (int)PetscFmodReal(left / 60, 60), (int)PetscFmodReal(left, 60)));
      len = strlen(line);
    }
  }
  PetscCall(PetscSNPrintf(line + len, sizeof(line) - len, "\n"));
  PetscCall(PrintText(pr, sim, line));
  pr->wall_last = now;
  pr->step_last = o->step;
  pr->started   = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static PetscErrorCode PrintDestroy(SpamMonitor mon)
{
  Print *pr = (Print *)mon->ctx;

  PetscFunctionBegin;
  PetscCall(PetscViewerDestroy(&pr->log));
  PetscCall(PetscFree(mon->ctx));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddPrint(SpamSim sim)
{
  SpamMonitoring *mon  = SpamSimMonitoring(sim);
  SpamMonitorOps  ops  = {PrintObserve, NULL, NULL, PrintDestroy, NULL, NULL};
  MPI_Comm        comm = PetscObjectComm((PetscObject)sim);
  Print          *pr;

  PetscFunctionBegin;
  if (mon->monitor_every <= 0) PetscFunctionReturn(0);
  PetscCall(PetscNew(&pr));
  if (mon->monitor_columns[0]) { /* -spam_monitor_columns a,b,c */
    char list[sizeof(mon->monitor_columns)], *save = NULL;
    pr->custom = PETSC_TRUE;
    PetscCall(PetscStrncpy(list, mon->monitor_columns, sizeof(list)));
    for (char *name = strtok_r(list, ",", &save); name; name = strtok_r(NULL, ",", &save)) {
      PetscInt  c;
      PetscBool same = PETSC_FALSE;
      for (c = 0; c < COL_N && !same; c++) PetscCall(PetscStrcmp(name, ColumnNames[c], &same));
      if (!same) {
        PetscCall(PetscFree(pr));
        SETERRQ(comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "-spam_monitor_columns: unknown column %s; the columns are %s", name, ColumnHelp);
      }
      PetscCheck(pr->ncol < COL_N, comm, PETSC_ERR_ARG_SIZ, "-spam_monitor_columns names more than %d columns", (int)COL_N);
      pr->col[pr->ncol++] = (Column)(c - 1);
    }
  } else { /* the classic line */
    Column def[] = {COL_STEP, COL_T, COL_KINETIC, COL_INTERNAL, COL_POTENTIAL, COL_TOTAL, COL_MOMENTUM};
    for (PetscInt k = 0; k < (PetscInt)(sizeof(def) / sizeof(def[0])); k++) pr->col[pr->ncol++] = def[k];
    if (SpamSimTwin(sim)) pr->col[pr->ncol++] = COL_TWIN;
  }
  if (mon->log_file[0]) PetscCall(PetscViewerASCIIOpen(comm, mon->log_file, &pr->log));
  PetscCall(SpamSimMonitorAdd(sim, "print", &ops, pr));
  PetscFunctionReturn(0);
}
