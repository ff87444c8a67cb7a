/* Private: the SpamSim object, which holds the state of every module; each module declares its functions in a
   header of its own (parallelimpl.h, pairsimpl.h, termimpl.h, modelimpl.h, ioimpl.h, monitorimpl.h,
   sceneimpl.h), and tests/c/check_layering.py checks that no module calls one above it. */
#ifndef SPAM_SIMIMPL_H
#define SPAM_SIMIMPL_H

#include <spam.h>
#include <petsc/private/petscimpl.h>
#include <petscdmda.h>
#include <petscsf.h>
#include <stdio.h>
#include <spam/impl/kernelimpl.h>
#include <spam/impl/eosimpl.h>
#include <spam/impl/potentialimpl.h>
#include <spam/impl/stageimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/layoutimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/pairsimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>
#include "../../../src/interact/tensor.h"


/* The records that carry the global state slots (quantities of no particle: a thermostat's friction): last in
   rank 0's state, migrated to rank 0, in no pair, ghost or observation; nstate slots each. */
#define SPAM_TYPE_CARRIER SPAM_MAX_TYPES /* past every particle type (termimpl.h) */
#define SPAM_MAX_GLOBAL   32

struct _SpamSimOps {
  PetscErrorCode (*dummy)(SpamSim);
};

struct _p_SpamSim {
  PETSCHEADER(struct _SpamSimOps);
  PetscBool setupcalled, is_twin;

  /* geometry */
  PetscReal box_lo[SPAM_MAX_DIM], box_hi[SPAM_MAX_DIM], L[SPAM_MAX_DIM];
  PetscBool periodic[SPAM_MAX_DIM];

  /* physics, read-only after set-up; one evaluation's working state */
  SpamModel model;
  SpamStage stage;
  PetscInt  private_every, private_bins;             /* section 10's private rho and kT: the monitor's interval, profile bins */
  PetscInt  nglobal_slots, ncarrier, ncarrier_local; /* global state slots; their records (all ranks, this rank) */
  char      global_names[SPAM_MAX_GLOBAL][32];
  PetscReal gslot[SPAM_MAX_GLOBAL], gdot[SPAM_MAX_GLOBAL]; /* their values at the stage (every rank) and rates */

  /* scene */
  char                 scene_type[SPAM_NAME_LEN];
  PetscFunctionList    scene_list;
  struct _SpamSceneOps scene_ops;
  void                *scene_data;
  SpamParticleData    *given; /* SpamSimSetParticles(): for the particles scene */
  PetscInt             seed;
  PetscReal            e0, kinetic0, perturb;

  /* particles */
  DM         swarm, decomp; /* DMSwarm (BASIC) and a DMDA used only for its ownership ranges */
  PetscInt   nvar, nstate;  /* record length 2 dim + 1; state per particle */
  SpamLayout layout;        /* the same, for the TS types */
  PetscInt   nglobal;
  Vec        X; /* borrowed from the swarm field "u" between rebuilds */
  TS         ts;
  PetscInt   proc_grid[SPAM_MAX_DIM], proc_coord[SPAM_MAX_DIM];
  PetscReal  sub_lo[SPAM_MAX_DIM], sub_hi[SPAM_MAX_DIM];
  PetscInt  *cell_ranges[SPAM_MAX_DIM]; /* first cell of each process along each dimension, and the end */
  PetscReal  cell_width[SPAM_MAX_DIM];
  PetscInt   ncell_global[SPAM_MAX_DIM];

  /* work: owned particles first, then ghosts */
  PetscInt   nown, nalloc;
  PetscReal *offset;
  PetscReal *density; /* owned densities handed out by SpamSimGetDensity */
  PetscInt   density_cap;
  SpamHalo   halo;
  SpamLists  lists; /* the Verlet lists and their skin (pairs/, the skin adapted by model/rebuild.c) */
  struct {
    PetscInt   cap;
    PetscReal *rec, *rho, *T; /* observers' records (owned and ghosts), owned densities and kT */
    PetscInt   pcap;
    PetscReal *prho, *pu, *pkT, *pvir, *pw2; /* section 10's private densities, smoothed velocities, kT; virial shares */
    SpamStage  stage;                        /* the sweeps' view of rec */
  } obs;
  PetscBool  needs_rebuild, list_overrun;
  PetscReal *uprev; /* state before the current step, to redo it after a stale-list rebuild */
  PetscInt   uprev_cap;
  PetscInt64 redos;

  /* observation */
  PetscInt       monitor_every, output_every;
  char           monitor_columns[256], log_file[PETSC_MAX_PATH_LEN]; /* -spam_monitor_columns, -spam_log */
  PetscReal      average_after;                                      /* time averages and fluctuations start here, past the initial transient */
  PetscInt       energy_series_max;                                  /* -spam_energy_series_max: the energy series' bound (monitor/energy.c) */
  char           run_name[SPAM_NAME_LEN];
  char           summary_file[PETSC_MAX_PATH_LEN], output_file[PETSC_MAX_PATH_LEN], output_xyz_file[PETSC_MAX_PATH_LEN];
  SpamWallSeries walls;
  SpamMonitor    monitors[16]; /* in observation order */
  PetscInt       nmonitors, observed_steps, last_observed_step;
  PetscReal      flux_interval;                     /* averaging interval of the wall rates, for their fluctuations */
  PetscInt       flux_planes, flux_every;           /* the Irving-Kirkwood planes (monitor/fluxes.c) and their sampling */
  PetscReal      flux_range[2], flux_interfaces[2]; /* -spam_flux_range, -spam_flux_interfaces */
  PetscBool      flux_range_given, flux_interfaces_given, flux_check;
  char           unstable_detail[256]; /* which particle, which quantity */
  PetscInt       unstable_particle;
  PetscReal      unstable_e;
  PetscReal      vmax2;         /* largest speed squared at the last observation (0 before any) */
  PetscReal      blowup_energy; /* a relative energy change beyond this stops the run as unstable */
  PetscBool      unstable;      /* the run stopped: energy growth, NaN, or a particle out of the box */
  PetscInt       unstable_step, unstable_reason;
  char           unstable_quantity[32]; /* the post-mortem: which quantity of particle unstable_particle, its value */
  PetscReal      unstable_value;
  PetscBool      unstable_ckpt_written;  /* the post-mortem checkpoint (FILE.unstable.h5) is written */
  PetscInt       stop_signal, stop_step; /* a signal stopped the last advance after step stop_step (sim/signals.c) */
  PetscBool      stop_reported;          /* a summary said "stopped" */
  SpamFigure    *figures;
  PetscInt       nfigures, capfigures;
  char          *headline[16]; /* -spam_headline: the figures a scene leads with */
  PetscInt       nheadline;
  void          *output; /* the writers of -spam_output and -spam_output_xyz (io/output.h) */
  PetscInt       output_last_step;
  PetscBool      failed; /* a step failed: output is discarded */

  /* a second run in lockstep (chaos offset or the MD isomorph) */
  char         twin_type[SPAM_NAME_LEN];
  PetscReal    twin_offset, twin_tol;
  SpamSim      twin;
  PetscOptions own_options;

  /* Lyapunov exponents: tangent vectors in the state (lyapunov/) */
  SpamLyapunov lyap;

  /* an ensemble of independent starts (sim/ensemble.c): this simulation then holds no particles */
  PetscInt  ensemble;        /* -spam_ensemble K members (0: a single run) */
  PetscInt  ensemble_groups; /* -spam_ensemble_groups: rank groups running members at once */
  PetscBool ensemble_files;  /* -spam_ensemble_member_files: each member writes its own summary and output */
  PetscBool ensemble_member; /* this simulation is a member: it ignores -spam_ensemble */
  PetscReal ensemble_time;   /* the members' final time and step count, once they ran */
  PetscInt  ensemble_steps;

  /* SpamSimSetCheckUnused: options given directly (command line, keywords) that nothing may leave unread */
  PetscBool check_unused, check_unused_print;
  char    **strict;
  PetscInt  nstrict;

  /* checkpoint and restart (io/checkpoint.c) */
  char       checkpoint_file[PETSC_MAX_PATH_LEN], restart_file[PETSC_MAX_PATH_LEN]; /* -spam_checkpoint, -spam_restart */
  PetscInt   checkpoint_every;                                                      /* -spam_checkpoint_every N (0: never) */
  PetscInt   checkpoint_last_step;                                                  /* the step of the last one written or read, -1 before */
  PetscBool  ckpt_restore;                                                          /* a restart: the monitors take their records below instead of a first observation */
  PetscInt   ckpt_nblob;                                                            /* the monitors' records, by monitor name: gathered for a checkpoint, or read from one */
  char       ckpt_blob_name[16][64];
  PetscInt   ckpt_blob_n[16];
  PetscReal *ckpt_blob[16];
  PetscBool  keep_tangent; /* the state came from a checkpoint: the Lyapunov start keeps its tangent vectors */

  /* cost */
  PetscLogDouble wall_start, wall_seconds;
  PetscInt64     rhs_evals, pair_evals, rebuilds;
};

/* The behaviour class of a particle type (SPAM_TYPE_FLUID, _ATOM, _WALL; the built-in types are their own):
   what every per-particle test of a type asks. */
static inline PetscInt SpamTypeClass(SpamSim sim, PetscInt t)
{
  return sim->model.rules.cls[t];
}

/* Is a type of this class in the run (over all ranks, after SpamSimSetUp)? */
static inline PetscBool SpamTypeClassPresent(SpamSim sim, PetscInt cls)
{
  for (PetscInt t = 0; t < sim->model.rules.ntypes; t++)
    if (sim->model.type_present[t] && sim->model.rules.cls[t] == cls) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* The MD potential of a pair of types. */
static inline SpamPotential SpamPairPotential(SpamSim sim, PetscInt a, PetscInt b)
{
  return sim->model.pair_potential[a][b];
}

/* sim/ */
PETSC_INTERN PetscErrorCode SpamSimAdvance(SpamSim, PetscInt, PetscReal);
PETSC_INTERN PetscErrorCode SpamSimSolveEnsemble(SpamSim);
PETSC_INTERN PetscErrorCode SpamSimMonitorsStart(SpamSim);
PETSC_INTERN PetscErrorCode SpamSimCheckpointWrite(SpamSim, const char[]);
PETSC_INTERN PetscErrorCode SpamSignalsCheck(SpamSim, PetscBool *);
PETSC_INTERN const char    *SpamSignalName(PetscInt);
/* monitor/stability.c: the particle and quantity of an unstable verdict (collective) */
PETSC_INTERN PetscErrorCode SpamStabilityLocate(SpamSim, const PetscReal[], PetscInt, PetscReal);

#endif
