/* Monaghan's two-part cubic spline: c (1 - 6q^2 + 6q^3) for q < 1/2, 2c (1 - q)^3 beyond. */
#include <spam/impl/kernelimpl.h>

static void MonaghanShape(PetscReal q, PetscReal *f, PetscReal *dfdq)
{
  if (q < 0.5) {
    *f    = 1.0 - 6.0 * q * q + 6.0 * q * q * q;
    *dfdq = -12.0 * q + 18.0 * q * q;
  } else {
    PetscReal a = 1.0 - q;

    *f    = 2.0 * a * a * a;
    *dfdq = -6.0 * a * a;
  }
}

PetscErrorCode SpamKernelCreate_Monaghan(SpamKernel k)
{
  PetscFunctionBegin;
  k->cnorm[1] = 4.0 / 3.0;
  k->cnorm[2] = 40.0 / (7.0 * PETSC_PI);
  k->cnorm[3] = 8.0 / PETSC_PI;
  k->shape    = MonaghanShape;
  PetscFunctionReturn(0);
}
