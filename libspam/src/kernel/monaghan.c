/* Monaghan's two-part cubic spline: c (1 - 6q^2 + 6q^3) for q < 1/2, 2c (1 - q)^3 beyond. */
#include <spam/impl/kernelimpl.h>

PetscErrorCode SpamKernelCreate_Monaghan(SpamKernel k)
{
  PetscFunctionBegin;
  k->cnorm[1] = 4.0 / 3.0;
  k->cnorm[2] = 40.0 / (7.0 * PETSC_PI);
  k->cnorm[3] = 8.0 / PETSC_PI;
  k->kind     = SPAM_KERNEL_MONAGHAN;
  k->shape    = SpamShapeMonaghan;
  PetscFunctionReturn(0);
}
