/* pairs/: Verlet lists from linked cells, the pair table of a stage, the pair loops of the passes (which compute
   and never communicate) and the observers' sweeps. */
#ifndef SPAM_PAIRSIMPL_H
#define SPAM_PAIRSIMPL_H

#include <spam/types.h>

/* Verlet lists with a skin, built from the positions at the last rebuild. */
typedef struct {
  PetscInt   nown;                /* owned count at build */
  PetscInt  *sym_start, *sym_nbr; /* owned-owned pairs, j > i: both members updated */
  PetscInt  *one_start, *one_nbr; /* owned-ghost pairs: only the owned member updated */
  PetscInt   nsym, none, capsym, capone;
  PetscReal *xref; /* owned state positions at build */
} SpamNeighbors;

/* The Verlet lists of a run and their skin: the lists of the bulk range (rlist = rcut + skin) and, where a term
   reaches further, those of its range; the ghosts reach rhalo (the widest range + skin). The skin adapts only where
   a fixed step would otherwise stop: grown after a jump past half of it right after a rebuild (up to skin_bound,
   what the subdomains allow), shrunk back towards skin_start once it is wasteful. */
typedef struct _n_SpamLists {
  SpamNeighbors nbr, wide;
  PetscReal     skin, rlist, rhalo;
  PetscReal     skin_start, skin_bound, skin_max, skin_jump;
  PetscInt      skin_changes, skin_quiet, skin_nhist;
  PetscInt      skin_hist_step[8];
  PetscReal     skin_hist[8];
} SpamLists;

/* The pairs within interaction range at the current stage, with their geometry. */
typedef struct {
  PetscInt   npairs, nsym, cap; /* the first nsym pairs are owned-owned */
  PetscInt  *i, *j;
  PetscReal *dwr; /* w'(r)/r (w goes into the density sums; r_i - r_j is taken again from the records) */
} SpamPairTable;

/* A pair's exchange for the flux observers: members i, j (their records xi, xj), weight 1 or 1/2 (a pair with a
   ghost, seen from both sides), force F on i from j, power from j to i, and the pair potential (md pairs). */
typedef PetscErrorCode (*SpamPairVisit)(void *, PetscInt, PetscInt, PetscReal, const PetscReal[], const PetscReal[], const PetscReal[], PetscReal, PetscReal);

PETSC_INTERN PetscErrorCode SpamNeighborsBuild(SpamSim);
PETSC_INTERN PetscErrorCode SpamNeighborsCheckCoincident(SpamSim);
PETSC_INTERN PetscErrorCode SpamNeighborsDestroy(SpamNeighbors *);
PETSC_INTERN PetscErrorCode SpamPairTableDestroy(SpamPairTable *);

#endif
