/* The inviscid continuum: pressure forces and the reversible work, pair by pair (SpamIactEulerRates in
   interact/continuum.h, the continuum branch of the rates loop when no transport coefficient is set). */
#include <spam/impl/simimpl.h>

static PetscErrorCode EulerSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  PetscFunctionBegin;
  (void)term;
  *active = (PetscBool)(sim->has_fluid && !sim->transport);
  PetscFunctionReturn(0);
}

static PetscErrorCode EulerView(SpamTerm term, SpamSim sim, PetscViewer viewer)
{
  PetscFunctionBegin;
  (void)term;
  (void)sim;
  PetscCall(PetscViewerASCIIPrintf(viewer, "inviscid, non-conducting\n"));
  PetscFunctionReturn(0);
}

static PetscErrorCode EulerTimeStep(SpamTerm term, SpamSim sim, const SpamStepScales *s, PetscInt *n, const char *names[], PetscReal dt[])
{
  PetscFunctionBegin;
  (void)term;
  (void)sim;
  names[0] = "sound";
  dt[0]    = SpamSoundStep(s);
  *n       = 1;
  PetscFunctionReturn(0);
}

/* Linearised: the continuum pairs' part is the linearised rates pass (SpamIactEulerRatesJVP); nothing per particle. */
static PetscErrorCode EulerJVP(SpamTerm term, SpamSim sim, PetscInt K, const PetscReal dtan[], PetscReal drate[])
{
  PetscFunctionBegin;
  (void)term;
  (void)sim;
  (void)K;
  (void)dtan;
  (void)drate;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_Euler(SpamTerm term)
{
  PetscFunctionBegin;
  term->ops.timestep = EulerTimeStep;
  term->pair         = SPAM_PAIR_CONTINUUM;
  term->ops.setup    = EulerSetUp;
  term->ops.view     = EulerView;
  term->ops.jvp      = EulerJVP;
  PetscFunctionReturn(0);
}
