/* The energy-independent liquid P = rho^2 - 1 of the seed's drops (section 7). */
#include <spam/impl/eosimpl.h>

static void Rho2m1State(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  *P      = rho * rho - 1.0;
  *P_rho2 = *P / (rho * rho);
  *T      = eos->mass * e;
}

static PetscErrorCode Rho2m1Energy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  PetscFunctionBegin;
  (void)rho;
  *e = T / eos->mass;
  PetscFunctionReturn(0);
}

static PetscReal Rho2m1Sound2(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e)
{
  (void)eos;
  (void)e;
  return 2.0 * rho;
}

PetscErrorCode SpamEOSCreate_Rho2m1(SpamEOS eos)
{
  PetscFunctionBegin;
  eos->energy_dependent = PETSC_FALSE;
  eos->state            = Rho2m1State;
  eos->energy           = Rho2m1Energy;
  eos->sound2           = Rho2m1Sound2;
  PetscFunctionReturn(0);
}
