/* Private: the SpamSim object and the machinery it owns. */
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
#include <spam/impl/monitorimpl.h>
#include "../../../src/interact/tensor.h"

#define SPAM_NAME_LEN 64

PETSC_EXTERN PetscLogEvent SPAM_Migrate, SPAM_HaloBuild, SPAM_NeighborBuild, SPAM_GhostRefresh;
PETSC_EXTERN PetscLogEvent SPAM_PassDensity, SPAM_PassGradients, SPAM_PassRates, SPAM_RHSEval, SPAM_Observe, SPAM_Output, SPAM_PairTable;

/* The records that carry the global state slots (quantities of no particle: a thermostat's friction): last in
   rank 0's state, migrated to rank 0, in no pair, ghost or observation; nstate slots each. */
#define SPAM_TYPE_CARRIER 3
#define SPAM_MAX_GLOBAL   32

/* Per-particle derived quantities of pass 1, refreshed on ghosts before pass 2: density and the EOS's P/rho^2, P
   and kT always; after them the fields that terms register (SpamSimRegisterGhostField), e.g. the sound speed of
   the artificial viscosity. sim->naux of them per particle. */
enum {
  SPAM_AUX_RHO = 0,
  SPAM_AUX_PRHO2,
  SPAM_AUX_P,
  SPAM_AUX_T,
  SPAM_NAUX_BASE
};
#define SPAM_MAX_AUX 16

/* The ledger: per-particle integrals carried in the TS state after the record, so that the integrator's
   own quadrature accumulates them and balance identities hold to rounding. For wall particles: the internal
   energy and momentum they would receive (heat, impulse); for smoothed particles: the integral of sigma_xy. */
#define SPAM_LEDGER_HEAT(dim)    0
#define SPAM_LEDGER_IMPULSE(dim) 1
#define SPAM_LEDGER_SXY(dim)     (1 + (dim))
#define SPAM_NLEDGER(dim)        (2 + (dim))
#define SPAM_MAX_WALL_GROUPS     4

typedef struct _SpamSceneOps *SpamSceneOps;
struct _SpamSceneOps {
  PetscErrorCode (*setfromoptions)(SpamSim, PetscOptionItems *);
  PetscErrorCode (*build)(SpamSim); /* adds this rank's particles to the swarm */
  PetscErrorCode (*view)(SpamSim, PetscViewer);
  PetscErrorCode (*destroy)(SpamSim);
};

/* Ghost particles: copies of particles within the list range of this rank's subdomain, from
   neighbour ranks and as periodic images, with the shift each copy carries. */
typedef struct {
  PetscInt   nghost;
  PetscInt  *origin_rank, *origin_index; /* where each ghost's owner lives */
  PetscReal *shift;                      /* nghost x dim periodic shifts */
  PetscSF    sf;                         /* roots: owned particles; leaves: ghosts */
  PetscSF    sf_rec, sf_aux, sf_flux;    /* the same, for records of nvar, SPAM_NAUX and nflux reals */
} SpamHalo;

/* Verlet lists with a skin, built from the positions at the last rebuild. */
typedef struct {
  PetscInt   nown;                /* owned count at build */
  PetscInt  *sym_start, *sym_nbr; /* owned-owned pairs, j > i: both members updated */
  PetscInt  *one_start, *one_nbr; /* owned-ghost pairs: only the owned member updated */
  PetscInt   nsym, none, capsym, capone;
  PetscReal *xref; /* owned state positions at build */
} SpamNeighbors;

/* The pairs within interaction range at the current stage, with their geometry. */
typedef struct {
  PetscInt   npairs, nsym, cap; /* the first nsym pairs are owned-owned */
  PetscInt  *i, *j;
  PetscReal *dwr; /* w'(r)/r (w goes into the density sums; r_i - r_j is taken again from the records) */
} SpamPairTable;

/* A figure of the run: a number, a list of numbers or a string. */
typedef enum {
  SPAM_FIGURE_NUMBER,
  SPAM_FIGURE_LIST,
  SPAM_FIGURE_STRING
} SpamFigureKind;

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
  PetscInt   ngroups, n, cap;
  PetscReal *t, *heat, *impulse, *work, *sxy, *ebulk, *pbulk; /* heat, impulse, work: n x ngroups (impulse x dim) */
  PetscInt   nbulk;
  /* time-averaged profiles across the channel */
  PetscInt   profile_bins, profile_dir, profile_every, profile_samples;
  PetscReal *prof_count, *prof_T, *prof_vx, *prof_rho;
} SpamWallSeries;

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
  PetscInt      default_type; /* SpamParticleType of the scene's particles (-spam_model) */
  SpamKernel    kernel;
  SpamEOS       eos;
  SpamPotential potential;
  PetscBool     has_fluid, has_atoms;  /* over all ranks */
  PetscReal     rcut;                  /* max interaction range */
  PetscReal     eta, eta_v, kappa;     /* shear and bulk viscosity, heat conductivity */
  PetscReal     gravity[SPAM_MAX_DIM]; /* body force per unit mass on smoothed particles and atoms (-spam_gravity) */
  PetscBool     has_gravity;
  PetscInt      ngravity;      /* components given, checked against dim */
  PetscInt      rho_mean;      /* 0: geometric, 1: arithmetic mean density of a pair in the gradients */
  SpamTerm      terms[16];     /* the terms that act in this run, in registration order (after SetUp) */
  SpamTerm      all_terms[16]; /* every registered term, created in SetFromOptions */
  PetscInt      nterms, nall_terms;
  SpamRuleTable rules;
  char          rule_spec[SPAM_NPASS][1024]; /* -spam_rule_<pass> as given */
  PetscBool     type_present[SPAM_NTYPES];   /* over all ranks */
  PetscBool     has_wall_particles;
  PetscBool     transport;        /* run the gradient pass and the tensor rates */
  PetscBool     transport_always; /* ... even with eta = eta_V = kappa = 0 (tests the reduction) */
  PetscInt      nsig, nflux;      /* symmetric stress components; sigma/rho^2 and Q/rho^2 per particle */
  PetscBool     has_walls;        /* the scene has wall particles: the state carries ledgers */
  PetscInt      nledger;
  PetscReal     skin, rlist;
  PetscReal     artvisc_alpha, artvisc_beta;             /* Monaghan's artificial viscosity (-spam_artvisc_alpha, _beta) */
  PetscBool     artvisc;                                 /* alpha > 0 or beta > 0 */
  PetscInt      aux_c;                                   /* the sound speed's slot in the aux record, -1 unless a term registered it */
  PetscInt      naux;                                    /* aux record length: SPAM_NAUX_BASE plus the registered ghost fields */
  PetscInt      nglobal_slots, ncarrier, ncarrier_local; /* global state slots; their records (all ranks, this rank) */
  char          global_names[SPAM_MAX_GLOBAL][32];
  PetscReal     gslot[SPAM_MAX_GLOBAL], gdot[SPAM_MAX_GLOBAL]; /* their values at the stage (every rank) and rates */
  char          aux_names[SPAM_MAX_AUX][32];

  /* scene */
  PetscFunctionList    scene_list;
  struct _SpamSceneOps scene_ops;
  void                *scene_data;
  PetscInt             seed;
  PetscReal            e0, kinetic0, perturb;

  /* particles */
  DM         swarm, decomp;             /* DMSwarm (BASIC) and a DMDA used only for its ownership ranges */
  PetscInt   nvar, nstate;              /* record length 2 dim + 1; state per particle */
  SpamLayout layout;                    /* the same, for the TS types */
  PetscInt   nts_slots, ts_slot_offset; /* per-particle state slots owned by the integrator (multistep history), from ts_slot_offset */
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
  PetscReal    *rec, *aux, *offset;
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
  } obs;
  PetscBool  needs_rebuild, list_overrun;
  PetscReal *uprev; /* state before the current step, to redo it after a stale-list rebuild */
  PetscInt   uprev_cap;
  PetscInt64 redos;

  /* observation */
  PetscInt       monitor_every, output_every;
  PetscReal      average_after; /* time averages and fluctuations start here, past the initial transient */
  char           run_name[SPAM_NAME_LEN];
  char           summary_file[PETSC_MAX_PATH_LEN], output_file[PETSC_MAX_PATH_LEN];
  SpamWallSeries walls;
  SpamMonitor    monitors[16]; /* in observation order */
  PetscInt       nmonitors, observed_steps, last_observed_step;
  PetscReal      flux_interval;                              /* averaging interval of the wall rates, for their fluctuations */
  PetscReal      stage_c2max, stage_rhomin;                  /* this rank's largest sound speed squared and smallest density at the last pass 1 */
  PetscInt       stage_eos_invalid, stage_eos_invalid_index; /* states outside the EOS's range at the last pass 1, and the first one */
  PetscReal      vmax2;                                      /* largest speed squared at the last observation (0 before any) */
  PetscReal      blowup_energy;                              /* a relative energy change beyond this stops the run as unstable */
  PetscBool      unstable;                                   /* the run stopped: energy growth, NaN, or a particle out of the box */
  PetscInt       unstable_step, unstable_reason;
  SpamFigure    *figures;
  PetscInt       nfigures, capfigures;
  void          *output; /* HDF5 writer state */
  PetscInt       output_last_step;
  PetscBool      failed; /* a step failed: output is discarded */

  /* a second run in lockstep (chaos offset or the MD isomorph) */
  char         twin_type[SPAM_NAME_LEN];
  PetscReal    twin_offset, twin_tol;
  SpamSim      twin;
  PetscOptions own_options;

  /* cost */
  PetscLogDouble wall_start, wall_seconds;
  PetscInt64     rhs_evals, pair_evals, rebuilds;
};

/* sim/ */
PETSC_INTERN PetscErrorCode SpamSimAdvance(SpamSim, PetscInt, PetscReal);
PETSC_INTERN PetscErrorCode SpamSimAddParticles(SpamSim, PetscInt, const PetscReal[], const PetscInt[], const PetscInt[], const PetscInt[]);

/* model/: the sequencer of an RHS evaluation and of re-neighbouring */
PETSC_INTERN PetscErrorCode SpamSimRHSFunction(TS, PetscReal, Vec, Vec, void *);
PETSC_INTERN PetscErrorCode SpamPipelineRHS(SpamSim, const PetscReal[], PetscReal[]);
PETSC_EXTERN PetscErrorCode SpamSimRegisterGhostField(SpamSim, const char[], PetscInt *);
PETSC_EXTERN PetscErrorCode SpamSimRegisterGlobalSlot(SpamSim, const char[], PetscInt *);
PETSC_INTERN PetscErrorCode SpamGlobalSlotsShare(SpamSim, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineLoadOwned(SpamSim, const PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObserveDensity(SpamSim, const PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObservePotential(SpamSim, const PetscReal[], PetscReal *, PetscReal *);

/* parallel/ */
PETSC_INTERN PetscErrorCode SpamDecompositionSetUp(SpamSim);
PETSC_EXTERN PetscErrorCode SpamOwnerRank(SpamSim, const PetscReal[], PetscMPIInt *);
PETSC_INTERN PetscErrorCode SpamMigrate(SpamSim);
PETSC_INTERN PetscErrorCode SpamHaloBuild(SpamSim);
PETSC_INTERN PetscErrorCode SpamHaloDestroy(SpamHalo *);
PETSC_INTERN PetscErrorCode SpamHaloRefreshRecords(SpamSim, PetscReal[]);
PETSC_INTERN PetscErrorCode SpamHaloRefreshAux(SpamSim);
PETSC_INTERN PetscErrorCode SpamHaloRefreshFlux(SpamSim);
PETSC_EXTERN PetscErrorCode SpamRebuild(SpamSim);
PETSC_INTERN PetscErrorCode SpamWorkGrow(SpamSim, PetscInt);
PETSC_INTERN PetscErrorCode SpamCheckDisplacement(SpamSim, PetscBool *);

/* pairs/ */
PETSC_INTERN PetscErrorCode SpamNeighborsBuild(SpamSim);
PETSC_INTERN PetscErrorCode SpamNeighborsDestroy(SpamNeighbors *);
PETSC_INTERN PetscErrorCode SpamPairTableFill(SpamSim, PetscBool);
PETSC_INTERN PetscErrorCode SpamPairTableDestroy(SpamPairTable *);
PETSC_INTERN PetscErrorCode SpamPassDensity(SpamSim);
PETSC_INTERN PetscErrorCode SpamPassGradients(SpamSim);
PETSC_INTERN PetscErrorCode SpamPassRates(SpamSim, PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPairsSweepDensity(SpamSim, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPairsSweepPotential(SpamSim, const PetscReal[], PetscReal *);

/* scene/ */
PETSC_INTERN PetscErrorCode    SpamSceneRegisterAll(void);
PETSC_EXTERN PetscFunctionList SpamSceneList;
PETSC_EXTERN PetscErrorCode    SpamSceneRegister(const char[], PetscErrorCode (*)(SpamSim));
PETSC_INTERN PetscErrorCode    SpamSceneFinalizePackage(void);
PETSC_INTERN PetscErrorCode    SpamSceneCreate_Lattice(SpamSim);
PETSC_INTERN PetscErrorCode    SpamSceneCreate_Channel(SpamSim);
PETSC_INTERN PetscErrorCode    SpamSceneCreate_Tube(SpamSim);
PETSC_INTERN PetscReal         SpamRandomUniform(PetscInt64, PetscInt64, PetscInt);

/* observe/ */
PETSC_INTERN PetscErrorCode SpamComputeEnergies(SpamSim, const PetscReal[], SpamEnergies *);
PETSC_INTERN PetscErrorCode SpamSimFiguresDestroy(SpamSim);
PETSC_INTERN PetscErrorCode SpamWallsDestroy(SpamWallSeries *);

/* io/ */
PETSC_INTERN PetscErrorCode SpamOutputOpen(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputWrite(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputClose(SpamSim, PetscBool);

#endif
