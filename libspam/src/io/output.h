/* io/ internals: one output frame, computed once and handed to each writer (hdf5.c, xyz.c); output.c
   dispatches -spam_output, -spam_output_xyz and SpamSimWrite() to them. */
#ifndef SPAM_IO_OUTPUT_H
#define SPAM_IO_OUTPUT_H

#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

/* This rank's owned particles at the present state, in the swarm's order. Positions: x wrapped into
   [lo, hi) along each periodic dimension and padded with zeros to 3 components; xu the state's unwrapped
   positions (dim each), with xu = x + image * L exactly up to the rounding of that sum (image 0 where not
   periodic). */
typedef struct {
  PetscInt     n, dim, step;
  PetscReal    time;
  SpamEnergies en;                   /* over all ranks */
  PetscReal   *x, *xu, *v, *e, *rho; /* 3n, dim n, 3n (padded), n, n */
  PetscReal   *prho, *pkT;           /* section 10's private density and kT (all pairs alike), n, n */
  PetscInt64  *id;
  int         *type, *group, *image; /* n, n, dim n */
} SpamOutputFrame;

typedef struct _SpamOutputH5  *SpamOutputH5;
typedef struct _SpamOutputXYZ *SpamOutputXYZ;

/* what -spam_output and -spam_output_xyz opened (either may be NULL) */
typedef struct {
  SpamOutputH5  h5;
  SpamOutputXYZ xyz;
} SpamOutput;

PETSC_INTERN PetscErrorCode SpamOutputShareErrno(MPI_Comm, int *);
PETSC_INTERN PetscErrorCode SpamOutputProbe(MPI_Comm, const char[], const char[], const char[]);

PETSC_INTERN PetscErrorCode SpamOutputH5Open(SpamSim, const char[], const char[], SpamOutputH5 *);
PETSC_INTERN PetscErrorCode SpamOutputH5WriteFrame(SpamSim, SpamOutputH5, const SpamOutputFrame *);
PETSC_INTERN PetscErrorCode SpamOutputH5Close(SpamSim, SpamOutputH5 *, PetscBool);

PETSC_INTERN PetscErrorCode SpamOutputXYZOpen(SpamSim, const char[], const char[], SpamOutputXYZ *);
PETSC_INTERN PetscErrorCode SpamOutputXYZWriteFrame(SpamSim, SpamOutputXYZ, const SpamOutputFrame *);
PETSC_INTERN PetscErrorCode SpamOutputXYZClose(SpamSim, SpamOutputXYZ *, PetscBool);
PETSC_INTERN PetscBool      SpamOutputIsXYZName(const char[]);

#endif
