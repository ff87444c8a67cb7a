/* io/: HDF5/XDMF particle output. */
#ifndef SPAM_IOIMPL_H
#define SPAM_IOIMPL_H

#include <spam/types.h>

PETSC_INTERN PetscErrorCode SpamOutputOpen(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputWrite(SpamSim);
PETSC_INTERN PetscErrorCode SpamOutputClose(SpamSim, PetscBool);
PETSC_INTERN PetscErrorCode SpamOutputWriteFile(SpamSim, const char[]);

#endif
