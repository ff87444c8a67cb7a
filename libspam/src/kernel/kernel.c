/* The weight-function registry and the range scaling w_h(r) = w_1(r/h) / h^d. */
#include <spam/impl/kernelimpl.h>
#include <spam/impl/utilimpl.h>

PetscFunctionList SpamKernelList              = NULL;
static PetscBool  SpamKernelRegisterAllCalled = PETSC_FALSE;

/*@C
  SpamKernelRegister - Adds a weight function, selectable as -spam_kernel name

  Not collective

  Input Parameters:
+ name - the kernel's name
- create - fills the kernel, for a type from outside the library with SpamKernelSetShape()

  Level: advanced

.seealso: SpamKernelSetShape()
@*/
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
  if (!create) {
    char names[512];
    PetscCall(SpamRegistryNames(SpamKernelList, "or", names, sizeof(names)));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown weight function -spam_kernel %s: use %s", type, names);
  }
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

/* Whether the registered weight function type has w'' (SpamKernelHasSecond), a filter of
   SpamRegistryNamesFiltered(): the messages that list the kernels with a second derivative. */
PetscErrorCode SpamKernelTypeHasSecond(const char type[], PetscBool *has)
{
  SpamKernel k;

  PetscFunctionBegin;
  PetscCall(SpamKernelCreate(type, 1, 1.0, &k));
  *has = SpamKernelHasSecond(k);
  PetscCall(SpamKernelDestroy(&k));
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

/*@C
  SpamKernelSetShape - Gives a weight function registered from outside the library its shape

  Not collective

  Input Parameters:
+ k     - the kernel being created (the argument of the create function given to SpamKernelRegister())
. shape - f(q) and df/dq for unit range on 0 <= q < 1; f must vanish at q = 1
- cnorm - normalisation constants c for 1, 2 and 3 dimensions, at cnorm[1], cnorm[2], cnorm[3] (w_1 = c f)

  Level: advanced

  Note: built-in shapes are inlined into the pair loops; a shape set here is called through its pointer.

.seealso: SpamKernelRegister()
@*/
PetscErrorCode SpamKernelSetShape(SpamKernel k, SpamKernelShapeFn shape, const PetscReal cnorm[])
{
  PetscFunctionBegin;
  PetscCheck(shape, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "Kernel %s: a shape function is required", k->type);
  k->kind  = SPAM_KERNEL_CUSTOM;
  k->shape = shape;
  for (PetscInt d = 1; d <= 3; d++) {
    PetscCheck(cnorm[d] > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Kernel %s: the %" PetscInt_FMT "D normalisation must be positive", k->type, d);
    k->cnorm[d] = cnorm[d];
  }
  PetscFunctionReturn(0);
}

/* Forget the registered kernels (SpamFinalizePackage): the next SpamKernelRegisterAll() registers them anew. */
PetscErrorCode SpamKernelFinalizePackage(void)
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListDestroy(&SpamKernelList));
  SpamKernelRegisterAllCalled = PETSC_FALSE;
  PetscFunctionReturn(0);
}
