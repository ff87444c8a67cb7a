/* Gamma-law ideal gas: P = (gamma - 1) rho e, kT = (gamma - 1) m e, so that P = rho kT / m as for the ideal
   gas, whose P = rho e is the case gamma = 2. Adiabatic sound speed c^2 = gamma P / rho = gamma (gamma - 1) e.
   -spam_eos gamma -spam_eos_gamma_gamma 1.4 is the gas of the classic shock-tube problems (Sod 1978). */
#include <spam/impl/eosimpl.h>

typedef struct {
  PetscReal gamma;
} Gamma;

static PetscBool GammaState(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T)
{
  const Gamma *g   = (const Gamma *)eos->data;
  PetscReal    gm1 = g->gamma - 1.0;

  *P      = gm1 * rho * e;
  *P_rho2 = gm1 * e / rho;
  *T      = gm1 * eos->mass * e;
  return (PetscBool)(e > 0.0);
}

static void GammaDerivatives(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde)
{
  const Gamma *g   = (const Gamma *)eos->data;
  PetscReal    gm1 = g->gamma - 1.0;

  /* a negative e gives no sound speed: the time-step estimate sees zero, not an imaginary speed */
  *dPdrho = gm1 * PetscMax(e, 0.0);
  *dPde   = gm1 * rho;
  *dTdrho = 0.0;
  *dTde   = gm1 * eos->mass;
}

static PetscReal GammaSound2(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e)
{
  const Gamma *g = (const Gamma *)eos->data;

  (void)rho;
  return g->gamma * (g->gamma - 1.0) * PetscMax(e, 0.0);
}

static PetscErrorCode GammaEnergy(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal T, PetscReal *e)
{
  const Gamma *g = (const Gamma *)eos->data;

  PetscFunctionBegin;
  (void)rho;
  *e = T / ((g->gamma - 1.0) * eos->mass);
  PetscFunctionReturn(0);
}

static PetscErrorCode GammaSetFromOptions(SpamEOS eos, PetscOptionItems *PetscOptionsObject)
{
  Gamma *g = (Gamma *)eos->data;
  char   name[128];

  PetscFunctionBegin;
  PetscCall(SpamEOSOptionName(eos, "gamma_gamma", name, sizeof(name)));
  PetscCall(PetscOptionsReal(name, "Ratio of specific heats gamma of P = (gamma - 1) rho e", "SpamEOSCreate_Gamma", g->gamma, &g->gamma, NULL));
  PetscCheck(g->gamma > 1.0 && !PetscIsInfOrNanReal(g->gamma), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The ratio of specific heats %s must be finite and > 1 (1.4 diatomic, 5/3 monatomic), got %g", name, (double)g->gamma);
  PetscFunctionReturn(0);
}

static PetscErrorCode GammaView(SpamEOS eos, PetscViewer viewer)
{
  const Gamma *g = (const Gamma *)eos->data;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "P = (gamma - 1) rho e with gamma = %g\n", (double)g->gamma));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSCreate_Gamma(SpamEOS eos)
{
  Gamma *g;

  PetscFunctionBegin;
  PetscCall(PetscNew(&g));
  g->gamma                = 1.4;
  eos->data               = g;
  eos->energy_dependent   = PETSC_TRUE;
  eos->state              = GammaState;
  eos->derivatives        = GammaDerivatives;
  eos->sound2             = GammaSound2;
  eos->energy             = GammaEnergy;
  eos->ops.setfromoptions = GammaSetFromOptions;
  eos->ops.view           = GammaView;
  PetscFunctionReturn(0);
}
