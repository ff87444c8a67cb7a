/* Tait's weakly compressible liquid, the equation of state of Monaghan's free-surface SPH:
     P = B ((rho/rho0)^gamma - 1) + P0,   B = rho0 c0^2 / gamma,
   so that the sound speed at rho0 is c0 (dP/drho = c0^2 (rho/rho0)^(gamma-1)). -spam_eos_tait_rho0 (1),
   -spam_eos_tait_c0 (10), -spam_eos_tait_gamma (7), -spam_eos_tait_p0 (0, a background pressure). The pressure
   does not depend on e; kT = m e as for the other liquids. States with rho <= 0 lie outside its range. */
#include <spam/impl/eosimpl.h>

typedef struct {
  PetscReal rho0, c0, gamma, p0;
} Tait;

static PetscBool TaitState(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  const Tait *t = (const Tait *)eos->data;

  *T = eos->mass * e;
  if (!(rho > 0.0)) {
    *P      = t->p0 - t->rho0 * t->c0 * t->c0 / t->gamma;
    *P_rho2 = 0.0;
    return PETSC_FALSE;
  }
  *P      = t->rho0 * t->c0 * t->c0 / t->gamma * (PetscPowReal(rho / t->rho0, t->gamma) - 1.0) + t->p0;
  *P_rho2 = *P / (rho * rho);
  return PETSC_TRUE;
}

static void TaitDerivatives(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde)
{
  const Tait *t = (const Tait *)eos->data;

  (void)e;
  *dPdrho = rho > 0.0 ? t->c0 * t->c0 * PetscPowReal(rho / t->rho0, t->gamma - 1.0) : 0.0;
  *dPde   = 0.0;
  *dTdrho = 0.0;
  *dTde   = eos->mass;
}

static PetscReal TaitSound2(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e)
{
  const Tait *t = (const Tait *)eos->data;

  (void)e;
  return rho > 0.0 ? t->c0 * t->c0 * PetscPowReal(rho / t->rho0, t->gamma - 1.0) : 0.0; /* dP/de = 0 */
}

static PetscErrorCode TaitEnergy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  PetscFunctionBegin;
  (void)rho;
  *e = T / eos->mass;
  PetscFunctionReturn(0);
}

static PetscErrorCode TaitSetFromOptions(SpamEOS eos, PetscOptionItems *PetscOptionsObject)
{
  Tait *t = (Tait *)eos->data;
  char  opt[128];

  PetscFunctionBegin;
  PetscOptionsHeadBegin(PetscOptionsObject, "Tait equation of state P = B((rho/rho0)^gamma - 1) + P0, B = rho0 c0^2/gamma");
  PetscCall(SpamEOSOptionName(eos, "tait_rho0", opt, sizeof(opt)));
  PetscCall(PetscOptionsReal(opt, "Reference density rho0, where P = P0", "SpamEOSCreate_Tait", t->rho0, &t->rho0, NULL));
  PetscCheck(t->rho0 > 0.0 && !PetscIsInfOrNanReal(t->rho0), PetscOptionsObject->comm, PETSC_ERR_ARG_OUTOFRANGE, "The reference density %s must be positive and finite, got %g", opt, (double)t->rho0);
  PetscCall(SpamEOSOptionName(eos, "tait_c0", opt, sizeof(opt)));
  PetscCall(PetscOptionsReal(opt, "Sound speed c0 at rho0", "SpamEOSCreate_Tait", t->c0, &t->c0, NULL));
  PetscCheck(t->c0 > 0.0 && !PetscIsInfOrNanReal(t->c0), PetscOptionsObject->comm, PETSC_ERR_ARG_OUTOFRANGE, "The sound speed %s must be positive and finite, got %g", opt, (double)t->c0);
  PetscCall(SpamEOSOptionName(eos, "tait_gamma", opt, sizeof(opt)));
  PetscCall(PetscOptionsReal(opt, "Exponent gamma (7 for water)", "SpamEOSCreate_Tait", t->gamma, &t->gamma, NULL));
  PetscCheck(t->gamma > 0.0 && !PetscIsInfOrNanReal(t->gamma), PetscOptionsObject->comm, PETSC_ERR_ARG_OUTOFRANGE, "The exponent %s must be positive and finite, got %g", opt, (double)t->gamma);
  PetscCall(SpamEOSOptionName(eos, "tait_p0", opt, sizeof(opt)));
  PetscCall(PetscOptionsReal(opt, "Background pressure P0 added to the Tait pressure", "SpamEOSCreate_Tait", t->p0, &t->p0, NULL));
  PetscCheck(!PetscIsInfOrNanReal(t->p0), PetscOptionsObject->comm, PETSC_ERR_ARG_OUTOFRANGE, "The background pressure %s must be finite, got %g", opt, (double)t->p0);
  PetscOptionsHeadEnd();
  PetscFunctionReturn(0);
}

static PetscErrorCode TaitView(SpamEOS eos, PetscViewer viewer)
{
  const Tait *t = (const Tait *)eos->data;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Tait liquid: rho0 %g, c0 %g, gamma %g, B = rho0 c0^2/gamma = %g, background P0 %g\n", (double)t->rho0, (double)t->c0, (double)t->gamma, (double)(t->rho0 * t->c0 * t->c0 / t->gamma), (double)t->p0));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSCreate_Tait(SpamEOS eos)
{
  Tait *t;

  PetscFunctionBegin;
  PetscCall(PetscNew(&t));
  t->rho0                 = 1.0;
  t->c0                   = 10.0;
  t->gamma                = 7.0;
  t->p0                   = 0.0;
  eos->data               = t;
  eos->energy_dependent   = PETSC_FALSE;
  eos->state              = TaitState;
  eos->derivatives        = TaitDerivatives;
  eos->sound2             = TaitSound2;
  eos->energy             = TaitEnergy;
  eos->ops.setfromoptions = TaitSetFromOptions;
  eos->ops.view           = TaitView;
  PetscFunctionReturn(0);
}
