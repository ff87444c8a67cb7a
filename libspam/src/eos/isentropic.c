/* Isentropic ideal gas P = rho^2 / (2 m^2): the SPAM fluid isomorphic to MD with phi = w (seed section 5).
   P / rho^2 is returned as the exact constant so that the isomorphism holds bit for bit. */
#include <spam/impl/eosimpl.h>

static void IsentropicState(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  *P_rho2 = eos->param[0];
  *P      = eos->param[0] * rho * rho;
  *T      = eos->mass * e;
}

static PetscErrorCode IsentropicEnergy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  PetscFunctionBegin;
  (void)rho;
  *e = T / eos->mass;
  PetscFunctionReturn(0);
}

static PetscReal IsentropicSound2(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e)
{
  (void)e;
  return 2.0 * eos->param[0] * rho;
}

PetscErrorCode SpamEOSCreate_Isentropic(SpamEOS eos)
{
  PetscFunctionBegin;
  eos->energy_dependent = PETSC_FALSE;
  eos->param[0]         = 1.0 / (2.0 * eos->mass * eos->mass);
  eos->state            = IsentropicState;
  eos->energy           = IsentropicEnergy;
  eos->sound2           = IsentropicSound2;
  PetscFunctionReturn(0);
}
