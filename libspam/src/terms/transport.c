/* Viscosity and heat conduction (seed section 6.2): the gradient pass (velocity and temperature gradients,
   then stresses and heat fluxes per particle) and the tensor form of the continuum rates. Acts when eta,
   eta_V or kappa is set (or -spam_transport_always, which tests the reduction to the Euler form). */
#include <spam/impl/termimpl.h>

static PetscErrorCode TransportSetFromOptions(SpamTerm term, SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamModel           *model   = SpamTermModel(sim);
  const char          *means[] = {"geometric", "arithmetic"};
  SpamTransportParams *tp      = (SpamTransportParams *)term->data;

  PetscFunctionBegin;
  model->transport_params = tp; /* what the pair loops read */
  PetscCall(PetscOptionsReal("-spam_eta", "Shear viscosity", "SpamTermCreate_Transport", tp->eta, &tp->eta, NULL));
  PetscCall(PetscOptionsReal("-spam_eta_v", "Bulk viscosity", "SpamTermCreate_Transport", tp->eta_v, &tp->eta_v, NULL));
  PetscCall(PetscOptionsReal("-spam_kappa", "Heat conductivity", "SpamTermCreate_Transport", tp->kappa, &tp->kappa, NULL));
  PetscCall(PetscOptionsEList("-spam_rho_mean", "Mean density of a pair in the gradients", "SpamTermCreate_Transport", means, 2, means[tp->rho_mean], &tp->rho_mean, NULL));
  PetscCall(PetscOptionsBool("-spam_transport_always", "Run the gradient pass even when eta = eta_V = kappa = 0", "SpamTermCreate_Transport", tp->always, &tp->always, NULL));
  PetscFunctionReturn(0);
}

static PetscErrorCode TransportSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  SpamModel *model = SpamTermModel(sim);

  PetscFunctionBegin;
  (void)term;
  *active = (PetscBool)(model->has_fluid && model->transport);
  PetscFunctionReturn(0);
}

static PetscErrorCode TransportView(SpamTerm term, SpamSim sim, PetscViewer viewer)
{
  const SpamTransportParams *tp = (const SpamTransportParams *)term->data;

  PetscFunctionBegin;
  (void)sim;
  PetscCall(PetscViewerASCIIPrintf(viewer, "viscous and conducting: eta = %g, eta_V = %g, kappa = %g, %s pair density\n", (double)tp->eta, (double)tp->eta_v, (double)tp->kappa, tp->rho_mean ? "arithmetic" : "geometric"));
  PetscFunctionReturn(0);
}

/* sound, and the diffusion limits of viscosity (0.125 rho h^2 / eta) and conduction (0.125 rho h^2 / (m kappa)) */
static PetscErrorCode TransportTimeStep(SpamTerm term, const SpamModel *model, const SpamStepScales *s, PetscInt *n, const char *names[], PetscReal dt[])
{
  const SpamTransportParams *tp = (const SpamTransportParams *)term->data;

  PetscFunctionBegin;
  (void)model;
  names[0] = "sound";
  dt[0]    = SpamSoundStep(s);
  names[1] = "viscous";
  dt[1]    = tp->eta > 0.0 ? 0.125 * s->rhomin * s->h * s->h / tp->eta : PETSC_MAX_REAL;
  names[2] = "conductive";
  dt[2]    = tp->kappa > 0.0 ? 0.125 * s->rhomin * s->h * s->h / (s->mass * tp->kappa) : PETSC_MAX_REAL;
  *n       = 3;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_Transport(SpamTerm term)
{
  SpamTransportParams *tp;

  PetscFunctionBegin;
  PetscCall(PetscNew(&tp));
  term->data               = tp;
  term->ops.timestep       = TransportTimeStep;
  term->pair               = SPAM_PAIR_CONTINUUM;
  term->ops.setfromoptions = TransportSetFromOptions;
  term->ops.setup          = TransportSetUp;
  term->ops.view           = TransportView;
  /* linearised in the gradient and rates passes (SpamIactGradientsJVP, SpamIactStressJVP, SpamIactTransportRatesJVP) */
  term->ops.jvp            = SpamTermJVPInPairs;
  PetscFunctionReturn(0);
}
