/* io/: particle output, HDF5/XDMF (-spam_output) and extended XYZ (-spam_output_xyz). */
#ifndef SPAM_IOIMPL_H
#define SPAM_IOIMPL_H

#include <spam/types.h>
#include <spam/impl/termimpl.h>

/* Particles as arrays (given through SpamSimSetParticles() or read from a file), one rank's share. */
typedef struct {
  PetscInt   n, dim;
  PetscReal *x, *v, *e;           /* n x dim, n x dim, n */
  PetscInt  *id, *type, *group;   /* n each */
  PetscBool  e_given, type_given; /* else -spam_e0 and the model's default type, known once the options are read */
} SpamParticleData;

typedef struct {
  PetscBool has; /* the file gave a box */
  PetscReal lo[3], hi[3];
  PetscBool periodic[3];
  PetscBool has_time; /* the frame's time and step (spam's HDF5 frames) */
  PetscReal time;
  PetscInt  step;
} SpamParticleBox;

PETSC_INTERN PetscErrorCode SpamParticleDataCreate(PetscInt, PetscInt, SpamParticleData **);
PETSC_INTERN PetscErrorCode SpamParticleDataDestroy(SpamParticleData **);
PETSC_INTERN PetscErrorCode SpamFileOptions(MPI_Comm, const char[], const char[], char **);
PETSC_INTERN PetscErrorCode SpamParticleFileRead(MPI_Comm, const char[], PetscInt, PetscInt, const SpamRuleTable *, SpamParticleData **, SpamParticleBox *);

PETSC_INTERN const char    *SpamSimRunName(SpamSim);
PETSC_INTERN PetscBool      SpamOutputIsOpen(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputOpen(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputWrite(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputClose(SpamSim, PetscBool);
PETSC_INTERN PetscErrorCode SpamOutputWriteFile(SpamSim, const char[]);
PETSC_INTERN PetscErrorCode SpamCheckpointProbe(SpamSim, const char[]);
PETSC_INTERN PetscErrorCode SpamCheckpointWrite(SpamSim, const char[]);
/* What a restart found of the monitors' counts, for them (monitor/ sits above io/). */
typedef struct {
  PetscInt  observed_steps, last_observed_step;
  PetscReal vmax2;
} SpamRestartCounts;

PETSC_INTERN PetscErrorCode SpamCheckpointRestart(SpamSim, const char[], SpamRestartCounts *);
PETSC_INTERN PetscErrorCode SpamOutputXYZCheckName(MPI_Comm, const char[], const char[]);

#endif
