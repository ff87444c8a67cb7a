/* What spam's own TS types (leapfrog, stoermer4) share: the SpamSim behind a TS, and the checks that their
   splitting of the state into positions (second order in time) and the rest (first order) is valid. */
#include <spam/impl/simimpl.h>
#include <petsc/private/tsimpl.h>

/* The simulation whose state the TS advances: the context of its RHS function. */
PetscErrorCode SpamTSGetSim(TS ts, SpamSim *sim)
{
  TSRHSFunction func;
  void         *ctx;
  PetscInt      nloc;

  PetscFunctionBegin;
  PetscCall(TSGetRHSFunction(ts, NULL, &func, &ctx));
  PetscCheck(func == SpamSimRHSFunction && ctx, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONG, "-ts_type %s integrates a spam simulation: use it on the TS of a SpamSim", ((PetscObject)ts)->type_name);
  *sim = (SpamSim)ctx;
  if (ts->vec_sol) {
    PetscCall(VecGetLocalSize(ts->vec_sol, &nloc));
    PetscCheck(nloc == (*sim)->nown * (*sim)->nstate, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The TS state has %" PetscInt_FMT " local entries, not %" PetscInt_FMT " particles x %" PetscInt_FMT, nloc, (*sim)->nown, (*sim)->nstate);
  }
  PetscFunctionReturn(0);
}

/* The step must be fixed. Collective. */
PetscErrorCode SpamTSCheckFixedStep(TS ts)
{
  const char *type = ((PetscObject)ts)->type_name;
  TSAdapt     adapt;
  PetscBool   none;

  PetscFunctionBegin;
  PetscCall(TSGetAdapt(ts, &adapt));
  PetscCall(PetscObjectTypeCompare((PetscObject)adapt, TSADAPTNONE, &none));
  PetscCheck(none, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_INCOMP, "-ts_type %s takes a fixed step -ts_dt, but -ts_adapt_type %s was requested: use -ts_adapt_type none, or -ts_type rk -ts_rk_type 5dp for adaptive steps", type,
             ((PetscObject)adapt)->type_name);
  PetscFunctionReturn(0);
}

/* The accelerations must depend on positions alone (MD; smoothed particles with a pressure that depends on
   density alone; no viscosity or conduction). hint: what else the type offers, appended to the message.
   Collective (every rank has the same configuration). */
PetscErrorCode SpamTSCheckPositionForces(TS ts, SpamSim sim, const char hint[])
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)ts);
  const char *type = ((PetscObject)ts)->type_name;

  PetscFunctionBegin;
  PetscCheck(!sim->transport, comm, PETSC_ERR_ARG_INCOMP, "-ts_type %s needs forces that depend on positions only, but viscosity or heat conduction (-spam_eta %g -spam_eta_v %g -spam_kappa %g%s) makes them depend on velocities and e: set them to 0, or use -ts_type rk%s", type,
             (double)sim->eta, (double)sim->eta_v, (double)sim->kappa, sim->transport_always ? " -spam_transport_always" : "", hint ? hint : "");
  PetscCheck(!sim->has_fluid || !sim->eos->energy_dependent, comm, PETSC_ERR_ARG_INCOMP, "-ts_type %s needs forces that depend on positions only, but -spam_eos %s makes the pressure depend on e: use -spam_eos isentropic, -spam_model md, or -ts_type rk%s", type,
             sim->eos_type, hint ? hint : "");
  PetscCheck(!sim->artvisc, comm, PETSC_ERR_ARG_INCOMP, "-ts_type %s needs forces that depend on positions only, but the artificial viscosity (-spam_artvisc_alpha %g -spam_artvisc_beta %g) makes them depend on velocities: set both to 0, or use -ts_type rk%s", type,
             (double)sim->artvisc_alpha, (double)sim->artvisc_beta, hint ? hint : "");
  PetscCall(SpamTSCheckFixedStep(ts));
  PetscFunctionReturn(0);
}
