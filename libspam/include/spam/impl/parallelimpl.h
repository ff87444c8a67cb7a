/* parallel/: decomposition, migration, ghosts by staged face exchange and their PetscSF refresh, the work
   arrays of owned particles and ghosts, the sharing of the global slots: the only MPI beyond reductions. */
#ifndef SPAM_PARALLELIMPL_H
#define SPAM_PARALLELIMPL_H

#include <petscdm.h>
#include <petscsf.h>
#include <spam/types.h>
#include "../../../src/interact/tensor.h"

#define SPAM_MAX_GLOBAL 32 /* global state slots */

/* Ghost particles: copies of particles within the list range of this rank's subdomain, from
   neighbour ranks and as periodic images, with the shift each copy carries. */
typedef struct {
  PetscInt   nghost;
  PetscInt  *origin_rank, *origin_index;       /* where each ghost's owner lives */
  PetscReal *shift;                            /* nghost x dim periodic shifts */
  PetscSF    sf;                               /* roots: owned particles; leaves: ghosts */
  PetscSF    sf_rec, sf_aux, sf_xaux, sf_flux; /* the same, for records of nvar, SPAM_NAUX, nxaux and nflux reals */
  PetscInt   nblock, bs_block[4];              /* SpamHaloRefreshBlock's SFs, made on first use for each width */
  PetscSF    sf_block[4];
} SpamHalo;

/* The particles of a run: the swarm and its box, the decomposition of the box over the ranks (a process grid
   of subdomains, each a block of cells of the list range), the state's counts, the owned particles' wrap
   offsets, the ghosts, and the global state slots' records (quantities of no particle, last in rank 0's
   state). Built by the simulation's set-up and the scene; the parallel/ functions keep it. */
typedef struct _n_SpamParticles {
  PetscReal  box_lo[SPAM_MAX_DIM], box_hi[SPAM_MAX_DIM], L[SPAM_MAX_DIM];
  PetscBool  periodic[SPAM_MAX_DIM];
  DM         swarm, decomp; /* DMSwarm (BASIC) and a DMDA used only for its ownership ranges */
  PetscInt   nvar, nstate;  /* record length 2 dim + 1; state per particle */
  PetscInt   nglobal;
  PetscInt   proc_grid[SPAM_MAX_DIM], proc_coord[SPAM_MAX_DIM];
  PetscReal  sub_lo[SPAM_MAX_DIM], sub_hi[SPAM_MAX_DIM];
  PetscInt  *cell_ranges[SPAM_MAX_DIM]; /* first cell of each process along each dimension, and the end */
  PetscReal  cell_width[SPAM_MAX_DIM];
  PetscInt   ncell_global[SPAM_MAX_DIM];
  PetscInt   nown, nalloc; /* work arrays: owned particles first, then ghosts */
  PetscReal *offset;
  SpamHalo   halo;
  PetscInt   nglobal_slots, ncarrier, ncarrier_local; /* global state slots; their records (all ranks, this rank) */
  char       global_names[SPAM_MAX_GLOBAL][32];
  PetscReal  gslot[SPAM_MAX_GLOBAL], gdot[SPAM_MAX_GLOBAL]; /* their values at the stage (every rank) and rates */
} SpamParticles;

/* The simulation's objects, for the files below the run that do not see _p_SpamSim (parallel/views.c). */
PETSC_INTERN SpamParticles *SpamSimParticles(SpamSim);
PETSC_INTERN SpamModel     *SpamSimModel(SpamSim);
PETSC_INTERN SpamStage     *SpamSimStage(SpamSim);
PETSC_INTERN SpamLists     *SpamSimLists(SpamSim);

PETSC_EXTERN PetscLogEvent SPAM_Migrate, SPAM_HaloBuild, SPAM_NeighborBuild, SPAM_GhostRefresh;

PETSC_INTERN PetscErrorCode SpamDecompositionSetUp(SpamSim);
PETSC_INTERN PetscErrorCode SpamDecompositionDestroy(SpamSim);
PETSC_EXTERN PetscErrorCode SpamOwnerRank(SpamSim, const PetscReal[], PetscMPIInt *);
PETSC_INTERN PetscErrorCode SpamMigrate(SpamSim);
PETSC_INTERN PetscErrorCode SpamParticlesSetCarriers(SpamSim, PetscInt);
PETSC_INTERN PetscErrorCode SpamHaloBuild(SpamSim);
PETSC_INTERN PetscErrorCode SpamHaloDestroy(SpamHalo *);
PETSC_INTERN PetscErrorCode SpamHaloRefreshRecords(SpamSim, PetscReal[]);
PETSC_INTERN PetscErrorCode SpamHaloRefreshReal(SpamSim, PetscReal[]);
PETSC_INTERN PetscErrorCode SpamHaloRefreshAux(SpamSim, SpamStage *);
PETSC_INTERN PetscErrorCode SpamHaloRefreshFlux(SpamSim, SpamStage *);
PETSC_INTERN PetscErrorCode SpamHaloRefreshBlock(SpamSim, PetscInt, PetscReal[]);
PETSC_INTERN PetscErrorCode SpamWorkGrow(SpamSim, PetscInt);
PETSC_INTERN PetscErrorCode SpamWorkLoadOwned(SpamSim, PetscInt, PetscInt, const PetscReal[], const PetscInt[], const PetscInt[]);
PETSC_INTERN PetscErrorCode SpamWorkDestroy(SpamSim);
PETSC_INTERN PetscErrorCode SpamGlobalSlotsShare(SpamSim, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamGatherToZero(SpamSim, PetscInt, PetscInt, const PetscReal[], PetscInt *, PetscReal **);

#endif
