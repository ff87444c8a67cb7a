/* The inviscid continuum: pressure forces and the reversible work, pair by pair (SpamIactEulerRates in
   interact/continuum.h, the continuum branch of the rates loop when no transport coefficient is set). */
#include <spam/impl/termimpl.h>

static PetscErrorCode EulerSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  SpamModel *model = SpamTermModel(sim);

  PetscFunctionBegin;
  (void)term;
  *active = (PetscBool)(model->has_fluid && !model->transport);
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

static PetscErrorCode EulerTimeStep(SpamTerm term, const SpamModel *model, const SpamStepScales *s, PetscInt *n, const char *names[], PetscReal dt[])
{
  PetscFunctionBegin;
  (void)term;
  (void)model;
  names[0] = "sound";
  dt[0]    = SpamSoundStep(s);
  *n       = 1;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_Euler(SpamTerm term)
{
  PetscFunctionBegin;
  term->ops.timestep = EulerTimeStep;
  term->pair         = SPAM_PAIR_CONTINUUM;
  term->ops.setup    = EulerSetUp;
  term->ops.view     = EulerView;
  /* linearised in the pair passes (SpamIactEulerRatesJVP); nothing per particle */
  term->ops.jvp      = SpamTermJVPInPairs;
  PetscFunctionReturn(0);
}
