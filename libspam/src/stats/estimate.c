/* SpamStats estimates: the averaging start (MSER), the mean with its error from Wolff's automatic window,
   the blocking curve, and the errors of ratios.

   Why Wolff's window on the decimated series rather than a plateau of the blocking curve: the decimated points
   are block means, and for any stationary series the variance of their mean is exactly
   (Gamma(0) + 2 sum_t Gamma(t)) / N in their own autocovariance Gamma, whatever the block size. Once the blocks
   are much longer than tau the sum stops after a lag or two (plain blocking, with ~N = 2000-4000 blocks); while
   they are shorter, the window extends it to the lags that matter. Its truncation error falls like
   exp(-W / tau) where the blocking curve's bias falls only like tau / B, so a plateau rule needs blocks of ~50 tau
   and few of them (on AR(1) with tau = 9.5 samples and 65,536 samples, the first level agreeing with the next two
   is B ~ 64-128, still 10-15% low in err^2). The blocking curve stays available (SpamStatsGetBlocking) to
   look at. */
#include <spam/impl/statsimpl.h>

/* Count, sum and sum of squares of the level-k block means (less the shift) from decimated point d on. Levels
   below the decimation come from the stored squares and the open point's closed blocks; the others are
   sums of consecutive points, the unfinished last block left out. */
static void LevelSums(SpamStats s, PetscInt d, PetscInt k, PetscInt64 *N, PetscReal *S1, PetscReal *S2)
{
  PetscInt R = s->res, np = s->npoints;

  *S1 = *S2 = 0.0;
  if (k < R) {
    PetscInt64 B = (PetscInt64)1 << k, per = (PetscInt64)1 << (R - k);
    PetscReal  tail = 0.0;

    for (PetscInt j = k + 1; j <= R; j++) tail += s->acc[j]; /* samples of the open point in closed level-k blocks */
    for (PetscInt i = d; i < np; i++) {
      *S1 += (s->point[i] - s->shift) * (PetscReal)per;
      *S2 += s->sq[i * R + k];
    }
    *S1 += tail / (PetscReal)B;
    *S2 += s->sq_open[k];
    *N = (np - d) * per + s->open / B;
  } else {
    PetscInt g = (PetscInt)1 << (k - R), nb = (np - d) / g;

    for (PetscInt b = 0; b < nb; b++) {
      PetscReal m = 0.0;

      for (PetscInt j = 0; j < g; j++) m += s->point[d + b * g + j] - s->shift;
      m /= g;
      *S1 += m;
      *S2 += m * m;
    }
    *N = nb;
  }
}

/* MSER (White 1997) on batches of the decimated points from d_min on: the start c minimising
   sum_{i >= c} (z_i - mean_c)^2 / (nb - c)^2, i.e. the variance of the remaining mean over their number,
   searched over the first half. Batches of 5 points (MSER-5, White, Cobb and Spratt 2000) smooth the
   statistic, whose minimum on single points falls too early (where the transient is ~1 sd of one point). */
static PetscErrorCode MSER(SpamStats s, PetscInt d_min, PetscInt *d)
{
  PetscInt   b = s->opt.mser_batch, nb = (s->npoints - d_min) / b, best = 0;
  PetscReal *z, S = 0.0, Q = 0.0, min = PETSC_MAX_REAL;

  PetscFunctionBegin;
  *d = d_min;
  if (nb < 4) PetscFunctionReturn(0); /* nothing to choose from */
  PetscCall(PetscMalloc1(nb, &z));
  for (PetscInt i = 0; i < nb; i++) {
    z[i] = 0.0;
    for (PetscInt j = 0; j < b; j++) z[i] += s->point[d_min + i * b + j] - s->shift;
    z[i] /= b;
  }
  /* suffix sums, from the end back to the first half's limit */
  for (PetscInt c = nb - 1; c >= 0; c--) {
    PetscReal m = nb - c, sse;

    S += z[c];
    Q += z[c] * z[c];
    if (c >= (nb + 1) / 2) continue;
    sse = PetscMax(Q - S * S / m, 0.0);
    if (sse / (m * m) <= min) { /* ties to the earliest start */
      min  = sse / (m * m);
      best = c;
    }
  }
  PetscCall(PetscFree(z));
  *d = d_min + best * b;
  PetscFunctionReturn(0);
}

/* Autocovariance of x[0..N) at lag t, about the given mean, normalised by N - t as Wolff does. */
static PetscReal Autocovariance(const PetscReal x[], PetscInt N, PetscReal mx, const PetscReal y[], PetscReal my, PetscInt t)
{
  PetscReal g = 0.0;

  for (PetscInt i = 0; i + t < N; i++) g += (x[i] - mx) * (y[i + t] - my);
  return g / (N - t);
}

PetscErrorCode SpamStatsCompute(SpamStats s, SpamStatsResult *r)
{
  PetscInt         R = s->res, np = s->npoints, d_min, d, N, W = 0, Wmax;
  PetscReal        m = (PetscReal)((PetscInt64)1 << R), x, head = 0.0, S1, S2, mean = 0.0, G0 = 0.0, sumG, CF, err2;
  PetscInt64       n0;
  PetscBool        found = PETSC_FALSE;
  const PetscReal *a;

  PetscFunctionBegin;
  PetscCheck(s->n > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "A time series needs samples before its average: push some first");
  PetscCall(PetscMemzero(r, sizeof(*r)));
  /* the first decimated point starting at or after t_min */
  x     = (s->opt.t_min - s->opt.t0) / (m * s->dt);
  d_min = x > 0.0 ? (PetscInt)PetscCeilReal(x - 1e-9) : 0;
  PetscCheck(d_min < np, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The averaging bound t_min = %g (-spam_average_after) leaves no samples: the series ends at t = %g", (double)s->opt.t_min, (double)(s->opt.t0 + (s->n - 1) * s->dt));
  if (s->opt.start == SPAM_STATS_START_MSER) PetscCall(MSER(s, d_min, &d));
  else d = d_min;
  r->rule = s->opt.start == SPAM_STATS_START_MSER ? "mser" : "fixed";

  /* the mean of every sample from point d on, the open point's included */
  for (PetscInt i = 0; i < d; i++) head += (s->point[i] - s->shift) * m;
  r->start             = (PetscInt64)d << R;
  r->n                 = s->n - r->start;
  r->average_from_time = s->opt.t0 + (PetscReal)r->start * s->dt;
  r->mean              = s->shift + (s->sum - head) / (PetscReal)r->n;
  r->spacing           = m * s->dt;
  LevelSums(s, d, 0, &n0, &S1, &S2);
  r->var = n0 > 1 ? PetscMax(S2 - S1 * S1 / (PetscReal)n0, 0.0) / (PetscReal)(n0 - 1) : 0.0;

  /* Wolff (2004): sum the points' autocovariance up to the first window W where the estimated truncation
     error exp(-W / tau_W) falls below the statistical one, tau_W / sqrt(W N) */
  a = s->point + d;
  N = np - d;
  for (PetscInt i = 0; i < N; i++) mean += a[i];
  mean /= N;
  if (N > 1) G0 = Autocovariance(a, N, mean, a, mean, 0);
  s->start = d;
  if (N < 2 || G0 <= 0.0) { /* one point, or a constant series: no fluctuation seen */
    r->err         = 0.0;
    r->tau         = 0.5 * s->dt;
    r->n_effective = (PetscReal)r->n;
    r->too_short   = (PetscBool)(N < 2);
    s->window      = 0;
    PetscFunctionReturn(0);
  }
  sumG = G0;
  Wmax = PetscMax(1, N / 4);
  for (W = 1; W <= Wmax; W++) {
    PetscReal tint, tauW, g;

    sumG += 2.0 * Autocovariance(a, N, mean, a, mean, W);
    tint = sumG / (2.0 * G0);
    tauW = tint <= 0.5 ? PETSC_SMALL : s->opt.window_S / PetscLogReal((2.0 * tint + 1.0) / (2.0 * tint - 1.0));
    g    = PetscExpReal(-W / tauW) - tauW / PetscSqrtReal((PetscReal)W * N);
    if (g < 0.0) {
      found = PETSC_TRUE;
      break;
    }
  }
  W  = PetscMin(W, Wmax);
  CF = sumG * (1.0 + (2.0 * W + 1.0) / N); /* Wolff's correction for the mean's bias of Gamma */
  if (CF <= 0.0) {
    /* the windowed sum came out non-positive (a short, anticorrelated series): no estimate, but no zero error
       either; the decimated points' own variance stands in, and the result is marked too short */
    CF    = G0;
    found = PETSC_FALSE;
  }
  err2      = CF / N;
  s->window = W;
  r->window = W;
  r->err    = PetscSqrtReal(err2);
  if (r->var > 0.0 && err2 > 0.0) {
    r->tau         = 0.5 * err2 * (PetscReal)r->n / r->var * s->dt;
    r->n_effective = r->var / err2;
  } else {
    r->tau         = 0.5 * s->dt;
    r->n_effective = (PetscReal)r->n;
  }
  /* fewer than 50 independent points: the ACF's own bias (the mean subtracted) cuts the sum short */
  r->too_short = (PetscBool)(!found || N * G0 < 50.0 * CF);
  PetscFunctionReturn(0);
}

/* The blocking curve (Flyvbjerg and Petersen) from the last Compute's start: for levels k = 0, 1, ... with at
   least two blocks of 2^k samples, their number, the standard error of the mean they give,
   sqrt(var_k / N_k), and its own uncertainty err_k / sqrt(2 (N_k - 1)). At most max levels. */
PetscErrorCode SpamStatsGetBlocking(SpamStats s, PetscInt max, PetscInt *nlevels, PetscInt64 nblocks[], PetscReal err[], PetscReal unc[])
{
  PetscInt k;

  PetscFunctionBegin;
  PetscCheck(s->start >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "The blocking curve starts where SpamStatsCompute() chose: call it first");
  for (k = 0; k < max; k++) {
    PetscInt64 N;
    PetscReal  S1, S2, var;

    LevelSums(s, s->start, k, &N, &S1, &S2);
    if (N < 2) break;
    var        = PetscMax(S2 - S1 * S1 / (PetscReal)N, 0.0) / (PetscReal)(N - 1);
    nblocks[k] = N;
    err[k]     = PetscSqrtReal(var / (PetscReal)N);
    unc[k]     = err[k] / PetscSqrtReal(2.0 * (PetscReal)(N - 1));
  }
  *nlevels = k;
  PetscFunctionReturn(0);
}

/* Covariance of the means of two series pushed in step (a flux and the work it is divided by): their decimated
   points' cross-covariance summed over lags |t| <= W, from the later of the two starts with the wider of the two
   windows, both from the last Compute of each. */
PetscErrorCode SpamStatsCovariance(SpamStats a, SpamStats b, PetscReal *cov)
{
  PetscInt  d = PetscMax(a->start, b->start), W = PetscMax(a->window, b->window), N;
  PetscReal ma = 0.0, mb = 0.0, sum;

  PetscFunctionBegin;
  PetscCheck(a->start >= 0 && b->start >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "The covariance of two means uses their windows: call SpamStatsCompute() on both first");
  PetscCheck(a->n == b->n && a->res == b->res && a->opt.points == b->opt.points, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "A covariance needs two series pushed in step with the same capacity: %" PetscInt64_FMT " and %" PetscInt64_FMT " samples", a->n, b->n);
  N = a->npoints - d;
  if (N < 2) {
    *cov = 0.0;
    PetscFunctionReturn(0);
  }
  W = PetscMin(W, N - 1);
  for (PetscInt i = 0; i < N; i++) {
    ma += a->point[d + i];
    mb += b->point[d + i];
  }
  ma /= N;
  mb /= N;
  sum = Autocovariance(a->point + d, N, ma, b->point + d, mb, 0);
  for (PetscInt t = 1; t <= W; t++) sum += Autocovariance(a->point + d, N, ma, b->point + d, mb, t) + Autocovariance(b->point + d, N, mb, a->point + d, ma, t);
  *cov = sum * (1.0 + (2.0 * W + 1.0) / N) / N;
  PetscFunctionReturn(0);
}

/* The ratio q = a / b of two means and its standard error to first order in the errors:
     err_q^2 = (err_a^2 - 2 q cov + q^2 err_b^2) / b^2 = q^2 (err_a^2 / a^2 + err_b^2 / b^2 - 2 cov / (a b)),
   cov being the covariance of the two means (0 for independent series, else SpamStatsCovariance()). Valid while
   err_b << |b|; the bias of the ratio, q err_b^2 / b^2, is of second order and left out. */
PetscErrorCode SpamStatsRatio(const SpamStatsResult *a, const SpamStatsResult *b, PetscReal cov, PetscReal *ratio, PetscReal *err)
{
  PetscReal q, v;

  PetscFunctionBegin;
  PetscCheck(b->mean != 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "A ratio of means needs a non-zero denominator");
  q = a->mean / b->mean;
  v = (a->err * a->err - 2.0 * q * cov + q * q * b->err * b->err) / (b->mean * b->mean);
  if (ratio) *ratio = q;
  if (err) *err = PetscSqrtReal(PetscMax(v, 0.0));
  PetscFunctionReturn(0);
}
