/* Lucy's weight function w = c (1 + 3q)(1 - q)^3. */
#include <spam/impl/kernelimpl.h>

PetscErrorCode SpamKernelCreate_Lucy(SpamKernel k)
{
  PetscFunctionBegin;
  k->cnorm[1] = 5.0 / 4.0;
  k->cnorm[2] = 5.0 / PETSC_PI;
  k->cnorm[3] = 105.0 / (16.0 * PETSC_PI);
  k->kind     = SPAM_KERNEL_LUCY;
  k->shape    = SpamShapeLucy;
  PetscFunctionReturn(0);
}
