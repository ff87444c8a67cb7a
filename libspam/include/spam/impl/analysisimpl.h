/* Lattice sums for the stability analysis: a weight function and the lattice vectors it can reach.
   Knows nothing of particles, DM, TS or MPI. */
#ifndef SPAM_ANALYSISIMPL_H
#define SPAM_ANALYSISIMPL_H

#include <spamanalysis.h>
#include <spam/impl/kernelimpl.h>

/* w'' of a weight function: exact from the shape where spam knows it, else a difference of w'. */
typedef PetscReal (*SpamShapeD2Fn)(PetscReal q);

typedef struct {
  SpamKernel    k;
  SpamShapeD2Fn d2shape; /* d^2 f / dq^2 of the unit-range shape, or NULL: difference w' */
  PetscReal     h;
  PetscReal     a[4], b[4]; /* basis and reciprocal basis, as SpamLatticeGetBasis */
  PetscReal     bond;       /* angle between neighbouring nearest-neighbour bonds */
  PetscInt      n;          /* lattice vectors R != 0 with |R| < rmax */
  PetscReal    *R;          /* their coordinates, 2n */
} SpamLatticeSum;

/* Every R != 0 with |R| < rmax (rmax >= h for the sums to be complete). */
PETSC_EXTERN PetscErrorCode SpamLatticeSumCreate(const char kernel[], const char lattice[], PetscReal h, PetscReal rmax, SpamLatticeSum *);
PETSC_EXTERN PetscErrorCode SpamLatticeSumDestroy(SpamLatticeSum *);
/* w, w' and w'' at distance r. */
PETSC_EXTERN void           SpamLatticeSumKernel(const SpamLatticeSum *, PetscReal r, PetscReal *w, PetscReal *dw, PetscReal *d2w);
/* SpamLatticeDispersion, and the scale sum_R 2 (|w''| + |w'|/r), which bounds |omega^2| for every k. */
PETSC_EXTERN PetscErrorCode SpamLatticeDispersionScaled(const char[], const char[], PetscReal, PetscInt, PetscReal *, PetscReal[2], PetscReal *);

#endif
