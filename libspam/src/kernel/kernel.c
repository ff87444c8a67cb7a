/* The weight-function registry and the range scaling w_h(r) = w_1(r/h) / h^d. */
#include <spam/impl/kernelimpl.h>

PetscFunctionList SpamKernelList              = NULL;
static PetscBool  SpamKernelRegisterAllCalled = PETSC_FALSE;

PetscErrorCode SpamKernelRegister(const char name[], PetscErrorCode (*create)(SpamKernel))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SpamKernelList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamKernelRegisterAll(void)
{
  PetscFunctionBegin;
  if (SpamKernelRegisterAllCalled) PetscFunctionReturn(0);
  SpamKernelRegisterAllCalled = PETSC_TRUE;
  PetscCall(SpamKernelRegister("lucy", SpamKernelCreate_Lucy));
  PetscCall(SpamKernelRegister("cusp", SpamKernelCreate_Cusp));
  PetscCall(SpamKernelRegister("monaghan", SpamKernelCreate_Monaghan));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamKernelCreate(const char type[], PetscInt dim, PetscReal h, SpamKernel *kernel)
{
  PetscErrorCode (*create)(SpamKernel);
  SpamKernel k;

  PetscFunctionBegin;
  PetscCall(SpamKernelRegisterAll());
  PetscCall(PetscFunctionListFind(SpamKernelList, type, &create));
  PetscCheck(create, PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown weight function -spam_kernel %s: use lucy, cusp or monaghan", type);
  PetscCheck(dim >= 1 && dim <= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Weight functions are normalized in 1, 2 and 3 dimensions, not -spam_dim %" PetscInt_FMT, dim);
  PetscCheck(h > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The range of the weight function -spam_h must be positive, got %g", (double)h);
  PetscCall(PetscNew(&k));
  PetscCall(PetscStrncpy(k->type, type, sizeof(k->type)));
  k->dim = dim;
  k->h   = h;
  PetscCall((*create)(k));
  k->invh    = 1.0 / h;
  k->wscale  = k->cnorm[dim] / PetscPowRealInt(h, dim);
  k->dwscale = k->wscale / h;
  *kernel    = k;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamKernelDestroy(SpamKernel *kernel)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(*kernel));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamKernelView(SpamKernel k, PetscViewer viewer)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "weight function %s, range h = %g, %" PetscInt_FMT "D normalization c = %.15g\n", k->type, (double)k->h, k->dim, (double)k->cnorm[k->dim]));
  PetscFunctionReturn(0);
}
