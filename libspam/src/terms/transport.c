/* Viscosity and heat conduction (seed section 6.2): the gradient pass (velocity and temperature gradients,
   then stresses and heat fluxes per particle) and the tensor form of the continuum rates. Acts when eta,
   eta_V or kappa is set (or -spam_transport_always, which tests the reduction to the Euler form). */
#include <spam/impl/simimpl.h>

static PetscErrorCode TransportSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  PetscFunctionBegin;
  (void)term;
  *active = (PetscBool)(sim->has_fluid && sim->transport);
  PetscFunctionReturn(0);
}

static PetscErrorCode TransportView(SpamTerm term, SpamSim sim, PetscViewer viewer)
{
  PetscFunctionBegin;
  (void)term;
  PetscCall(PetscViewerASCIIPrintf(viewer, "viscous and conducting: eta = %g, eta_V = %g, kappa = %g, %s pair density\n", (double)sim->eta, (double)sim->eta_v, (double)sim->kappa, sim->rho_mean ? "arithmetic" : "geometric"));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_Transport(SpamTerm term)
{
  PetscFunctionBegin;
  term->pair      = SPAM_PAIR_CONTINUUM;
  term->ops.setup = TransportSetUp;
  term->ops.view  = TransportView;
  PetscFunctionReturn(0);
}
