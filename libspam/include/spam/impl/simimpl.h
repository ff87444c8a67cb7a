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

PETSC_EXTERN PetscLogEvent SPAM_Migrate, SPAM_HaloBuild, SPAM_NeighborBuild, SPAM_GhostRefresh;
PETSC_EXTERN PetscLogEvent SPAM_PassDensity, SPAM_PassGradients, SPAM_PassRates, SPAM_RHSEval, SPAM_Observe, SPAM_Output, SPAM_PairTable;

/* The records that carry the global state slots (quantities of no particle: a thermostat's friction): last in
   rank 0's state, migrated to rank 0, in no pair, ghost or observation; nstate slots each. */
#define SPAM_TYPE_CARRIER SPAM_MAX_TYPES /* past every particle type (termimpl.h) */
#define SPAM_MAX_GLOBAL   32

/* Per-particle derived quantities of pass 1, refreshed on ghosts before pass 2: density and the EOS's P/rho^2, P
   and kT, SPAM_NAUX a particle (a constant stride, for the pair loops); the fields that terms register
   (SpamSimRegisterGhostField, e.g. the sound speed of the artificial viscosity) in xaux, nxaux a particle. */
enum {
  SPAM_AUX_RHO = 0,
  SPAM_AUX_PRHO2,
  SPAM_AUX_P,
  SPAM_AUX_T,
  SPAM_NAUX
};
#define SPAM_MAX_AUX 16

/* The ledger: per-particle integrals carried in the TS state after the record, so that the integrator's
   own quadrature accumulates them and balance identities hold to rounding. For wall particles: the internal
   energy and momentum they would receive (heat, impulse); for smoothed particles: the integral of sigma_xy. */
#define SPAM_LEDGER_HEAT(dim)    0
#define SPAM_LEDGER_IMPULSE(dim) 1
#define SPAM_LEDGER_SXY(dim)     (1 + (dim))
#define SPAM_NLEDGER(dim)        (2 + (dim))

struct _SpamSimOps {
  PetscErrorCode (*dummy)(SpamSim);
};

struct _p_SpamSim {
  PETSCHEADER(struct _SpamSimOps);
  PetscBool setupcalled, is_twin;

  /* geometry */
  PetscInt  dim;
  PetscReal box_lo[SPAM_MAX_DIM], box_hi[SPAM_MAX_DIM], L[SPAM_MAX_DIM];
  PetscBool periodic[SPAM_MAX_DIM];

  /* physics */
  char          scene_type[SPAM_NAME_LEN], kernel_type[SPAM_NAME_LEN], eos_type[SPAM_NAME_LEN], potential_type[SPAM_NAME_LEN];
  PetscReal     h, mass;
  PetscReal     type_mass[SPAM_MAX_TYPES];       /* each type's mass (model/masses.c), set before the scene is built */
  PetscReal     type_mass_given[SPAM_MAX_TYPES]; /* -spam_mass_fluid, _atom, _wall, _NAME (0: -spam_mass) */
  PetscBool     mass_typed, mass_typed_always;   /* the pair loops take each member's mass (unequal masses) */
  PetscInt      default_type;                    /* SpamParticleType of the scene's particles (-spam_model) */
  SpamKernel    kernel;
  SpamEOS       eos;
  SpamPotential potential;
  SpamPotential pair_potential[SPAM_MAX_TYPES][SPAM_MAX_TYPES];     /* by type pair: borrowed, potential or one of pot_own */
  SpamPotential pot_own[SPAM_MAX_TYPES * (SPAM_MAX_TYPES + 1) / 2]; /* the -spam_potential_A:B instances */
  PetscInt      pot_own_a[SPAM_MAX_TYPES * (SPAM_MAX_TYPES + 1) / 2], pot_own_b[SPAM_MAX_TYPES * (SPAM_MAX_TYPES + 1) / 2], npot_own;
  char          types_spec[512];       /* -spam_types as given */
  PetscBool     has_fluid, has_atoms;  /* over all ranks */
  PetscReal     rcut;                  /* max interaction range */
  PetscReal     eta, eta_v, kappa;     /* shear and bulk viscosity, heat conductivity */
  PetscReal     gravity[SPAM_MAX_DIM]; /* body force per unit mass on smoothed particles and atoms (-spam_gravity) */
  PetscBool     has_gravity;
  PetscInt      ngravity;                    /* components given, checked against dim */
  PetscInt      rho_mean;                    /* 0: geometric, 1: arithmetic mean density of a pair in the gradients */
  PetscInt      private_every, private_bins; /* section 10's private rho and kT: the monitor's interval, profile bins */
  SpamTerm      terms[16];                   /* the terms that act in this run, in registration order (after SetUp) */
  SpamTerm      all_terms[16];               /* every registered term, created in SetFromOptions */
  PetscInt      nterms, nall_terms;
  SpamRuleTable rules;
  char          rule_spec[SPAM_NPASS][1024];  /* -spam_rule_<pass> as given */
  PetscBool     type_present[SPAM_MAX_TYPES]; /* over all ranks */
  PetscBool     transport;                    /* run the gradient pass and the tensor rates */
  PetscBool     transport_always;             /* ... even with eta = eta_V = kappa = 0 (tests the reduction) */
  PetscInt      nsig, nflux;                  /* symmetric stress components; sigma/rho^2 and Q/rho^2 per particle */
  PetscBool     has_walls;                    /* the scene has wall particles: the state carries ledgers */
  PetscInt      nledger;
  PetscReal     skin, rlist;
  /* the skin adapts only where a fixed step would otherwise stop: grown after a jump past half of it right after
     a rebuild (up to skin_bound, what the subdomains allow), shrunk back towards skin_start once it is wasteful */
  PetscReal     skin_start, skin_bound, skin_max, skin_jump;
  PetscInt      skin_changes, skin_quiet, skin_nhist;
  PetscInt      skin_hist_step[8];
  PetscReal     skin_hist[8];
  PetscReal     artvisc_alpha, artvisc_beta;             /* Monaghan's artificial viscosity (-spam_artvisc_alpha, _beta) */
  PetscBool     artvisc;                                 /* alpha > 0 or beta > 0 */
  PetscInt      aux_c;                                   /* the sound speed's slot in xaux, -1 unless a term registered it */
  PetscInt      nxaux;                                   /* the registered ghost fields per particle */
  PetscInt      nglobal_slots, ncarrier, ncarrier_local; /* global state slots; their records (all ranks, this rank) */
  char          global_names[SPAM_MAX_GLOBAL][32];
  PetscReal     gslot[SPAM_MAX_GLOBAL], gdot[SPAM_MAX_GLOBAL]; /* their values at the stage (every rank) and rates */
  char          xaux_names[SPAM_MAX_AUX][32];

  /* scene */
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
  PetscInt      nown, nalloc;
  PetscReal    *rec, *aux, *xaux, *offset;
  PetscInt     *ptype, *pgroup;
  PetscReal    *flux, *grad; /* owned+ghost sigma/rho^2 and Q/rho^2; owned velocity and temperature gradients */
  PetscReal    *density;     /* owned densities handed out by SpamSimGetDensity */
  PetscInt      density_cap;
  SpamHalo      halo;
  SpamNeighbors nbr;
  SpamPairTable pairs;
  struct {
    PetscInt   cap;
    PetscReal *rec, *rho, *T; /* observers' records (owned and ghosts), owned densities and kT */
    PetscInt   pcap;
    PetscReal *prho, *pu, *pkT, *pvir, *pw2; /* section 10's private densities, smoothed velocities, kT; virial shares */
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
  PetscReal      stage_time;                                 /* the time of the RHS being evaluated */
  PetscReal      stage_c2max, stage_rhomin;                  /* this rank's largest sound speed squared and smallest density at the last pass 1 */
  PetscInt       stage_eos_invalid, stage_eos_invalid_index; /* states outside the EOS's range at the last pass 1, and the first one */
  PetscReal      stage_eos_invalid_rho, stage_eos_invalid_e; /* ... and its state */
  char           unstable_detail[256];                       /* which particle, which quantity */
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
  return sim->rules.cls[t];
}

/* Is a type of this class in the run (over all ranks, after SpamSimSetUp)? */
static inline PetscBool SpamTypeClassPresent(SpamSim sim, PetscInt cls)
{
  for (PetscInt t = 0; t < sim->rules.ntypes; t++)
    if (sim->type_present[t] && sim->rules.cls[t] == cls) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* The MD potential of a pair of types. */
static inline SpamPotential SpamPairPotential(SpamSim sim, PetscInt a, PetscInt b)
{
  return sim->pair_potential[a][b];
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
