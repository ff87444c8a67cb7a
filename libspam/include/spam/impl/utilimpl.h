/* What every module may use, below the kernels: the names of a registry (a PetscFunctionList: kernels, EOS,
   potentials, scenes, terms) written out for a message, so that a message listing the registered types lists a
   type a user registered too. Knows nothing of particles, DM, TS or MPI. */
#ifndef SPAM_UTILIMPL_H
#define SPAM_UTILIMPL_H

#include <petscsys.h>

/* Whether the registered type name has the capability a message lists (it creates an instance and asks it). */
typedef PetscErrorCode (*SpamRegistryFilterFn)(const char name[], PetscBool *has);

PETSC_INTERN PetscErrorCode SpamRegistryNames(PetscFunctionList, const char[], char[], size_t);
PETSC_INTERN PetscErrorCode SpamRegistryNamesFiltered(PetscFunctionList, SpamRegistryFilterFn, const char[], char[], size_t);

#endif
