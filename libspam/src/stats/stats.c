/* SpamStats storage: creation, the online blocking of pushed samples in bounded memory, and destruction. */
#include <petscviewer.h>
#include <spam/impl/statsimpl.h>

/* The defaults, in one place. */
PetscErrorCode SpamStatsOptionsDefault(SpamStatsOptions *opt)
{
  PetscFunctionBegin;
  opt->t0         = 0.0;
  opt->t_min      = 0.0;
  opt->start      = SPAM_STATS_START_MSER;
  opt->mser_batch = 5;
  opt->window_S   = 1.5;
  opt->points     = 4096;
  opt->levels     = 32;
  PetscFunctionReturn(0);
}

/* A series sampled every dt from opt->t0 on; opt NULL takes the defaults. */
PetscErrorCode SpamStatsCreate(PetscReal dt, const SpamStatsOptions *opt, SpamStats *stats)
{
  SpamStats s;

  PetscFunctionBegin;
  PetscCheck(dt > 0.0 && !PetscIsInfOrNanReal(dt), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The sampling interval of a time series must be positive and finite, got %g", (double)dt);
  PetscCall(PetscNew(&s));
  s->dt = dt;
  if (opt) s->opt = *opt;
  else PetscCall(SpamStatsOptionsDefault(&s->opt));
  PetscCheck(s->opt.points >= 16 && s->opt.points % 2 == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The decimated series needs an even capacity of at least 16 points, got %" PetscInt_FMT, s->opt.points);
  PetscCheck(s->opt.levels >= 1 && s->opt.levels <= 56, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The number of block levels must lie in [1, 56], got %" PetscInt_FMT, s->opt.levels);
  PetscCheck(s->opt.mser_batch >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The MSER batch must hold at least one point, got %" PetscInt_FMT, s->opt.mser_batch);
  PetscCheck(s->opt.window_S > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Wolff's window factor S must be positive, got %g", (double)s->opt.window_S);
  PetscCheck(!PetscIsInfOrNanReal(s->opt.t0) && !PetscIsInfOrNanReal(s->opt.t_min), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The series' first time and averaging bound t_min (-spam_average_after) must be finite");
  PetscCall(PetscCalloc1(s->opt.points, &s->point));
  PetscCall(PetscCalloc1(s->opt.levels + 1, &s->acc));
  PetscCall(PetscCalloc1(s->opt.levels, &s->sq_open));
  s->start  = -1;
  s->window = 0;
  *stats    = s;
  PetscFunctionReturn(0);
}

/* The decimated series is full: merge neighbours, so that a point holds twice the samples. The squares of the
   old points' means become the new level res - 1 of the finer-level sums. */
static PetscErrorCode SpamStatsHalve(SpamStats s)
{
  PetscInt   R = s->res, half = s->npoints / 2;
  PetscReal *sq;

  PetscFunctionBegin;
  PetscCheck(R + 1 <= s->opt.levels, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The series outgrew %" PetscInt_FMT " points of 2^%" PetscInt_FMT " samples: create it with more levels", s->opt.points, s->opt.levels);
  PetscCall(PetscMalloc1((size_t)s->opt.points * (R + 1), &sq));
  for (PetscInt i = 0; i < half; i++) {
    PetscReal a = s->point[2 * i] - s->shift, b = s->point[2 * i + 1] - s->shift;

    for (PetscInt k = 0; k < R; k++) sq[i * (R + 1) + k] = s->sq[2 * i * R + k] + s->sq[(2 * i + 1) * R + k];
    sq[i * (R + 1) + R] = a * a + b * b;
    s->point[i]         = 0.5 * (s->point[2 * i] + s->point[2 * i + 1]);
  }
  PetscCall(PetscFree(s->sq));
  s->sq      = sq;
  s->res     = R + 1;
  s->npoints = half;
  PetscFunctionReturn(0);
}

/* One sample: closes the blocks it completes, level by level, like a binary counter (amortized two steps). */
PetscErrorCode SpamStatsPush(SpamStats s, PetscReal x)
{
  PetscInt  R = s->res, k;
  PetscReal y;

  PetscFunctionBegin;
  if (s->n == 0) s->shift = x;
  y = x - s->shift;
  s->n++;
  s->sum += y;
  s->open++;
  s->acc[0] = y;
  for (k = 0; k < R && s->open % ((PetscInt64)1 << k) == 0; k++) {
    PetscReal m = s->acc[k] / (PetscReal)((PetscInt64)1 << k);

    s->sq_open[k] += m * m;
    s->acc[k + 1] += s->acc[k];
    s->acc[k] = 0.0;
  }
  if (s->open == ((PetscInt64)1 << R)) {
    s->point[s->npoints] = s->shift + s->acc[R] / (PetscReal)((PetscInt64)1 << R);
    for (k = 0; k < R; k++) {
      s->sq[s->npoints * R + k] = s->sq_open[k];
      s->sq_open[k]             = 0.0;
    }
    s->acc[R] = 0.0;
    s->open   = 0;
    s->npoints++;
    if (s->npoints == s->opt.points) PetscCall(SpamStatsHalve(s));
  }
  PetscFunctionReturn(0);
}

/* What the object holds on the heap and in itself: at most points x (levels + 1) reals and a few more,
   whatever the number of samples. */
PetscErrorCode SpamStatsGetBytes(SpamStats s, size_t *bytes)
{
  PetscFunctionBegin;
  *bytes = sizeof(*s) + sizeof(PetscReal) * ((size_t)s->opt.points * (1 + (s->sq ? s->res : 0)) + 2 * (size_t)s->opt.levels + 1);
  PetscFunctionReturn(0);
}

PetscErrorCode SpamStatsGetCount(SpamStats s, PetscInt64 *n)
{
  PetscFunctionBegin;
  *n = s->n;
  PetscFunctionReturn(0);
}

/* The decimated series for pictures: n points, the first at the mean time t_first of its samples, spaced by
   spacing. The array is borrowed: restore it before the next push. */
PetscErrorCode SpamStatsGetSeries(SpamStats s, PetscInt *n, PetscReal *t_first, PetscReal *spacing, const PetscReal *x[])
{
  PetscReal m = (PetscReal)((PetscInt64)1 << s->res);

  PetscFunctionBegin;
  if (n) *n = s->npoints;
  if (t_first) *t_first = s->opt.t0 + 0.5 * (m - 1.0) * s->dt;
  if (spacing) *spacing = m * s->dt;
  *x = s->point;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamStatsRestoreSeries(SpamStats s, PetscInt *n, PetscReal *t_first, PetscReal *spacing, const PetscReal *x[])
{
  PetscFunctionBegin;
  (void)s;
  (void)n;
  (void)t_first;
  (void)spacing;
  *x = NULL;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamStatsView(SpamStats s, PetscViewer viewer)
{
  size_t bytes;

  PetscFunctionBegin;
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PETSC_COMM_SELF, &viewer));
  PetscCall(SpamStatsGetBytes(s, &bytes));
  PetscCall(PetscViewerASCIIPrintf(viewer, "time series: %" PetscInt64_FMT " samples every %g from t = %g; start rule %s (t_min %g, MSER batch %" PetscInt_FMT "), Wolff window S = %g; %" PetscInt_FMT " of %" PetscInt_FMT " decimated points of 2^%" PetscInt_FMT " samples, %" PetscInt64_FMT " bytes\n", s->n,
                                   (double)s->dt, (double)s->opt.t0, s->opt.start == SPAM_STATS_START_MSER ? "mser" : "fixed", (double)s->opt.t_min, s->opt.mser_batch, (double)s->opt.window_S, s->npoints, s->opt.points, s->res, (PetscInt64)bytes));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamStatsDestroy(SpamStats *stats)
{
  PetscFunctionBegin;
  if (!stats || !*stats) PetscFunctionReturn(0);
  PetscCall(PetscFree((*stats)->point));
  PetscCall(PetscFree((*stats)->sq));
  PetscCall(PetscFree((*stats)->acc));
  PetscCall(PetscFree((*stats)->sq_open));
  PetscCall(PetscFree(*stats));
  PetscFunctionReturn(0);
}

/* Changes how the next SpamStatsCompute() chooses its start: rule, at or after t_min (several series averaged
   from one start, chosen by MSER on one of them). */
PetscErrorCode SpamStatsSetStart(SpamStats s, SpamStatsStartRule rule, PetscReal t_min)
{
  PetscFunctionBegin;
  s->opt.start = rule;
  s->opt.t_min = t_min;
  PetscFunctionReturn(0);
}

/* The record of SpamStatsSave(): a header of these, then point[points], sq[points x res], acc[levels + 1],
   sq_open[levels]. */
enum {
  STATS_DT = 0,
  STATS_T0,
  STATS_TMIN,
  STATS_RULE,
  STATS_BATCH,
  STATS_S,
  STATS_POINTS,
  STATS_LEVELS,
  STATS_N,
  STATS_SHIFT,
  STATS_SUM,
  STATS_RES,
  STATS_NPOINTS,
  STATS_OPEN,
  STATS_START,
  STATS_WINDOW,
  STATS_NHEAD
};

/* Everything the object holds, as *n reals in a new array *buf (free it with PetscFree()), for a checkpoint:
   SpamStatsLoad() makes the same object again, so that it continues as if never stopped. Counts are stored as
   reals, exactly up to 2^53. */
PetscErrorCode SpamStatsSave(SpamStats s, PetscInt *n, PetscReal **buf)
{
  PetscInt   P = s->opt.points, L = s->opt.levels, R = s->sq ? s->res : 0, m = STATS_NHEAD + P + P * R + 2 * L + 1;
  PetscReal *b;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(m, &b));
  b[STATS_DT]      = s->dt;
  b[STATS_T0]      = s->opt.t0;
  b[STATS_TMIN]    = s->opt.t_min;
  b[STATS_RULE]    = (PetscReal)s->opt.start;
  b[STATS_BATCH]   = (PetscReal)s->opt.mser_batch;
  b[STATS_S]       = s->opt.window_S;
  b[STATS_POINTS]  = (PetscReal)P;
  b[STATS_LEVELS]  = (PetscReal)L;
  b[STATS_N]       = (PetscReal)s->n;
  b[STATS_SHIFT]   = s->shift;
  b[STATS_SUM]     = s->sum;
  b[STATS_RES]     = (PetscReal)s->res;
  b[STATS_NPOINTS] = (PetscReal)s->npoints;
  b[STATS_OPEN]    = (PetscReal)s->open;
  b[STATS_START]   = (PetscReal)s->start;
  b[STATS_WINDOW]  = (PetscReal)s->window;
  PetscCall(PetscArraycpy(b + STATS_NHEAD, s->point, P));
  if (R) PetscCall(PetscArraycpy(b + STATS_NHEAD + P, s->sq, P * R));
  PetscCall(PetscArraycpy(b + STATS_NHEAD + P + P * R, s->acc, L + 1));
  PetscCall(PetscArraycpy(b + STATS_NHEAD + P + P * R + L + 1, s->sq_open, L));
  *n   = m;
  *buf = b;
  PetscFunctionReturn(0);
}

/* A new object from n reals of SpamStatsSave(); an error if they are not such a record. */
PetscErrorCode SpamStatsLoad(PetscInt n, const PetscReal buf[], SpamStats *stats)
{
  SpamStatsOptions opt;
  SpamStats        s;
  PetscInt         P, L, R;

  PetscFunctionBegin;
  PetscCheck(n >= STATS_NHEAD, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "A time series' record holds at least %d reals, got %" PetscInt_FMT, STATS_NHEAD, n);
  P = (PetscInt)buf[STATS_POINTS];
  L = (PetscInt)buf[STATS_LEVELS];
  R = (PetscInt)buf[STATS_RES];
  PetscCheck(P >= 16 && L >= 1 && L <= 56 && R >= 0 && R <= L && n == STATS_NHEAD + P + P * R + 2 * L + 1, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "Not a time series' record: %" PetscInt_FMT " reals for %" PetscInt_FMT " points, %" PetscInt_FMT " levels, resolution %" PetscInt_FMT, n, P, L, R);
  PetscCall(SpamStatsOptionsDefault(&opt));
  opt.t0         = buf[STATS_T0];
  opt.t_min      = buf[STATS_TMIN];
  opt.start      = (SpamStatsStartRule)(PetscInt)buf[STATS_RULE];
  opt.mser_batch = (PetscInt)buf[STATS_BATCH];
  opt.window_S   = buf[STATS_S];
  opt.points     = P;
  opt.levels     = L;
  PetscCall(SpamStatsCreate(buf[STATS_DT], &opt, &s));
  s->n       = (PetscInt64)buf[STATS_N];
  s->shift   = buf[STATS_SHIFT];
  s->sum     = buf[STATS_SUM];
  s->res     = R;
  s->npoints = (PetscInt)buf[STATS_NPOINTS];
  s->open    = (PetscInt64)buf[STATS_OPEN];
  s->start   = (PetscInt)buf[STATS_START];
  s->window  = (PetscInt)buf[STATS_WINDOW];
  PetscCall(PetscArraycpy(s->point, buf + STATS_NHEAD, P));
  if (R) {
    PetscCall(PetscMalloc1((size_t)P * R, &s->sq));
    PetscCall(PetscArraycpy(s->sq, buf + STATS_NHEAD + P, P * R));
  }
  PetscCall(PetscArraycpy(s->acc, buf + STATS_NHEAD + P + P * R, L + 1));
  PetscCall(PetscArraycpy(s->sq_open, buf + STATS_NHEAD + P + P * R + L + 1, L));
  *stats = s;
  PetscFunctionReturn(0);
}
