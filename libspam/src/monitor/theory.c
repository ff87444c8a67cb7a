/* What the continuum predicts of a run's figures, computed from the run's own parameters: a registry of theory
   functions keyed by figure name (SpamTheoryRegister), each of which says whether its formula holds for the run
   (scene, particles, terms) and, if so, its value. The printed table's and the summary's theory column come from
   here (monitor/summary.c); -spam_theory_<figure> only overrides it, labelled as given. A new scene's formula is
   one function and one SpamTheoryRegister() line in SpamTheoryRegisterAll(). */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/monitorimpl.h>
#include "../pairs/kinds.h"

static PetscFunctionList SpamTheoryList       = NULL;
static PetscBool         SpamTheoryRegistered = PETSC_FALSE;

/*@C
  SpamTheoryRegister - Adds the continuum's formula for a figure

  Not collective

  Input Parameters:
+ figure - the figure's name (its _ensemble_mean takes the same formula)
- fn     - fn(sim, &value, formula, len, &holds): holds false where the formula does not apply to the run; else
           value and, in formula, what was computed from what

  Level: advanced

.seealso: SpamSimViewFigures(), SpamSimWriteSummary()
@*/
PetscErrorCode SpamTheoryRegister(const char figure[], SpamTheoryFn fn)
{
  PetscFunctionBegin;
  PetscCall(SpamTheoryRegisterAll());
  PetscCall(PetscFunctionListAdd(&SpamTheoryList, figure, fn));
  PetscFunctionReturn(0);
}

/* The plane channel of seed section 6.2 as the Navier-Stokes-Fourier continuum sees it: walls at y = 0 and gap,
   moving at vwall and held at Twall, a Newtonian fluid of constant eta and kappa between, no slip, no body force.
   Holds for a channel scene whose bulk is all smoothed particles under the continuum equations, without the
   artificial viscosity (a viscosity of its own), gravity (convection) or a thermostat (a bath, not the walls,
   would set the temperatures). */
static PetscErrorCode ChannelContinuum(SpamSim sim, SpamChannelWalls *walls, const SpamTransportParams **tp, PetscBool *holds)
{
  SpamModel *model = SpamSimModel(sim);
  PetscBool  found;

  PetscFunctionBegin;
  *holds = PETSC_FALSE;
  PetscCall(SpamWallsGetChannel(sim, walls, &found));
  if (!found || walls->atoms || model->has_atoms || !model->transport_params) PetscFunctionReturn(0);
  if (model->artvisc_params && model->artvisc_params->on) PetscFunctionReturn(0);
  if (model->gravity_params && model->gravity_params->on) PetscFunctionReturn(0);
  for (PetscInt t = 0; t < model->nterms; t++) {
    PetscBool bath;
    PetscCall(PetscStrcmp(model->terms[t]->name, "thermostat", &bath));
    if (bath) PetscFunctionReturn(0);
  }
  /* -spam_rule_*: every pair of fluid and wall types present must take the continuum's gradients and rates */
  for (PetscInt a = 0; a < model->rules.ntypes; a++)
    for (PetscInt b = 0; b < model->rules.ntypes; b++) {
      if (!model->type_present[a] || !model->type_present[b]) continue;
      if (model->rules.cls[a] != SPAM_TYPE_FLUID && model->rules.cls[b] != SPAM_TYPE_FLUID) continue;
      if (!SpamPairKindIsContinuum(model->rules.kind[SPAM_PASS_RATES][a][b]) || !SpamPairKindActs(model->rules.kind[SPAM_PASS_GRADIENTS][a][b])) PetscFunctionReturn(0);
    }
  *tp    = model->transport_params;
  *holds = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* wall_momentum_transfer: the x force on each wall, width x eta x shear rate (seed: 24 x 1/15 = 1.6) */
static PetscErrorCode TheoryWallMomentumTransfer(SpamSim sim, PetscReal *value, char formula[], size_t len, PetscBool *holds)
{
  SpamChannelWalls           ch;
  const SpamTransportParams *tp;

  PetscFunctionBegin;
  PetscCall(ChannelContinuum(sim, &ch, &tp, holds));
  if (!*holds) PetscFunctionReturn(0);
  *value = ch.width * tp->eta * (ch.vwall[1] - ch.vwall[0]) / ch.gap;
  PetscCall(PetscSNPrintf(formula, len, "Navier-Stokes, no slip: width eta (v_top - v_bottom) / gap = %g x %g x %g / %g", (double)ch.width, (double)tp->eta, (double)(ch.vwall[1] - ch.vwall[0]), (double)ch.gap));
  PetscFunctionReturn(0);
}

/* bulk_sigma_xy: eta x shear rate (seed: 1/15) */
static PetscErrorCode TheoryBulkSigmaXY(SpamSim sim, PetscReal *value, char formula[], size_t len, PetscBool *holds)
{
  SpamChannelWalls           ch;
  const SpamTransportParams *tp;

  PetscFunctionBegin;
  PetscCall(ChannelContinuum(sim, &ch, &tp, holds));
  if (!*holds) PetscFunctionReturn(0);
  *value = tp->eta * (ch.vwall[1] - ch.vwall[0]) / ch.gap;
  PetscCall(PetscSNPrintf(formula, len, "Navier-Stokes, no slip: eta (v_top - v_bottom) / gap = %g x %g / %g", (double)tp->eta, (double)(ch.vwall[1] - ch.vwall[0]), (double)ch.gap));
  PetscFunctionReturn(0);
}

/* wall_work and, steady, heat_extracted: the shear stress's power over the width, eta (dv)^2 width / gap */
static PetscErrorCode TheoryWallWork(SpamSim sim, PetscReal *value, char formula[], size_t len, PetscBool *holds)
{
  SpamChannelWalls           ch;
  const SpamTransportParams *tp;
  PetscReal                  dv;

  PetscFunctionBegin;
  PetscCall(ChannelContinuum(sim, &ch, &tp, holds));
  if (!*holds) PetscFunctionReturn(0);
  dv     = ch.vwall[1] - ch.vwall[0];
  *value = ch.width * tp->eta * dv * dv / ch.gap;
  PetscCall(PetscSNPrintf(formula, len, "Navier-Stokes, no slip, steady: width eta (v_top - v_bottom)^2 / gap = %g x %g x %g^2 / %g", (double)ch.width, (double)tp->eta, (double)dv, (double)ch.gap));
  PetscFunctionReturn(0);
}

/* heat_flux: the mean of what the top wall takes and the bottom gives, width x kappa x (T_bottom - T_top) / gap
   (seed: 24 x 0.1 / 15 = 0.16); viscous heating, symmetric about the middle, leaves that mean as it is */
static PetscErrorCode TheoryHeatFlux(SpamSim sim, PetscReal *value, char formula[], size_t len, PetscBool *holds)
{
  SpamChannelWalls           ch;
  const SpamTransportParams *tp;

  PetscFunctionBegin;
  PetscCall(ChannelContinuum(sim, &ch, &tp, holds));
  if (!*holds) PetscFunctionReturn(0);
  *value = ch.width * tp->kappa * (ch.Twall[0] - ch.Twall[1]) / ch.gap;
  PetscCall(PetscSNPrintf(formula, len, "Fourier: width kappa (T_bottom - T_top) / gap = %g x %g x %g / %g", (double)ch.width, (double)tp->kappa, (double)(ch.Twall[0] - ch.Twall[1]), (double)ch.gap));
  PetscFunctionReturn(0);
}

static PetscErrorCode SpamTheoryFinalize(void)
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListDestroy(&SpamTheoryList));
  SpamTheoryRegistered = PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* The built-in formulas, once (the first look-up or registration). */
PetscErrorCode SpamTheoryRegisterAll(void)
{
  PetscFunctionBegin;
  if (SpamTheoryRegistered) PetscFunctionReturn(0);
  SpamTheoryRegistered = PETSC_TRUE;
  PetscCall(PetscRegisterFinalize(SpamTheoryFinalize));
  PetscCall(PetscFunctionListAdd(&SpamTheoryList, "wall_momentum_transfer", TheoryWallMomentumTransfer));
  PetscCall(PetscFunctionListAdd(&SpamTheoryList, "bulk_sigma_xy", TheoryBulkSigmaXY));
  PetscCall(PetscFunctionListAdd(&SpamTheoryList, "wall_work", TheoryWallWork));
  PetscCall(PetscFunctionListAdd(&SpamTheoryList, "heat_extracted", TheoryWallWork));
  PetscCall(PetscFunctionListAdd(&SpamTheoryList, "heat_flux", TheoryHeatFlux));
  PetscFunctionReturn(0);
}

/* The continuum's value of a figure from the run's parameters: holds false where no formula is registered for it
   or its formula does not apply to the run. */
PetscErrorCode SpamTheoryCompute(SpamSim sim, const char figure[], PetscReal *value, char formula[], size_t len, PetscBool *holds)
{
  SpamTheoryFn fn = NULL;

  PetscFunctionBegin;
  *holds = PETSC_FALSE;
  if (len) formula[0] = 0;
  PetscCall(SpamTheoryRegisterAll());
  PetscCall(PetscFunctionListFind(SpamTheoryList, figure, &fn));
  if (fn) PetscCall((*fn)(sim, value, formula, len, holds));
  PetscFunctionReturn(0);
}
