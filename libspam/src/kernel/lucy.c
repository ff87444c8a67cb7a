/* Lucy's weight function w = c (1 + 3q)(1 - q)^3. */
#include <spam/impl/kernelimpl.h>

static void LucyShape(PetscReal q, PetscReal *f, PetscReal *dfdq)
{
  PetscReal a = 1.0 - q;

  *f    = (1.0 + 3.0 * q) * a * a * a;
  *dfdq = -12.0 * q * a * a;
}

PetscErrorCode SpamKernelCreate_Lucy(SpamKernel k)
{
  PetscFunctionBegin;
  k->cnorm[1] = 5.0 / 4.0;
  k->cnorm[2] = 5.0 / PETSC_PI;
  k->cnorm[3] = 105.0 / (16.0 * PETSC_PI);
  k->shape    = LucyShape;
  PetscFunctionReturn(0);
}
