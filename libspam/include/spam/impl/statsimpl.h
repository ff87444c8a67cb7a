/* Time averages of one scalar series sampled at equal intervals dt, with honest error bars: online blocking in
   bounded memory, the averaging start chosen from the data (MSER), the standard error from the integrated
   autocorrelation time (Wolff's automatic window), and errors of ratios of such means.
   Knows nothing of particles, DM, TS or MPI: a SpamStats sees only the numbers pushed into it.

   Storage (bounded whatever the run length: at most points x (levels + 1) reals):
     - a decimated copy of the series, at most `points` values, each the mean of a block of 2^res samples;
       when full, neighbours are merged pairwise and res grows by one. These are the closed block means of
       level res, and every coarser level is a sum of consecutive ones;
     - for each decimated point and each finer level k < res, the sum of the squared means of its level-k
       blocks (2^k samples), so that the blocked variance of every level can be formed from any start;
     - the open (not yet closed) blocks of the current point.
   Statistics are therefore exact for every level, from any start that falls on a decimated point.

   Conventions (all stated in samples, reported in time units):
     var   = the sample variance of the samples averaged;
     err   = the standard error of their mean;
     tau   = integrated autocorrelation time, tau = dt (1/2 + sum_{k>=1} rho_k), so that
             err^2 = 2 (tau / dt) var / n, i.e. tau = (err^2 n / var) dt / 2: white noise has tau = dt/2;
     n_effective = n dt / (2 tau) = var / err^2, the number of independent samples worth as much. */
#ifndef SPAM_STATSIMPL_H
#define SPAM_STATSIMPL_H

#include <petscsys.h>

typedef struct _p_SpamStats *SpamStats;

typedef enum {
  SPAM_STATS_START_MSER = 0, /* MSER on the decimated series, from t_min on ("mser") */
  SPAM_STATS_START_FIXED     /* average from t_min ("fixed") */
} SpamStatsStartRule;

typedef struct {
  PetscReal          t0;         /* time of the first sample */
  PetscReal          t_min;      /* no average starts earlier (the simulation's -spam_average_after) */
  SpamStatsStartRule start;      /* how the start is chosen at or after t_min */
  PetscInt           mser_batch; /* decimated points per MSER batch: 5 is White, Cobb and Spratt's MSER-5 */
  PetscReal          window_S;   /* Wolff's S, the window's factor on the estimated tau (1.5) */
  PetscInt           points;     /* capacity of the decimated series (even, >= 16) */
  PetscInt           levels;     /* most halvings allowed: the series may hold points x 2^levels samples */
} SpamStatsOptions;

typedef struct {
  PetscReal   mean;              /* of the samples from average_from_time on */
  PetscReal   err;               /* standard error of mean; a lower bound if too_short */
  PetscReal   tau;               /* integrated autocorrelation time, in time units (see above) */
  PetscReal   n_effective;       /* var / err^2 */
  PetscReal   var;               /* sample variance of those samples */
  PetscReal   average_from_time; /* time of the first sample averaged */
  PetscInt64  n;                 /* samples averaged */
  PetscInt64  start;             /* index of the first sample averaged */
  PetscInt    window;            /* Wolff's window, in decimated points */
  PetscReal   spacing;           /* of the decimated points, in time units */
  const char *rule;              /* "mser" or "fixed" */
  PetscBool   too_short;         /* no reliable plateau: the window did not close within a quarter of the points, or
                                    fewer than 50 independent decimated points remain; err misses part of the
                                    correlations and is then a lower bound */
} SpamStatsResult;

PETSC_EXTERN PetscErrorCode SpamStatsOptionsDefault(SpamStatsOptions *);
PETSC_EXTERN PetscErrorCode SpamStatsCreate(PetscReal, const SpamStatsOptions *, SpamStats *);
PETSC_EXTERN PetscErrorCode SpamStatsPush(SpamStats, PetscReal);
PETSC_EXTERN PetscErrorCode SpamStatsCompute(SpamStats, SpamStatsResult *);
PETSC_EXTERN PetscErrorCode SpamStatsGetBlocking(SpamStats, PetscInt, PetscInt *, PetscInt64[], PetscReal[], PetscReal[]);
PETSC_EXTERN PetscErrorCode SpamStatsGetSeries(SpamStats, PetscInt *, PetscReal *, PetscReal *, const PetscReal *[]);
PETSC_EXTERN PetscErrorCode SpamStatsRestoreSeries(SpamStats, PetscInt *, PetscReal *, PetscReal *, const PetscReal *[]);
PETSC_EXTERN PetscErrorCode SpamStatsGetBytes(SpamStats, size_t *);
PETSC_EXTERN PetscErrorCode SpamStatsGetCount(SpamStats, PetscInt64 *);
PETSC_EXTERN PetscErrorCode SpamStatsCovariance(SpamStats, SpamStats, PetscReal *);
PETSC_EXTERN PetscErrorCode SpamStatsRatio(const SpamStatsResult *, const SpamStatsResult *, PetscReal, PetscReal *, PetscReal *);
PETSC_EXTERN PetscErrorCode SpamStatsSetStart(SpamStats, SpamStatsStartRule, PetscReal);
PETSC_EXTERN PetscErrorCode SpamStatsView(SpamStats, PetscViewer);
PETSC_EXTERN PetscErrorCode SpamStatsDestroy(SpamStats *);
PETSC_EXTERN PetscErrorCode SpamStatsSave(SpamStats, PetscInt *, PetscReal **);
PETSC_EXTERN PetscErrorCode SpamStatsLoad(PetscInt, const PetscReal[], SpamStats *);

/* The object itself, for the module's files only. */
struct _p_SpamStats {
  PetscReal        dt;
  SpamStatsOptions opt;
  PetscInt64       n;       /* samples pushed */
  PetscReal        shift;   /* the first sample: squares are of x - shift, against cancellation */
  PetscReal        sum;     /* sum of x - shift over every sample */
  PetscInt         res;     /* a decimated point is the mean of 2^res samples */
  PetscInt         npoints; /* closed decimated points */
  PetscReal       *point;   /* [opt.points] their means */
  PetscReal       *sq;      /* [opt.points x res] sq[i res + k]: sum over the level-k blocks of point i of (mean - shift)^2 */
  PetscInt64       open;    /* samples in the open point */
  PetscReal       *acc;     /* [levels + 1] acc[k]: sum of x - shift in the open level-k block, closed sub-blocks only for k > 0 */
  PetscReal       *sq_open; /* [levels] as sq, for the open point's closed blocks */
  PetscInt         start;   /* decimated point the last Compute averaged from, -1 before */
  PetscInt         window;  /* and its window */
};

#endif
