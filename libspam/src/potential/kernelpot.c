/* phi = eps w(r): the MD analogue of smoothed-particle mechanics (seed section 5).
   With eps = 1 the force is computed from exactly the numbers the SPAM motion equation uses. */
#include <spam/impl/potentialimpl.h>

static void KernelPotential(const struct _p_SpamPotential *p, PetscReal r, PetscReal *phi, PetscReal *dphi)
{
  PetscReal w, dw;

  SpamKernelEvaluate(p->kernel, r, &w, &dw);
  *phi  = p->eps * w;
  *dphi = p->eps * dw;
}

static PetscReal KernelPotentialSecond(const struct _p_SpamPotential *p, PetscReal r)
{
  return p->eps * SpamKernelSecond(p->kernel, r);
}

static PetscErrorCode KernelPotentialSetUp(SpamPotential p)
{
  PetscFunctionBegin;
  PetscCheck(p->kernel, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "-spam_potential kernel needs a weight function (-spam_kernel)");
  p->range = p->kernel->h;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialCreate_Kernel(SpamPotential p)
{
  PetscFunctionBegin;
  p->eval      = KernelPotential;
  p->second    = KernelPotentialSecond;
  p->ops.setup = KernelPotentialSetUp;
  PetscFunctionReturn(0);
}
