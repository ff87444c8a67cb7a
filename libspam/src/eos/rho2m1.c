/* The energy-independent liquid P = rho^2 - 1 of the seed's drops (section 7). */
#include <spam/impl/eosimpl.h>

static PetscBool Rho2m1State(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  *P      = rho * rho - 1.0;
  *P_rho2 = *P / (rho * rho);
  *T      = eos->mass * e;
  return PETSC_TRUE; /* tension (P < 0) is part of the model: drops hold together by it */
}

static void Rho2m1Derivatives(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde)
{
  (void)e;
  *dPdrho = 2.0 * rho;
  *dPde   = 0.0;
  *dTdrho = 0.0;
  *dTde   = eos->mass;
}

/* P/rho^2 = 1 - 1/rho^2 */
static void Rho2m1Linear(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *da_drho, PetscReal *da_de)
{
  (void)eos;
  (void)e;
  *da_drho = 2.0 / (rho * rho * rho);
  *da_de   = 0.0;
}

static PetscErrorCode Rho2m1Energy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  PetscFunctionBegin;
  (void)rho;
  *e = T / eos->mass;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSCreate_Rho2m1(SpamEOS eos)
{
  PetscFunctionBegin;
  eos->energy_dependent = PETSC_FALSE;
  eos->state            = Rho2m1State;
  eos->derivatives      = Rho2m1Derivatives;
  eos->energy           = Rho2m1Energy;
  eos->linear           = Rho2m1Linear;
  PetscFunctionReturn(0);
}
