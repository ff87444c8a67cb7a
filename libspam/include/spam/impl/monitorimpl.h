/* Monitors: what watches a run, as a list in the manner of TSMonitorSet. Each monitor reads the state after a
   step (observe), computes its figures at the end (finish) and may add members to the JSON summary (json).
   None of them touches what the RHS built: densities and potential energies come from the sequencer's
   observers (model/pipeline.c). The monitors run in the order they were added; what one measures and a later
   one needs (the energies, the walls' energy balance) travels in the observation. */
#ifndef SPAM_MONITORIMPL_H
#define SPAM_MONITORIMPL_H

#include <stdio.h>
#include <spam.h>
#include <spam/impl/statsimpl.h>

#ifndef SPAM_NAME_LEN
#define SPAM_NAME_LEN 64 /* also in stageimpl.h */
#endif
#define SPAM_MAX_WALL_GROUPS 4
#define SPAM_WALL_NRATES     9 /* the two-wall channel's rates: see monitor/walls.c */

/* A figure of the run: a number, a list of numbers or a string. */
typedef enum {
  SPAM_FIGURE_NUMBER,
  SPAM_FIGURE_LIST,
  SPAM_FIGURE_STRING
} SpamFigureKind;

/* A channel scene's geometry and walls as it was given (scene/channel.c hands them to the walls monitor), for what
   the continuum predicts of its figures (monitor/theory.c). */
typedef struct {
  PetscReal width, gap;         /* periodic width; distance between the wall rows */
  PetscReal vwall[2], Twall[2]; /* bottom and top walls' x velocities and temperatures */
  PetscBool atoms;              /* -spam_channel_atom_strip: atoms share the bulk */
} SpamChannelWalls;

typedef struct {
  char           name[SPAM_NAME_LEN];
  SpamFigureKind kind;
  PetscReal      value;
  PetscReal     *list;
  PetscInt       nlist;
  char          *string;
} SpamFigure;

/* Wall ledgers summed per wall group, and the bulk's energy and momentum, at each observation. */
typedef struct {
  PetscInt         ngroups, n, cap;
  PetscReal       *t, *heat, *impulse, *work, *sxy, *ebulk, *pbulk; /* heat, impulse, work: n x ngroups (impulse x dim) */
  PetscInt         nbulk;
  PetscReal        mbulk; /* the bulk's mass */
  /* time-averaged profiles across the channel */
  PetscInt         profile_bins, profile_dir, profile_every, profile_samples;
  PetscReal       *prof_count, *prof_T, *prof_vx, *prof_rho;
  /* the wall rates over successive intervals of -spam_flux_interval, through the statistics module */
  SpamStats        rate[SPAM_WALL_NRATES];
  PetscReal        rate_last[SPAM_WALL_NRATES], rate_last_t;
  PetscBool        rate_started;
  SpamChannelWalls channel; /* the channel's walls, when has_channel (SpamWallsSetChannel) */
  PetscBool        has_channel;
} SpamWallSeries;

/* One observation: filled as the monitors run. */
typedef struct {
  PetscInt         step;
  PetscReal        t;
  const PetscReal *u;               /* the state, stride nstate */
  SpamEnergies     en;              /* energy monitor */
  PetscReal        energy_initial;  /* energy monitor: the total at the first observation */
  PetscBool        has_initial;     /* ... which exists after the first observation */
  PetscReal        twin_separation; /* twin monitor */
  PetscBool        has_balance;     /* walls monitor: the energy balance's residual and its scale */
  PetscReal        balance_residual, balance_scale;
} SpamObservation;

typedef struct _p_SpamMonitor *SpamMonitor;

typedef struct {
  PetscErrorCode (*observe)(SpamMonitor, SpamSim, SpamObservation *);
  PetscErrorCode (*finish)(SpamMonitor, SpamSim);
  PetscErrorCode (*json)(SpamMonitor, SpamSim, FILE *); /* collective; fp is NULL except on rank 0 */
  PetscErrorCode (*destroy)(SpamMonitor);
  /* checkpoints: what the monitor gathered so far as n reals in a new array (collective; the same on every
     rank), and back in a restarted run instead of its first observation */
  PetscErrorCode (*save)(SpamMonitor, SpamSim, PetscInt *, PetscReal **);
  PetscErrorCode (*load)(SpamMonitor, SpamSim, PetscInt, const PetscReal[]);
} SpamMonitorOps;

struct _p_SpamMonitor {
  char           name[64];
  SpamMonitorOps ops;
  void          *ctx;
};

/* What watches a run: the monitors in observation order, their settings, and the verdicts they share with the
   run (instability, the largest speed). */
typedef struct _n_SpamMonitoring {
  SpamMonitor    monitors[16]; /* in observation order */
  PetscInt       nmonitors, observed_steps, last_observed_step;
  PetscInt       monitor_every, output_every, output_last_step;
  char           monitor_columns[256], log_file[PETSC_MAX_PATH_LEN]; /* -spam_monitor_columns, -spam_log */
  PetscReal      average_after;                                      /* time averages and fluctuations start here, past the initial transient */
  PetscInt       energy_series_max;                                  /* -spam_energy_series_max: the energy series' bound (monitor/energy.c) */
  PetscInt       private_every, private_bins;                        /* section 10's private rho and kT: the monitor's interval, profile bins */
  SpamWallSeries walls;
  PetscReal      flux_interval;                     /* averaging interval of the wall rates, for their fluctuations */
  PetscInt       flux_planes, flux_every;           /* the Irving-Kirkwood planes (monitor/fluxes.c) and their sampling */
  PetscReal      flux_range[2], flux_interfaces[2]; /* -spam_flux_range, -spam_flux_interfaces */
  PetscBool      flux_range_given, flux_interfaces_given, flux_check;
  PetscReal      vmax2;         /* largest speed squared at the last observation (0 before any) */
  PetscReal      blowup_energy; /* a relative energy change beyond this stops the run as unstable */
  PetscBool      unstable;      /* the run stopped: energy growth, NaN, or a particle out of the box */
  PetscInt       unstable_step, unstable_reason;
  char           unstable_detail[256]; /* which particle, which quantity */
  PetscInt       unstable_particle;
  PetscReal      unstable_e;
  char           unstable_quantity[32]; /* the post-mortem: which quantity of particle unstable_particle, its value */
  PetscReal      unstable_value;
} SpamMonitoring;

PETSC_INTERN SpamMonitoring *SpamSimMonitoring(SpamSim);
PETSC_INTERN SpamSim         SpamSimTwin(SpamSim);
PETSC_INTERN PetscErrorCode  SpamMonitoringInitialize(SpamMonitoring *);
PETSC_INTERN PetscErrorCode  SpamMonitoringSetFromOptions(SpamSim, PetscOptionItems *);

PETSC_INTERN PetscErrorCode SpamSimMonitorAdd(SpamSim, const char[], const SpamMonitorOps *, void *);
PETSC_INTERN PetscErrorCode SpamMonitorStatsOptions(SpamSim, PetscReal, SpamStatsStartRule, SpamStatsOptions *, PetscReal *);
PETSC_INTERN PetscErrorCode SpamSimMonitorsDestroy(SpamSim);
PETSC_INTERN PetscErrorCode SpamSimMonitorsObserve(SpamSim, PetscInt, PetscReal);
PETSC_INTERN PetscErrorCode SpamSimMonitorsObserveFirst(SpamSim, PetscInt, PetscReal);
PETSC_INTERN PetscErrorCode SpamSimMonitorsRestore(SpamSim, PetscInt, PetscInt, PetscReal);
PETSC_INTERN PetscErrorCode SpamMonitorOutputWritten(SpamSim, PetscInt);
PETSC_INTERN PetscErrorCode SpamSimMonitorsFinish(SpamSim);
PETSC_INTERN PetscErrorCode SpamSimMonitorsJSON(SpamSim, FILE *);
PETSC_INTERN PetscErrorCode SpamSummaryPrepare(SpamSim, const char[], PetscBool);

/* the built-in monitors, added by SpamSimSetUp in this order */
PETSC_INTERN PetscErrorCode SpamMonitorAddEnergy(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddThermo(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddPrivate(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddTwin(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddWalls(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddFluxes(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddStability(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddTimeStep(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddPrint(SpamSim);
PETSC_INTERN PetscErrorCode SpamMonitorAddOutput(SpamSim);

PETSC_INTERN PetscErrorCode SpamSimFiguresDestroy(SpamSim);
PETSC_INTERN PetscErrorCode SpamWallsSetGroups(SpamSim, PetscInt);
PETSC_INTERN PetscErrorCode SpamWallsSetProfiles(SpamSim, PetscInt, PetscInt, PetscInt);
PETSC_INTERN PetscErrorCode SpamWallsDestroy(SpamWallSeries *);
PETSC_INTERN PetscErrorCode SpamWallsSetChannel(SpamSim, const SpamChannelWalls *);
PETSC_INTERN PetscErrorCode SpamWallsGetChannel(SpamSim, SpamChannelWalls *, PetscBool *);

/* monitor/theory.c: the continuum's value of a figure from the run's parameters, a registry keyed by figure name;
   fn(sim, &value, formula, len, &holds) */
typedef PetscErrorCode (*SpamTheoryFn)(SpamSim, PetscReal *, char[], size_t, PetscBool *);
PETSC_EXTERN PetscErrorCode SpamTheoryRegister(const char[], SpamTheoryFn);
PETSC_INTERN PetscErrorCode SpamTheoryRegisterAll(void);
PETSC_INTERN PetscErrorCode SpamTheoryCompute(SpamSim, const char[], PetscReal *, char[], size_t, PetscBool *);

/* monitor/references.c: what a figure is shown beside */
typedef struct {
  PetscBool has_seed; /* -spam_ref_<figure> */
  PetscReal seed;
  char      seed_at[1024];            /* -spam_ref_<figure>_at: the parameters the seed's value belongs to ("": not recorded) */
  char      seed_differs[1024];       /* those the run does not share, with both values */
  char      seed_state[256];          /* -spam_ref_<figure>_state: the state (figures) it belongs to ("": not recorded) */
  PetscBool seed_other;               /* the seed's value is at other parameters than the run's */
  PetscBool has_theory, theory_given; /* given: -spam_theory_<figure>, not computed */
  PetscReal theory;
  char      theory_formula[256];
} SpamFigureRefs;
PETSC_INTERN PetscErrorCode SpamFigureReferences(SpamSim, const char[], SpamFigureRefs *);
PETSC_INTERN PetscErrorCode SpamFigureReferencesCheck(SpamSim);

#endif
