/* io/: particle output, HDF5/XDMF (-spam_output) and extended XYZ (-spam_output_xyz). */
#ifndef SPAM_IOIMPL_H
#define SPAM_IOIMPL_H

#include <spam/types.h>

PETSC_INTERN PetscErrorCode SpamOutputOpen(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputWrite(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputClose(SpamSim, PetscBool);
PETSC_INTERN PetscErrorCode SpamOutputWriteFile(SpamSim, const char[]);
PETSC_INTERN PetscErrorCode SpamOutputXYZCheckName(MPI_Comm, const char[], const char[]);

#endif
