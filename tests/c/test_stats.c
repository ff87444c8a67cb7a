/* Time-series statistics on synthetic series with known answers (fixed seeds, splitmix64 and Box-Muller):
     - AR(1) x' = phi x + sqrt(1 - phi^2) xi, phi = 0.9, whose tau = (1 + phi) / (1 - phi) / 2 = 9.5 samples
       (tau = 1/2 + sum_k rho_k): over 200 runs of 65,536 samples the mean estimated tau within 20% and the
       one-sigma bar covering the true mean 0 in 55-80% of the runs; white noise (tau = 0.5) likewise; one run
       of 2^20 samples within 20% on its own;
     - AR(1) of 20,000 samples plus 10 sigma exp(-n / 200): MSER starts within [2, 8] decay times and the mean
       lies within 3 err of 0;
     - 10^7 samples: the bytes held stay below points x (levels + 1) reals, and the mean equals a plain running
       sum's to 1e-12;
     - the ratio of two independent means and of two correlated ones (with their covariance): the propagated
       error against the spread of 200 runs within 20%.
   Prints the figures it checks. */
#include <stdint.h>
#include <spam/impl/statsimpl.h>

static const char help[] = "Time-series statistics unit test.\n";

typedef struct {
  uint64_t  state; /* unsigned: splitmix64 relies on wrap-around */
  PetscBool have;
  PetscReal spare;
} Rng;

static PetscReal Uniform(Rng *g)
{
  uint64_t z = (g->state += 0x9E3779B97F4A7C15ULL);

  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return ((z >> 11) + 0.5) * 0x1.0p-53; /* in (0, 1) */
}

static PetscReal Normal(Rng *g)
{
  PetscReal r, a;

  if (g->have) {
    g->have = PETSC_FALSE;
    return g->spare;
  }
  r        = PetscSqrtReal(-2.0 * PetscLogReal(Uniform(g)));
  a        = 2.0 * PETSC_PI * Uniform(g);
  g->spare = r * PetscSinReal(a);
  g->have  = PETSC_TRUE;
  return r * PetscCosReal(a);
}

/* One AR(1) run of unit variance, started in its stationary state, plus offset + amp exp(-n / decay). */
static PetscErrorCode RunAR1(uint64_t seed, PetscReal phi, PetscInt64 n, PetscReal offset, PetscReal amp, PetscReal decay, const SpamStatsOptions *opt, SpamStatsResult *r, SpamStats *keep)
{
  Rng       g = {seed, PETSC_FALSE, 0.0};
  SpamStats s;
  PetscReal x = Normal(&g), c = PetscSqrtReal(1.0 - phi * phi);

  PetscFunctionBeginUser;
  PetscCall(SpamStatsCreate(1.0, opt, &s));
  for (PetscInt64 k = 0; k < n; k++) {
    PetscCall(SpamStatsPush(s, offset + x + (amp != 0.0 ? amp * PetscExpReal(-(PetscReal)k / decay) : 0.0)));
    x = phi * x + c * Normal(&g);
  }
  PetscCall(SpamStatsCompute(s, r));
  if (keep) *keep = s;
  else PetscCall(SpamStatsDestroy(&s));
  PetscFunctionReturn(0);
}

/* 200 runs: the mean tau within 20% of the truth and the coverage of the true mean in [55%, 80%]. */
static PetscErrorCode TestCoverage(PetscReal phi, PetscInt64 n)
{
  const PetscInt runs  = 200;
  PetscReal      exact = 0.5 * (1.0 + phi) / (1.0 - phi), tsum = 0.0, tmin = PETSC_MAX_REAL, tmax = 0.0, cover, start = 0.0;
  PetscInt       hits = 0, shorts = 0;

  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < runs; k++) {
    SpamStatsResult r;

    PetscCall(RunAR1(1000 + 7919 * k, phi, n, 0.0, 0.0, 1.0, NULL, &r, NULL));
    tsum += r.tau;
    tmin = PetscMin(tmin, r.tau);
    tmax = PetscMax(tmax, r.tau);
    start += r.average_from_time;
    if (PetscAbsReal(r.mean) <= r.err) hits++;
    if (r.too_short) shorts++;
  }
  cover = (PetscReal)hits / runs;
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "AR(1) phi = %g, 200 runs of %" PetscInt64_FMT ": tau mean %.4f (exact %.4f, range %.3f-%.3f), coverage %.3f, mean start %.0f, too short %" PetscInt_FMT "\n", (double)phi, n, (double)(tsum / runs), (double)exact, (double)tmin, (double)tmax, (double)cover, (double)(start / runs), shorts));
  PetscCheck(PetscAbsReal(tsum / runs - exact) <= 0.2 * exact, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "AR(1) phi = %g: mean tau %g, exact %g (tolerance 20%%)", (double)phi, (double)(tsum / runs), (double)exact);
  PetscCheck(cover >= 0.55 && cover <= 0.80, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "AR(1) phi = %g: one-sigma coverage %g outside [0.55, 0.80]", (double)phi, (double)cover);
  PetscCheck(shorts == 0, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "AR(1) phi = %g: %" PetscInt_FMT " runs of %" PetscInt64_FMT " samples flagged too short", (double)phi, shorts, n);
  PetscFunctionReturn(0);
}

/* The bounded storage loses nothing: with a capacity of 16 points (res ~ 10 after 12,345 samples), every level
   of the blocking curve equals the one formed from the raw series, and so does the variance behind tau. */
static PetscErrorCode TestExact(void)
{
  const PetscInt64 n = 12345;
  SpamStatsOptions opt;
  SpamStatsResult  r;
  SpamStats        s;
  Rng              g = {99, PETSC_FALSE, 0.0};
  PetscReal       *raw, err[64], unc[64], worst = 0.0;
  PetscInt64       nb[64];
  PetscInt         nl;

  PetscFunctionBeginUser;
  PetscCall(SpamStatsOptionsDefault(&opt));
  opt.points = 16;
  opt.start  = SPAM_STATS_START_FIXED;
  PetscCall(SpamStatsCreate(1.0, &opt, &s));
  PetscCall(PetscMalloc1(n, &raw));
  for (PetscInt64 i = 0; i < n; i++) {
    raw[i] = 5.0 + (i ? 0.7 * raw[i - 1] - 3.5 : 0.0) + Normal(&g); /* AR(1), phi = 0.7, about 5: far from the shift */
    PetscCall(SpamStatsPush(s, raw[i]));
  }
  PetscCall(SpamStatsCompute(s, &r));
  PetscCall(SpamStatsGetBlocking(s, 64, &nl, nb, err, unc));
  for (PetscInt k = 0; k < nl; k++) {
    PetscInt64 B = (PetscInt64)1 << k, N = n / B;
    PetscReal  S1 = 0.0, S2 = 0.0, e;

    for (PetscInt64 b = 0; b < N; b++) {
      PetscReal m = 0.0;

      for (PetscInt64 i = b * B; i < (b + 1) * B; i++) m += raw[i];
      m /= B;
      S1 += m;
      S2 += m * m;
    }
    e = PetscSqrtReal((S2 - S1 * S1 / N) / (N - 1) / N);
    PetscCheck(nb[k] == N, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "level %" PetscInt_FMT ": %" PetscInt64_FMT " blocks, the raw series has %" PetscInt64_FMT, k, nb[k], N);
    worst = PetscMax(worst, PetscAbsReal(err[k] / e - 1.0));
  }
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "exactness: %" PetscInt_FMT " levels from 16 points of 2^%d samples, worst relative difference from the raw series %.1e\n", nl, (int)PetscLog2Real(r.spacing), (double)worst));
  PetscCheck(nl >= 12 && worst <= 1e-10, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "blocking curve from bounded storage differs from the raw series' by %g (%" PetscInt_FMT " levels)", (double)worst, nl);
  PetscCall(PetscFree(raw));
  PetscCall(SpamStatsDestroy(&s));
  PetscFunctionReturn(0);
}

/* A run far too short for its correlations (tau = 99.5 samples, 1000 samples) is flagged; a long one is not. */
static PetscErrorCode TestShort(void)
{
  SpamStatsResult r;

  PetscFunctionBeginUser;
  PetscCall(RunAR1(3, 0.99, 1000, 0.0, 0.0, 1.0, NULL, &r, NULL));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "short run (tau 99.5, 1000 samples): too short %d, tau %.2f, err %.3f, n_effective %.1f\n", (int)r.too_short, (double)r.tau, (double)r.err, (double)r.n_effective));
  PetscCheck(r.too_short, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "1000 samples with tau = 99.5 not flagged too short (n_effective %g)", (double)r.n_effective);
  PetscFunctionReturn(0);
}

/* One long run: tau within 20% on its own; prints the blocking curve next to Wolff's answer. */
static PetscErrorCode TestLong(void)
{
  SpamStatsResult r;
  SpamStats       s;
  PetscInt        nl;
  PetscInt64      nb[64];
  PetscReal       err[64], unc[64];

  PetscFunctionBeginUser;
  PetscCall(RunAR1(42, 0.9, (PetscInt64)1 << 20, 0.0, 0.0, 1.0, NULL, &r, &s));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "AR(1) phi = 0.9, 2^20 samples: tau %.4f (exact 9.5), err %.3e, n_effective %.0f, window %" PetscInt_FMT " points of %g, start %g\n", (double)r.tau, (double)r.err, (double)r.n_effective, r.window, (double)r.spacing,
                        (double)r.average_from_time));
  PetscCall(SpamStatsGetBlocking(s, 64, &nl, nb, err, unc));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  blocking curve (block, err, +-):"));
  for (PetscInt k = 0; k < nl; k += 2) PetscCall(PetscPrintf(PETSC_COMM_WORLD, " %d %.3e %.0e;", 1 << k, (double)err[k], (double)unc[k]));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "\n"));
  PetscCall(SpamStatsDestroy(&s));
  PetscCheck(PetscAbsReal(r.tau - 9.5) <= 0.2 * 9.5 && !r.too_short, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "AR(1) 2^20 samples: tau %g, exact 9.5 (tolerance 20%%), too short %d", (double)r.tau, (int)r.too_short);
  PetscFunctionReturn(0);
}

/* A start-up transient of 10 sigma decaying over 200 samples: MSER starts after it, and the mean is unbiased. */
static PetscErrorCode TestTransient(void)
{
  SpamStatsResult  r, f;
  SpamStatsOptions opt;

  PetscFunctionBeginUser;
  PetscCall(RunAR1(2024, 0.9, 20000, 0.0, 10.0, 200.0, NULL, &r, NULL));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "transient: rule %s, start %g (%.2f decay times), mean %.4f +- %.4f (%.2f err), tau %.3f\n", r.rule, (double)r.average_from_time, (double)(r.average_from_time / 200.0), (double)r.mean, (double)r.err, (double)(r.mean / r.err),
                        (double)r.tau));
  PetscCheck(r.average_from_time >= 400.0 && r.average_from_time <= 1600.0, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "MSER start %g outside [2, 8] decay times [400, 1600]", (double)r.average_from_time);
  PetscCheck(PetscAbsReal(r.mean) <= 3.0 * r.err, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "mean after the transient %g, %g err from 0", (double)r.mean, (double)(r.mean / r.err));
  /* a lower bound past MSER's choice wins */
  PetscCall(SpamStatsOptionsDefault(&opt));
  opt.t_min = 5000.0;
  PetscCall(RunAR1(2024, 0.9, 20000, 0.0, 10.0, 200.0, &opt, &f, NULL));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "transient with t_min 5000: start %g\n", (double)f.average_from_time));
  PetscCheck(f.average_from_time >= 5000.0 && f.average_from_time <= 12500.0 + 5 * f.spacing, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "start %g outside [t_min = 5000, 5000 + half the rest]", (double)f.average_from_time);
  PetscFunctionReturn(0);
}

/* 10^7 samples: bounded bytes, and the mean of a plain running sum. */
static PetscErrorCode TestMemory(void)
{
  SpamStatsOptions opt;
  SpamStatsResult  r;
  SpamStats        s;
  Rng              g     = {7, PETSC_FALSE, 0.0};
  PetscReal        plain = 0.0;
  size_t           bytes, bound;

  PetscFunctionBeginUser;
  PetscCall(SpamStatsOptionsDefault(&opt));
  opt.start = SPAM_STATS_START_FIXED;
  PetscCall(SpamStatsCreate(0.01, &opt, &s));
  bound = sizeof(struct _p_SpamStats) + sizeof(PetscReal) * ((size_t)opt.points * (opt.levels + 1) + 2 * (size_t)opt.levels + 1);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "bytes held (bound %" PetscInt64_FMT "):", (PetscInt64)bound));
  for (PetscInt64 k = 1, next = 1000; k <= 10000000; k++) {
    PetscReal x = 0.3 + Uniform(&g);

    plain += x;
    PetscCall(SpamStatsPush(s, x));
    if (k == next) {
      PetscCall(SpamStatsGetBytes(s, &bytes));
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, " %" PetscInt64_FMT ": %" PetscInt64_FMT ";", k, (PetscInt64)bytes));
      PetscCheck(bytes <= bound, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%" PetscInt64_FMT " bytes held after %" PetscInt64_FMT " samples, above the bound %" PetscInt64_FMT, (PetscInt64)bytes, k, (PetscInt64)bound);
      next *= 10;
    }
  }
  PetscCall(SpamStatsCompute(s, &r));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "\n10^7 samples: mean %.15g, plain sum %.15g (relative %.1e), err %.3e (white: %.3e), tau %.4f (dt/2 = 0.005)\n", (double)r.mean, (double)(plain / 1e7), (double)PetscAbsReal(r.mean / (plain / 1e7) - 1.0),
                        (double)r.err, (double)PetscSqrtReal(1.0 / 12.0 / 1e7), (double)r.tau));
  PetscCall(SpamStatsView(s, NULL));
  PetscCall(SpamStatsDestroy(&s));
  PetscCheck(PetscAbsReal(r.mean - plain / 1e7) <= 1e-12 * PetscAbsReal(plain / 1e7), PETSC_COMM_WORLD, PETSC_ERR_PLIB, "mean %.17g against the plain sum's %.17g", (double)r.mean, (double)(plain / 1e7));
  PetscCheck(r.n == 10000000, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "averaged %" PetscInt64_FMT " samples of 10^7 with a fixed start at 0", r.n);
  PetscFunctionReturn(0);
}

/* Ratios: a = 1 + 0.3 AR(0.5), b = 2 + 0.4 AR(0.8), independent, then b correlated with a: the propagated error
   against the spread of the ratio over 200 runs. */
static PetscErrorCode TestRatio(PetscBool correlated)
{
  const PetscInt runs = 200, n = 16384;
  PetscReal      q1 = 0.0, q2 = 0.0, e2 = 0.0, sd, emean;

  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < runs; k++) {
    Rng             g = {5000 + 104729 * k, PETSC_FALSE, 0.0};
    SpamStats       a, b;
    SpamStatsResult ra, rb;
    PetscReal       x = Normal(&g), y = Normal(&g), q, e, cov = 0.0;

    PetscCall(SpamStatsCreate(1.0, NULL, &a));
    PetscCall(SpamStatsCreate(1.0, NULL, &b));
    for (PetscInt i = 0; i < n; i++) {
      PetscCall(SpamStatsPush(a, 1.0 + 0.3 * x));
      PetscCall(SpamStatsPush(b, 2.0 + 0.4 * y + (correlated ? 0.5 * x : 0.0)));
      x = 0.5 * x + PetscSqrtReal(1.0 - 0.25) * Normal(&g);
      y = 0.8 * y + PetscSqrtReal(1.0 - 0.64) * Normal(&g);
    }
    PetscCall(SpamStatsCompute(a, &ra));
    PetscCall(SpamStatsCompute(b, &rb));
    if (correlated) PetscCall(SpamStatsCovariance(a, b, &cov));
    PetscCall(SpamStatsRatio(&ra, &rb, cov, &q, &e));
    q1 += q;
    q2 += q * q;
    e2 += e * e;
    PetscCall(SpamStatsDestroy(&a));
    PetscCall(SpamStatsDestroy(&b));
  }
  sd    = PetscSqrtReal((q2 - q1 * q1 / runs) / (runs - 1));
  emean = PetscSqrtReal(e2 / runs);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "ratio (%s): mean %.5f, spread over 200 runs %.3e, propagated error (rms) %.3e, ratio %.3f\n", correlated ? "correlated, with covariance" : "independent", (double)(q1 / runs), (double)sd, (double)emean, (double)(emean / sd)));
  PetscCheck(PetscAbsReal(emean / sd - 1.0) <= 0.2, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "ratio error %g against the Monte Carlo spread %g (tolerance 20%%)", (double)emean, (double)sd);
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(TestCoverage(0.9, 65536));
  PetscCall(TestCoverage(0.0, 65536));
  PetscCall(TestCoverage(0.9, 4000)); /* below the decimated capacity: Wolff's window on the samples themselves */
  PetscCall(TestExact());
  PetscCall(TestShort());
  PetscCall(TestLong());
  PetscCall(TestTransient());
  PetscCall(TestMemory());
  PetscCall(TestRatio(PETSC_FALSE));
  PetscCall(TestRatio(PETSC_TRUE));
  PetscCall(PetscFinalize());
  return 0;
}
