/* MD pair potentials phi(r) of finite range. A potential knows nothing of particles, DM, TS or MPI. */
#ifndef SPAM_POTENTIALIMPL_H
#define SPAM_POTENTIALIMPL_H

#include <spam/impl/kernelimpl.h>

typedef struct {
  PetscErrorCode (*setfromoptions)(SpamPotential, PetscOptionItems *); /* the type's own parameters */
  PetscErrorCode (*setup)(SpamPotential);                              /* sets the range, once the kernel is known */
  PetscErrorCode (*destroy)(SpamPotential);
} SpamPotentialOps;

struct _p_SpamPotential {
  char                  type[64];
  char                  prefix[64];  /* option names of this instance: -<prefix>eps, -<prefix>sigma, ... */
  PetscReal             eps, sigma;  /* energy and length scales */
  PetscReal             range;       /* phi = 0 beyond */
  PetscReal             range_sigma; /* ... in units of sigma, for types without a setup op */
  SpamKernel            kernel;      /* borrowed: phi = eps w uses the simulation's weight function */
  SpamPotentialFn       eval;
  SpamPotentialSecondFn second; /* optional: phi''(r), for the exact tangent dynamics */
  SpamPotentialOps      ops;
  void                 *data;
};

PETSC_EXTERN PetscFunctionList SpamPotentialList;
PETSC_EXTERN PetscErrorCode    SpamPotentialRegister(const char[], PetscErrorCode (*)(SpamPotential));
PETSC_EXTERN PetscErrorCode    SpamPotentialRegisterAll(void);
PETSC_EXTERN PetscErrorCode    SpamPotentialCreate(const char[], const char[], SpamPotential *);
PETSC_EXTERN PetscErrorCode    SpamPotentialSetFromOptions(SpamPotential, PetscOptionItems *);
PETSC_EXTERN PetscErrorCode    SpamPotentialSetUp(SpamPotential, SpamKernel);
PETSC_INTERN PetscErrorCode    SpamPotentialFinalizePackage(void);
PETSC_INTERN PetscErrorCode    SpamPotentialTypeHasSecond(const char[], PetscBool *);
PETSC_EXTERN PetscErrorCode    SpamPotentialDestroy(SpamPotential *);
PETSC_EXTERN PetscErrorCode    SpamPotentialView(SpamPotential, PetscViewer);

PETSC_EXTERN PetscErrorCode SpamPotentialCreate_Kernel(SpamPotential);
PETSC_EXTERN PetscErrorCode SpamPotentialCreate_Quartic(SpamPotential);

#endif
