/* MD pair potentials phi(r) of finite range. A potential knows nothing of particles, DM, TS or MPI. */
#ifndef SPAM_POTENTIALIMPL_H
#define SPAM_POTENTIALIMPL_H

#include <spam/impl/kernelimpl.h>

typedef struct _p_SpamPotential *SpamPotential;

typedef void (*SpamPotentialFn)(const struct _p_SpamPotential *, PetscReal r, PetscReal *phi, PetscReal *dphi);

struct _p_SpamPotential {
  char            type[64];
  PetscReal       eps, sigma; /* energy and length scales */
  PetscReal       range;      /* phi = 0 beyond */
  SpamKernel      kernel;     /* borrowed: phi = eps w uses the simulation's weight function */
  SpamPotentialFn eval;
};

PETSC_EXTERN PetscFunctionList SpamPotentialList;
PETSC_EXTERN PetscErrorCode    SpamPotentialRegister(const char[], PetscErrorCode (*)(SpamPotential));
PETSC_EXTERN PetscErrorCode    SpamPotentialRegisterAll(void);
PETSC_EXTERN PetscErrorCode    SpamPotentialCreate(const char[], PetscReal, PetscReal, SpamKernel, SpamPotential *);
PETSC_EXTERN PetscErrorCode    SpamPotentialDestroy(SpamPotential *);
PETSC_EXTERN PetscErrorCode    SpamPotentialView(SpamPotential, PetscViewer);

PETSC_EXTERN PetscErrorCode SpamPotentialCreate_Kernel(SpamPotential);
PETSC_EXTERN PetscErrorCode SpamPotentialCreate_Quartic(SpamPotential);

#endif
