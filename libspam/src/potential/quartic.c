/* phi = 100 eps (1 - (r/sigma)^2)^4, three vanishing derivatives at sigma (seed section 8). */
#include <spam/impl/potentialimpl.h>

static void QuarticPotential(const struct _p_SpamPotential *p, PetscReal r, PetscReal *phi, PetscReal *dphi)
{
  PetscReal s = r / p->sigma, a;

  if (s >= 1.0) {
    *phi  = 0.0;
    *dphi = 0.0;
    return;
  }
  a     = 1.0 - s * s;
  *phi  = 100.0 * p->eps * a * a * a * a;
  *dphi = -800.0 * p->eps * a * a * a * s / p->sigma;
}

/* phi'' = -800 eps a^2 (a - 6 s^2) / sigma^2, a = 1 - s^2 */
static PetscReal QuarticSecond(const struct _p_SpamPotential *p, PetscReal r)
{
  PetscReal s = r / p->sigma, a = 1.0 - s * s;

  if (s >= 1.0) return 0.0;
  return -800.0 * p->eps * a * a * (a - 6.0 * s * s) / (p->sigma * p->sigma);
}

static PetscErrorCode QuarticSetUp(SpamPotential p)
{
  PetscFunctionBegin;
  p->range = p->sigma;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialCreate_Quartic(SpamPotential p)
{
  PetscFunctionBegin;
  p->eval      = QuarticPotential;
  p->second    = QuarticSecond;
  p->ops.setup = QuarticSetUp;
  PetscFunctionReturn(0);
}
