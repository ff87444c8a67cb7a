/* Ideal gas: P = rho e, e = kT/m (unit heat capacity per unit mass in these units). */
#include <spam/impl/eosimpl.h>

static PetscBool IdealState(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  *P      = rho * e;
  *P_rho2 = e / rho;
  *T      = eos->mass * e;
  return (PetscBool)(e >= 0.0); /* a negative (or NaN) e is no state of a gas: kT < 0 */
}

static void IdealDerivatives(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde)
{
  /* a negative e gives no sound speed: the time-step estimate sees zero, not an imaginary speed */
  *dPdrho = PetscMax(e, 0.0);
  *dPde   = rho;
  *dTdrho = 0.0;
  *dTde   = eos->mass;
}

/* P/rho^2 = e/rho */
static void IdealLinear(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *da_drho, PetscReal *da_de)
{
  (void)eos;
  *da_drho = -e / (rho * rho);
  *da_de   = 1.0 / rho;
}

static PetscErrorCode IdealEnergy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  PetscFunctionBegin;
  (void)rho;
  *e = T / eos->mass;
  PetscFunctionReturn(0);
}

static PetscReal IdealSound2(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e)
{
  (void)eos;
  (void)rho;
  return 2.0 * PetscMax(e, 0.0); /* dP/drho = e, plus (P/rho^2) dP/de = e */
}

PetscErrorCode SpamEOSCreate_Ideal(SpamEOS eos)
{
  PetscFunctionBegin;
  eos->energy_dependent = PETSC_TRUE;
  eos->state            = IdealState;
  eos->derivatives      = IdealDerivatives;
  eos->sound2           = IdealSound2;
  eos->energy           = IdealEnergy;
  eos->linear           = IdealLinear;
  PetscFunctionReturn(0);
}
