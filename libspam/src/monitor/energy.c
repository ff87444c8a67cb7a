/* The energy monitor: energies and momentum after every step, their series, and the run's conservation and
   internal-energy figures. */
#include <spam/impl/simimpl.h>

typedef struct {
  PetscInt   n, cap;
  PetscReal *t, *kinetic, *internal, *potential, *total, *pmax, *twin_sep;
  PetscInt  *step;
  SpamStats  ustats; /* the internal energy at every step of a fixed-step run, for its mean's error */
} Series;

static PetscErrorCode SeriesPush(Series *s, const SpamObservation *o)
{
  PetscFunctionBegin;
  if (s->n == s->cap) {
    s->cap = PetscMax(2 * s->cap, 256);
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->t));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->kinetic));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->internal));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->potential));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->total));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->pmax));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->twin_sep));
    PetscCall(PetscRealloc(sizeof(PetscInt) * s->cap, &s->step));
  }
  s->step[s->n]      = o->step;
  s->t[s->n]         = o->t;
  s->kinetic[s->n]   = o->en.kinetic;
  s->internal[s->n]  = o->en.internal;
  s->potential[s->n] = o->en.potential;
  s->total[s->n]     = o->en.total;
  s->pmax[s->n]      = PetscMax(PetscAbsReal(o->en.momentum[0]), PetscMax(PetscAbsReal(o->en.momentum[1]), PetscAbsReal(o->en.momentum[2])));
  s->twin_sep[s->n]  = o->twin_separation;
  s->n++;
  PetscFunctionReturn(0);
}

static PetscErrorCode EnergyDestroy(SpamMonitor mon)
{
  Series *s = (Series *)mon->ctx;

  PetscFunctionBegin;
  PetscCall(PetscFree(s->t));
  PetscCall(PetscFree(s->kinetic));
  PetscCall(PetscFree(s->internal));
  PetscCall(PetscFree(s->potential));
  PetscCall(PetscFree(s->total));
  PetscCall(PetscFree(s->pmax));
  PetscCall(PetscFree(s->twin_sep));
  PetscCall(PetscFree(s->step));
  PetscCall(SpamStatsDestroy(&s->ustats));
  PetscCall(PetscFree(mon->ctx));
  PetscFunctionReturn(0);
}

static PetscErrorCode EnergyObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  Series *s = (Series *)mon->ctx;

  PetscFunctionBegin;
  PetscCall(SpamComputeEnergies(sim, o->u, &o->en));
  if (s->n) {
    o->energy_initial = s->total[0];
    o->has_initial    = PETSC_TRUE;
  }
  PetscCall(SeriesPush(s, o));
  if (sim->has_fluid) {
    if (!s->ustats && s->n == 1) { /* the first observation: at set-up, or after a new state */
      TSAdapt   adapt;
      PetscBool fixed;
      PetscCall(TSGetAdapt(sim->ts, &adapt));
      PetscCall(PetscObjectTypeCompare((PetscObject)adapt, TSADAPTNONE, &fixed));
      if (fixed) { /* equal intervals: what the statistics module assumes */
        SpamStatsOptions opt;
        PetscReal        dt;
        PetscCall(TSGetTimeStep(sim->ts, &dt));
        PetscCall(SpamStatsOptionsDefault(&opt));
        opt.t0    = o->t;
        opt.t_min = sim->average_after;
        opt.start = SPAM_STATS_START_MSER; /* from the data, at or after -spam_average_after */
        PetscCall(SpamStatsCreate(dt, &opt, &s->ustats));
      }
    }
    if (s->ustats) PetscCall(SpamStatsPush(s->ustats, o->en.internal));
  }
  PetscFunctionReturn(0);
}

/* Figures of the whole run from the series. */
static PetscErrorCode EnergyFinish(SpamMonitor mon, SpamSim sim)
{
  Series         *s = (Series *)mon->ctx;
  PetscReal       e0, drift = 0.0, pmax = 0.0, umean = 0.0, uvar = 0.0, tmean = 0.0, stt = 0.0, stu = 0.0, start = sim->average_after;
  PetscInt        n = s->n, k0 = 0, nav;
  SpamStatsResult r;
  PetscBool       have_stats = PETSC_FALSE, too_short_for_mser = PETSC_FALSE;

  PetscFunctionBegin;
  if (!n) PetscFunctionReturn(0);
  e0 = s->total[0];
  if (s->ustats && s->t[n - 1] > sim->average_after) { /* the start the data choose, and the mean's error */
    PetscInt64 count;
    PetscCall(SpamStatsGetCount(s->ustats, &count));
    if (count > 2) {
      PetscCall(SpamStatsCompute(s->ustats, &r));
      /* too few independent samples for MSER to tell a transient from a slow fluctuation: it would cut the
         fluctuation; then the -spam_average_after window, its error a lower bound */
      if (r.too_short && r.average_from_time > sim->average_after) {
        PetscCall(SpamStatsSetStart(s->ustats, SPAM_STATS_START_FIXED, sim->average_after));
        PetscCall(SpamStatsCompute(s->ustats, &r));
        too_short_for_mser = PETSC_TRUE;
      }
      start      = r.average_from_time;
      have_stats = PETSC_TRUE;
    }
  }
  /* the stats' start lies on a sample; allow for rounding in its time */
  while (k0 < n - 1 && s->t[k0] < start - 1e-9 * PetscMax(1.0, PetscAbsReal(start))) k0++;
  nav = n - k0;
  for (PetscInt k = 0; k < n; k++) {
    drift = PetscMax(drift, PetscAbsReal(s->total[k] - e0));
    pmax  = PetscMax(pmax, s->pmax[k]);
  }
  for (PetscInt k = k0; k < n; k++) {
    umean += s->internal[k] / nav;
    tmean += s->t[k] / nav;
  }
  for (PetscInt k = k0; k < n; k++) {
    uvar += PetscSqr(s->internal[k] - umean) / nav;
    stt += PetscSqr(s->t[k] - tmean);
    stu += (s->t[k] - tmean) * (s->internal[k] - umean);
  }
  PetscCall(SpamSimSetFigure(sim, "steps", (PetscReal)s->step[n - 1]));
  PetscCall(SpamSimSetFigure(sim, "time", s->t[n - 1]));
  PetscCall(SpamSimSetFigure(sim, "energy_total_initial", e0));
  PetscCall(SpamSimSetFigure(sim, "energy_drift_rel", e0 != 0.0 ? drift / PetscAbsReal(e0) : drift));
  PetscCall(SpamSimSetFigure(sim, "energy_final_rel", e0 != 0.0 ? (s->total[n - 1] - e0) / PetscAbsReal(e0) : s->total[n - 1]));
  PetscCall(SpamSimSetFigure(sim, "momentum_max", pmax));
  if (sim->nglobal_slots) { /* the global slots' final values */
    PetscReal        g[SPAM_MAX_GLOBAL];
    const PetscReal *u;
    char             name[SPAM_NAME_LEN];
    PetscCall(VecGetArrayRead(sim->X, &u));
    PetscCall(SpamGlobalSlotsShare(sim, u, g));
    PetscCall(VecRestoreArrayRead(sim->X, &u));
    for (PetscInt k = 0; k < sim->nglobal_slots; k++) {
      PetscCall(PetscSNPrintf(name, sizeof(name), "global_%s", sim->global_names[k]));
      PetscCall(SpamSimSetFigure(sim, name, g[k]));
    }
  }
  if (sim->has_fluid && umean != 0.0) {
    PetscReal slope = stt > 0.0 ? stu / stt : 0.0;
    PetscCall(SpamSimSetFigure(sim, "internal_energy_mean", umean));
    PetscCall(SpamSimSetFigure(sim, "internal_energy_rms_rel", PetscSqrtReal(uvar) / PetscAbsReal(umean)));
    PetscCall(SpamSimSetFigure(sim, "internal_energy_slope", slope));
    /* the drift a linear fit gives over the whole run, relative to the mean */
    PetscCall(SpamSimSetFigure(sim, "internal_energy_drift_rel", slope * (s->t[n - 1] - s->t[k0]) / PetscAbsReal(umean)));
    PetscCall(SpamSimSetFigure(sim, "average_from_time", s->t[k0]));
    PetscCall(SpamSimSetFigure(sim, "internal_energy_average_from_time", s->t[k0]));
    PetscCall(SpamSimSetFigureString(sim, "internal_energy_average_rule", have_stats ? (start > sim->average_after ? "mser" : (too_short_for_mser ? "fixed (-spam_average_after: too short a run for MSER)" : "fixed (-spam_average_after)")) : (s->ustats ? "last sample (the run ended before -spam_average_after)" : "fixed (-spam_average_after; adaptive steps: no error bar)")));
    if (have_stats) { /* the mean's error from its measured autocorrelation time */
      PetscCall(SpamSimSetFigure(sim, "internal_energy_mean_err", r.err));
      PetscCall(SpamSimSetFigure(sim, "internal_energy_tau", r.tau));
      PetscCall(SpamSimSetFigure(sim, "internal_energy_err_lower_bound", r.too_short ? 1.0 : 0.0));
    }
  }
  PetscFunctionReturn(0);
}

static void JSONNumber(FILE *fp, PetscReal v)
{
  if (PetscIsInfOrNanReal(v)) fprintf(fp, "null");
  else fprintf(fp, "%.17g", (double)v);
}

/* The energy series, thinned to at most ~2000 points, for pictures. */
static PetscErrorCode EnergyJSON(SpamMonitor mon, SpamSim sim, FILE *fp)
{
  Series          *s        = (Series *)mon->ctx;
  PetscInt         every    = s->n > 2000 ? (s->n + 1999) / 2000 : 1;
  const char      *names[6] = {"t", "kinetic", "internal", "potential", "total", "twin_separation"};
  const PetscReal *cols[6]  = {s->t, s->kinetic, s->internal, s->potential, s->total, s->twin_sep};

  PetscFunctionBegin;
  if (!fp) PetscFunctionReturn(0);
  fprintf(fp, ",\n  \"series\": {\n    \"step\": [");
  for (PetscInt k = 0; k < s->n; k += every) fprintf(fp, "%s%" PetscInt_FMT, k ? ", " : "", s->step[k]);
  fprintf(fp, "]");
  for (PetscInt c = 0; c < (sim->twin ? 6 : 5); c++) {
    fprintf(fp, ",\n    \"%s\": [", names[c]);
    for (PetscInt k = 0; k < s->n; k += every) {
      fprintf(fp, "%s", k ? ", " : "");
      JSONNumber(fp, cols[c][k]);
    }
    fprintf(fp, "]");
  }
  fprintf(fp, "\n  }");
  PetscFunctionReturn(0);
}

/* The series and the internal energy's statistics, for a checkpoint: n, whether there are statistics, the eight
   series of n, then the statistics' record. */
static PetscErrorCode EnergySave(SpamMonitor mon, SpamSim sim, PetscInt *n, PetscReal **buf)
{
  Series    *s  = (Series *)mon->ctx;
  PetscInt   ns = 0, k = 0, N = s->n;
  PetscReal *st = NULL, *b;

  PetscFunctionBegin;
  (void)sim;
  if (s->ustats) PetscCall(SpamStatsSave(s->ustats, &ns, &st));
  PetscCall(PetscMalloc1(2 + 8 * N + ns, &b));
  b[k++] = (PetscReal)N;
  b[k++] = s->ustats ? 1.0 : 0.0;
  for (PetscInt i = 0; i < N; i++) b[k++] = (PetscReal)s->step[i];
  PetscCall(PetscArraycpy(b + k, s->t, N));
  PetscCall(PetscArraycpy(b + k + N, s->kinetic, N));
  PetscCall(PetscArraycpy(b + k + 2 * N, s->internal, N));
  PetscCall(PetscArraycpy(b + k + 3 * N, s->potential, N));
  PetscCall(PetscArraycpy(b + k + 4 * N, s->total, N));
  PetscCall(PetscArraycpy(b + k + 5 * N, s->pmax, N));
  PetscCall(PetscArraycpy(b + k + 6 * N, s->twin_sep, N));
  k += 7 * N;
  if (ns) PetscCall(PetscArraycpy(b + k, st, ns));
  PetscCall(PetscFree(st));
  *n   = k + ns;
  *buf = b;
  PetscFunctionReturn(0);
}

static PetscErrorCode EnergyLoad(SpamMonitor mon, SpamSim sim, PetscInt n, const PetscReal b[])
{
  Series  *s = (Series *)mon->ctx;
  PetscInt N, k = 2;

  PetscFunctionBegin;
  (void)sim;
  PetscCheck(n >= 2 && (N = (PetscInt)b[0]) >= 0 && n >= 2 + 8 * N, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The energy monitor's record in the checkpoint is damaged");
  s->n = s->cap = N;
  PetscCall(PetscMalloc1(N + 1, &s->step));
  PetscCall(PetscMalloc1(N + 1, &s->t));
  PetscCall(PetscMalloc1(N + 1, &s->kinetic));
  PetscCall(PetscMalloc1(N + 1, &s->internal));
  PetscCall(PetscMalloc1(N + 1, &s->potential));
  PetscCall(PetscMalloc1(N + 1, &s->total));
  PetscCall(PetscMalloc1(N + 1, &s->pmax));
  PetscCall(PetscMalloc1(N + 1, &s->twin_sep));
  for (PetscInt i = 0; i < N; i++) s->step[i] = (PetscInt)b[k++];
  PetscCall(PetscArraycpy(s->t, b + k, N));
  PetscCall(PetscArraycpy(s->kinetic, b + k + N, N));
  PetscCall(PetscArraycpy(s->internal, b + k + 2 * N, N));
  PetscCall(PetscArraycpy(s->potential, b + k + 3 * N, N));
  PetscCall(PetscArraycpy(s->total, b + k + 4 * N, N));
  PetscCall(PetscArraycpy(s->pmax, b + k + 5 * N, N));
  PetscCall(PetscArraycpy(s->twin_sep, b + k + 6 * N, N));
  k += 7 * N;
  if (b[1] != 0.0) PetscCall(SpamStatsLoad(n - k, b + k, &s->ustats));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddEnergy(SpamSim sim)
{
  Series        *s;
  SpamMonitorOps ops = {EnergyObserve, EnergyFinish, EnergyJSON, EnergyDestroy, EnergySave, EnergyLoad};

  PetscFunctionBegin;
  PetscCall(PetscNew(&s));
  PetscCall(SpamSimMonitorAdd(sim, "energy", &ops, s));
  PetscFunctionReturn(0);
}
