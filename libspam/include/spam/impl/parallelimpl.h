/* parallel/: decomposition, migration, ghosts by staged face exchange and their PetscSF refresh, the work
   arrays of owned particles and ghosts, the sharing of the global slots: the only MPI beyond reductions. */
#ifndef SPAM_PARALLELIMPL_H
#define SPAM_PARALLELIMPL_H

#include <petscsf.h>
#include <spam/types.h>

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

PETSC_EXTERN PetscLogEvent SPAM_Migrate, SPAM_HaloBuild, SPAM_NeighborBuild, SPAM_GhostRefresh;

PETSC_INTERN PetscErrorCode SpamDecompositionSetUp(SpamSim);
PETSC_EXTERN PetscErrorCode SpamOwnerRank(SpamSim, const PetscReal[], PetscMPIInt *);
PETSC_INTERN PetscErrorCode SpamMigrate(SpamSim);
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
