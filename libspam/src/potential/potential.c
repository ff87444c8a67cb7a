/* The pair-potential registry. */
#include <spam/impl/potentialimpl.h>

PetscFunctionList SpamPotentialList              = NULL;
static PetscBool  SpamPotentialRegisterAllCalled = PETSC_FALSE;

PetscErrorCode SpamPotentialRegister(const char name[], PetscErrorCode (*create)(SpamPotential))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SpamPotentialList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialRegisterAll(void)
{
  PetscFunctionBegin;
  if (SpamPotentialRegisterAllCalled) PetscFunctionReturn(0);
  SpamPotentialRegisterAllCalled = PETSC_TRUE;
  PetscCall(SpamPotentialRegister("kernel", SpamPotentialCreate_Kernel));
  PetscCall(SpamPotentialRegister("quartic", SpamPotentialCreate_Quartic));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialCreate(const char type[], PetscReal eps, PetscReal sigma, SpamKernel kernel, SpamPotential *pot)
{
  PetscErrorCode (*create)(SpamPotential);
  SpamPotential p;

  PetscFunctionBegin;
  PetscCall(SpamPotentialRegisterAll());
  PetscCall(PetscFunctionListFind(SpamPotentialList, type, &create));
  PetscCheck(create, PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown pair potential -spam_potential %s: use kernel or quartic", type);
  PetscCheck(sigma > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The potential range -spam_potential_sigma must be positive, got %g", (double)sigma);
  PetscCall(PetscNew(&p));
  PetscCall(PetscStrncpy(p->type, type, sizeof(p->type)));
  p->eps    = eps;
  p->sigma  = sigma;
  p->kernel = kernel;
  PetscCall((*create)(p));
  *pot = p;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialDestroy(SpamPotential *pot)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(*pot));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialView(SpamPotential p, PetscViewer viewer)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "pair potential %s, eps = %g, range = %g\n", p->type, (double)p->eps, (double)p->range));
  PetscFunctionReturn(0);
}
