/* The energy monitor: energies and momentum after every step, their series, and the run's conservation and
   internal-energy figures.

   The series is bounded (-spam_energy_series_max, 65536 points, 7 MB): it keeps every stride-th observation, and when
   full it keeps every second point and doubles the stride, so that it stays evenly spaced at 112 B a point (with the running sums). What
   needs every observation is kept online beside it, exactly: the first and the last observation, the largest
   |E - E0| and the largest momentum component (the statistics module keeps its own online blocks). A run shorter
   than the bound keeps every point, and its figures are those of the unbounded series, bit for bit; a longer
   one's means and fitted slopes come from the evenly thinned series. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

typedef struct {
  PetscInt   n, cap;
  PetscReal *t, *kinetic, *internal, *potential, *total, *pmax, *twin_sep;
  PetscInt  *step;
  SpamStats  ustats; /* the internal energy at every step of a fixed-step run, for its mean's error */
  /* the bound and what is kept of every observation */
  PetscInt   max, stride, seen;           /* at most max points, one every stride-th observation; seen so far */
  PetscReal  drift, pmax_all;             /* max |E - E0|, max |momentum component| over every observation */
  PetscReal  last_t, last_total, e_first; /* the last observation's time and E; the first one's E */
  PetscInt   last_step;
  /* the internal energy's linear fit over every observation from any kept point on: running sums of 1, t, u,
     t^2, t u, u^2 (t and u less the first observation's), and pre[6 j + q], the sums before kept point j */
  PetscReal  t_first, u_first, sum[6], *pre;
} Series;

static PetscErrorCode SeriesSum(Series *s, const SpamObservation *o)
{
  PetscReal t = o->t - s->t_first, u = o->en.internal - s->u_first;

  PetscFunctionBegin;
  s->sum[0] += 1.0;
  s->sum[1] += t;
  s->sum[2] += u;
  s->sum[3] += t * t;
  s->sum[4] += t * u;
  s->sum[5] += u * u;
  PetscFunctionReturn(0);
}

/* Keep every second point: the series spans the same time at twice the stride. */
static void SeriesHalve(Series *s)
{
  PetscInt m = (s->n + 1) / 2;
  for (PetscInt j = 0; j < m; j++) {
    for (PetscInt q = 0; q < 6; q++) s->pre[6 * j + q] = s->pre[12 * j + q];
    s->step[j]      = s->step[2 * j];
    s->t[j]         = s->t[2 * j];
    s->kinetic[j]   = s->kinetic[2 * j];
    s->internal[j]  = s->internal[2 * j];
    s->potential[j] = s->potential[2 * j];
    s->total[j]     = s->total[2 * j];
    s->pmax[j]      = s->pmax[2 * j];
    s->twin_sep[j]  = s->twin_sep[2 * j];
  }
  s->n = m;
  s->stride *= 2;
}

static PetscErrorCode SeriesPush(Series *s, const SpamObservation *o)
{
  PetscReal pm = PetscMax(PetscAbsReal(o->en.momentum[0]), PetscMax(PetscAbsReal(o->en.momentum[1]), PetscAbsReal(o->en.momentum[2])));

  PetscFunctionBegin;
  if (!s->seen) {
    s->t_first = o->t;
    s->u_first = o->en.internal;
    PetscCall(PetscArrayzero(s->sum, 6));
    s->e_first  = o->en.total;
    s->drift    = 0.0;
    s->pmax_all = 0.0;
    if (s->stride < 1) s->stride = 1;
  }
  s->drift      = PetscMax(s->drift, PetscAbsReal(o->en.total - s->e_first));
  s->pmax_all   = PetscMax(s->pmax_all, pm);
  s->last_step  = o->step;
  s->last_t     = o->t;
  s->last_total = o->en.total;
  if (s->seen++ % s->stride) { /* between two kept points: in the sums only */
    PetscCall(SeriesSum(s, o));
    PetscFunctionReturn(0);
  }
  while (s->n >= s->max) SeriesHalve(s); /* (more than max only from an older checkpoint) */
  if (s->n == s->cap) {
    s->cap = PetscMin(PetscMax(2 * s->cap, 256), s->max);
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->t));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->kinetic));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->internal));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->potential));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->total));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->pmax));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->twin_sep));
    PetscCall(PetscRealloc(sizeof(PetscInt) * s->cap, &s->step));
    PetscCall(PetscRealloc(sizeof(PetscReal) * 6 * s->cap, &s->pre));
  }
  PetscCall(PetscArraycpy(s->pre + 6 * s->n, s->sum, 6)); /* the sums before this point */
  PetscCall(SeriesSum(s, o));
  s->step[s->n]      = o->step;
  s->t[s->n]         = o->t;
  s->kinetic[s->n]   = o->en.kinetic;
  s->internal[s->n]  = o->en.internal;
  s->potential[s->n] = o->en.potential;
  s->total[s->n]     = o->en.total;
  s->pmax[s->n]      = pm;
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
  PetscCall(PetscFree(s->pre));
  PetscCall(SpamStatsDestroy(&s->ustats));
  PetscCall(PetscFree(mon->ctx));
  PetscFunctionReturn(0);
}

static PetscErrorCode EnergyObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  SpamModel      *model      = SpamSimModel(sim);
  SpamMonitoring *monitoring = SpamSimMonitoring(sim);
  Series         *s          = (Series *)mon->ctx;

  PetscFunctionBegin;
  PetscCall(SpamComputeEnergies(sim, o->u, &o->en));
  if (s->seen) {
    o->energy_initial = s->e_first;
    o->has_initial    = PETSC_TRUE;
  }
  if (!s->max) s->max = PetscMax(monitoring->energy_series_max, 16);
  PetscCall(SeriesPush(s, o));
  if (model->has_fluid) {
    if (!s->ustats && s->n == 1) { /* the first observation: at set-up, or after a new state */
      TSAdapt   adapt;
      PetscBool fixed;
      TS        ts;
      PetscCall(SpamSimGetTS(sim, &ts));
      PetscCall(TSGetAdapt(ts, &adapt));
      PetscCall(PetscObjectTypeCompare((PetscObject)adapt, TSADAPTNONE, &fixed));
      if (fixed) { /* equal intervals: what the statistics module assumes */
        SpamStatsOptions opt;
        PetscReal        dt;
        PetscCall(SpamMonitorStatsOptions(sim, o->t, SPAM_STATS_START_MSER, &opt, &dt)); /* from the data, at or after -spam_average_after */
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
  SpamParticles  *particles  = SpamSimParticles(sim);
  SpamModel      *model      = SpamSimModel(sim);
  SpamMonitoring *monitoring = SpamSimMonitoring(sim);
  Series         *s          = (Series *)mon->ctx;
  PetscReal       e0, drift = 0.0, pmax = 0.0, umean = 0.0, uvar = 0.0, tmean = 0.0, stt = 0.0, stu = 0.0, start = monitoring->average_after;
  PetscInt        n = s->n, k0 = 0, nav;
  SpamStatsResult r;
  PetscBool       have_stats = PETSC_FALSE, too_short_for_mser = PETSC_FALSE;

  PetscFunctionBegin;
  if (!n) PetscFunctionReturn(0);
  e0 = s->e_first;
  if (s->ustats && s->last_t > monitoring->average_after) { /* the start the data choose, and the mean's error */
    PetscInt64 count;
    PetscCall(SpamStatsGetCount(s->ustats, &count));
    if (count > 2) {
      PetscCall(SpamStatsCompute(s->ustats, &r));
      /* too few independent samples for MSER to tell a transient from a slow fluctuation: it would cut the
         fluctuation; then the -spam_average_after window, its error a lower bound */
      if (r.too_short && r.average_from_time > monitoring->average_after) {
        PetscCall(SpamStatsSetStart(s->ustats, SPAM_STATS_START_FIXED, monitoring->average_after));
        PetscCall(SpamStatsCompute(s->ustats, &r));
        too_short_for_mser = PETSC_TRUE;
      }
      start      = r.average_from_time;
      have_stats = PETSC_TRUE;
    }
  }
  /* the stats' start lies on a sample; allow for rounding in its time */
  while (k0 < n - 1 && s->t[k0] < start - 1e-9 * PetscMax(1.0, PetscAbsReal(start))) k0++;
  nav   = n - k0;
  drift = s->drift; /* over every observation, not only the kept ones */
  pmax  = s->pmax_all;
  for (PetscInt k = k0; k < n; k++) {
    umean += s->internal[k] / nav;
    tmean += s->t[k] / nav;
  }
  for (PetscInt k = k0; k < n; k++) {
    uvar += PetscSqr(s->internal[k] - umean) / nav;
    stt += PetscSqr(s->t[k] - tmean);
    stu += (s->t[k] - tmean) * (s->internal[k] - umean);
  }
  PetscCall(SpamSimSetFigure(sim, "steps", (PetscReal)s->last_step));
  PetscCall(SpamSimSetFigure(sim, "time", s->last_t));
  PetscCall(SpamSimSetFigure(sim, "energy_total_initial", e0));
  PetscCall(SpamSimSetFigure(sim, "energy_drift_rel", e0 != 0.0 ? drift / PetscAbsReal(e0) : drift));
  PetscCall(SpamSimSetFigure(sim, "energy_final_rel", e0 != 0.0 ? (s->last_total - e0) / PetscAbsReal(e0) : s->last_total));
  PetscCall(SpamSimSetFigure(sim, "momentum_max", pmax));
  if (particles->nglobal_slots) { /* the global slots' final values */
    PetscReal        g[SPAM_MAX_GLOBAL];
    const PetscReal *u;
    char             name[SPAM_NAME_LEN];
    Vec              X;
    PetscCall(SpamSimGetSolution(sim, &X));
    PetscCall(VecGetArrayRead(X, &u));
    PetscCall(SpamGlobalSlotsShare(sim, u, g));
    PetscCall(VecRestoreArrayRead(X, &u));
    for (PetscInt k = 0; k < particles->nglobal_slots; k++) {
      PetscCall(PetscSNPrintf(name, sizeof(name), "global_%s", particles->global_names[k]));
      PetscCall(SpamSimSetFigure(sim, name, g[k]));
    }
  }
  if (s->stride > 1 && nav > 0) { /* a thinned series: the moments of every observation from kept point k0 on */
    const PetscReal *P = s->pre + 6 * k0;
    PetscReal        m = s->sum[0] - P[0], st = s->sum[1] - P[1], su = s->sum[2] - P[2];
    if (m > 0.0) {
      umean = s->u_first + su / m;
      uvar  = PetscMax(0.0, (s->sum[5] - P[5]) - su * su / m) / m;
      stt   = (s->sum[3] - P[3]) - st * st / m;
      stu   = (s->sum[4] - P[4]) - st * su / m;
    }
  }
  if (model->has_fluid && umean != 0.0) {
    PetscReal slope = stt > 0.0 ? stu / stt : 0.0, tend = s->stride > 1 ? s->last_t : s->t[n - 1];
    PetscCall(SpamSimSetFigure(sim, "internal_energy_mean", umean));
    PetscCall(SpamSimSetFigure(sim, "internal_energy_rms_rel", PetscSqrtReal(uvar) / PetscAbsReal(umean)));
    PetscCall(SpamSimSetFigure(sim, "internal_energy_slope", slope));
    /* the drift a linear fit gives over the whole run, relative to the mean */
    PetscCall(SpamSimSetFigure(sim, "internal_energy_drift_rel", slope * (tend - s->t[k0]) / PetscAbsReal(umean)));
    PetscCall(SpamSimSetFigure(sim, "average_from_time", s->t[k0]));
    PetscCall(SpamSimSetFigure(sim, "internal_energy_average_from_time", s->t[k0]));
    PetscCall(SpamSimSetFigureString(sim, "internal_energy_average_rule", have_stats ? (start > monitoring->average_after ? "mser" : (too_short_for_mser ? "fixed (-spam_average_after: too short a run for MSER)" : "fixed (-spam_average_after)")) : (s->ustats ? "last sample (the run ended before -spam_average_after)" : "fixed (-spam_average_after; adaptive steps: no error bar)")));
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
  for (PetscInt c = 0; c < (SpamSimTwin(sim) ? 6 : 5); c++) {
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

/* The series and the internal energy's statistics, for a checkpoint: n, whether there are statistics (+ 2: the
   bounded series' record is there), the eight series of n, the bounded series' record (SERIES_EXTRA entries: bound,
   stride, observations seen, max |E - E0|, max momentum, last time, last E, first E, last step, first t, first u,
   the six running sums), the 6 n sums before each point, then the
   statistics' record. A record without the bounded series' part (an older checkpoint) is one of stride 1. */
#define SERIES_EXTRA 17
static PetscErrorCode EnergySave(SpamMonitor mon, SpamSim sim, PetscInt *n, PetscReal **buf)
{
  Series    *s  = (Series *)mon->ctx;
  PetscInt   ns = 0, k = 0, N = s->n;
  PetscReal *st = NULL, *b;

  PetscFunctionBegin;
  (void)sim;
  if (s->ustats) PetscCall(SpamStatsSave(s->ustats, &ns, &st));
  PetscCall(PetscMalloc1(2 + 8 * N + SERIES_EXTRA + 6 * N + ns, &b));
  b[k++] = (PetscReal)N;
  b[k++] = (s->ustats ? 1.0 : 0.0) + 2.0; /* + 2: the bounded series' record follows the series */
  for (PetscInt i = 0; i < N; i++) b[k++] = (PetscReal)s->step[i];
  PetscCall(PetscArraycpy(b + k, s->t, N));
  PetscCall(PetscArraycpy(b + k + N, s->kinetic, N));
  PetscCall(PetscArraycpy(b + k + 2 * N, s->internal, N));
  PetscCall(PetscArraycpy(b + k + 3 * N, s->potential, N));
  PetscCall(PetscArraycpy(b + k + 4 * N, s->total, N));
  PetscCall(PetscArraycpy(b + k + 5 * N, s->pmax, N));
  PetscCall(PetscArraycpy(b + k + 6 * N, s->twin_sep, N));
  k += 7 * N;
  b[k++] = (PetscReal)s->max;
  b[k++] = (PetscReal)s->stride;
  b[k++] = (PetscReal)s->seen;
  b[k++] = s->drift;
  b[k++] = s->pmax_all;
  b[k++] = s->last_t;
  b[k++] = s->last_total;
  b[k++] = s->e_first;
  b[k++] = (PetscReal)s->last_step;
  b[k++] = s->t_first;
  b[k++] = s->u_first;
  for (PetscInt q = 0; q < 6; q++) b[k++] = s->sum[q];
  if (N) PetscCall(PetscArraycpy(b + k, s->pre, 6 * N));
  k += 6 * N;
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
  if (b[1] >= 2.0) {
    PetscCheck(n >= k + SERIES_EXTRA, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The energy monitor's record in the checkpoint is damaged");
    s->max        = (PetscInt)b[k++];
    s->stride     = (PetscInt)b[k++];
    s->seen       = (PetscInt)b[k++];
    s->drift      = b[k++];
    s->pmax_all   = b[k++];
    s->last_t     = b[k++];
    s->last_total = b[k++];
    s->e_first    = b[k++];
    s->last_step  = (PetscInt)b[k++];
    s->t_first    = b[k++];
    s->u_first    = b[k++];
    for (PetscInt q = 0; q < 6; q++) s->sum[q] = b[k++];
    PetscCheck(n >= k + 6 * N, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The energy monitor's record in the checkpoint is damaged");
    PetscCall(PetscMalloc1(6 * N + 6, &s->pre));
    PetscCall(PetscArraycpy(s->pre, b + k, 6 * N));
    k += 6 * N;
  } else if (N) { /* every observation is in the series */
    s->stride  = 1;
    s->seen    = N;
    s->e_first = s->total[0];
    s->drift = s->pmax_all = 0.0;
    for (PetscInt i = 0; i < N; i++) {
      s->drift    = PetscMax(s->drift, PetscAbsReal(s->total[i] - s->e_first));
      s->pmax_all = PetscMax(s->pmax_all, s->pmax[i]);
    }
    s->last_t     = s->t[N - 1];
    s->last_total = s->total[N - 1];
    s->last_step  = s->step[N - 1];
    s->t_first    = s->t[0];
    s->u_first    = s->internal[0];
    PetscCall(PetscArrayzero(s->sum, 6));
    PetscCall(PetscMalloc1(6 * N + 6, &s->pre));
    for (PetscInt i = 0; i < N; i++) {
      SpamObservation o;
      PetscCall(PetscArraycpy(s->pre + 6 * i, s->sum, 6));
      o.t           = s->t[i];
      o.en.internal = s->internal[i];
      PetscCall(SeriesSum(s, &o));
    }
  }
  if (b[1] == 1.0 || b[1] == 3.0) PetscCall(SpamStatsLoad(n - k, b + k, &s->ustats));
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
