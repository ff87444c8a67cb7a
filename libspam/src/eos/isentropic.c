/* Isentropic ideal gas P = rho^2 / (2 m^2): the SPAM fluid isomorphic to MD with phi = w (seed section 5).
   P / rho^2 is returned as the exact constant so that the isomorphism holds bit for bit. */
#include <spam/impl/eosimpl.h>

typedef struct {
  PetscReal c; /* 1 / (2 m^2) */
} Isentropic;

static PetscBool IsentropicState(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  const Isentropic *is = (const Isentropic *)eos->data;

  *P_rho2 = is->c;
  *P      = is->c * rho * rho;
  *T      = eos->mass * e;
  return PETSC_TRUE;
}

static void IsentropicDerivatives(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde)
{
  const Isentropic *is = (const Isentropic *)eos->data;

  (void)e;
  *dPdrho = 2.0 * is->c * rho;
  *dPde   = 0.0;
  *dTdrho = 0.0;
  *dTde   = eos->mass;
}

/* P/rho^2 is the constant 1/(2 m^2) */
static void IsentropicLinear(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *da_drho, PetscReal *da_de)
{
  (void)eos;
  (void)rho;
  (void)e;
  *da_drho = 0.0;
  *da_de   = 0.0;
}

static PetscErrorCode IsentropicEnergy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  PetscFunctionBegin;
  (void)rho;
  *e = T / eos->mass;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSCreate_Isentropic(SpamEOS eos)
{
  Isentropic *is;

  PetscFunctionBegin;
  PetscCall(PetscNew(&is));
  is->c                 = 1.0 / (2.0 * eos->mass * eos->mass);
  eos->data             = is;
  eos->energy_dependent = PETSC_FALSE;
  eos->state            = IsentropicState;
  eos->derivatives      = IsentropicDerivatives;
  eos->energy           = IsentropicEnergy;
  eos->linear           = IsentropicLinear;
  PetscFunctionReturn(0);
}
