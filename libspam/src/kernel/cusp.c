/* The cusp weight function w = c (1 - q)^3 of section 6.1 of the seed. */
#include <spam/impl/kernelimpl.h>

static void CuspShape(PetscReal q, PetscReal *f, PetscReal *dfdq)
{
  PetscReal a = 1.0 - q;

  *f    = a * a * a;
  *dfdq = -3.0 * a * a;
}

PetscErrorCode SpamKernelCreate_Cusp(SpamKernel k)
{
  PetscFunctionBegin;
  k->cnorm[1] = 2.0;
  k->cnorm[2] = 10.0 / PETSC_PI;
  k->cnorm[3] = 15.0 / PETSC_PI;
  k->shape    = CuspShape;
  PetscFunctionReturn(0);
}
