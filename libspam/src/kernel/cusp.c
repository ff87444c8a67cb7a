/* The cusp weight function w = c (1 - q)^3 of section 6.1 of the seed. */
#include <spam/impl/kernelimpl.h>

PetscErrorCode SpamKernelCreate_Cusp(SpamKernel k)
{
  PetscFunctionBegin;
  k->cnorm[1] = 2.0;
  k->cnorm[2] = 10.0 / PETSC_PI;
  k->cnorm[3] = 15.0 / PETSC_PI;
  k->kind     = SPAM_KERNEL_CUSP;
  k->shape    = SpamShapeCusp;
  PetscFunctionReturn(0);
}
