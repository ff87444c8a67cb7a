/* What spam's own TS types (leapfrog, stoermer4) share: the state layout behind a TS, and the checks that their
   splitting of the state into positions (second order in time) and the rest (first order) is valid. */
#include <spam/impl/layoutimpl.h>
#include <petsc/private/petscimpl.h>

/* The layout the simulation composed on its TS; it lives as long as the simulation. */
PetscErrorCode SpamTSGetLayout(TS ts, SpamLayout **layout)
{
  PetscContainer c;
  PetscInt       nloc;

  PetscFunctionBegin;
  PetscCall(PetscObjectQuery((PetscObject)ts, "SpamLayout", (PetscObject *)&c));
  PetscCheck(c, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONG, "-ts_type %s integrates a spam simulation: use it on the TS of a SpamSim", ((PetscObject)ts)->type_name);
  PetscCall(PetscContainerGetPointer(c, (void **)layout));
  {
    Vec X;
    PetscCall(TSGetSolution(ts, &X));
    if (X) {
      PetscCall(VecGetLocalSize(X, &nloc));
      PetscCheck(nloc == ((*layout)->nlocal + (*layout)->ncarrier_local) * (*layout)->nstate, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The TS state has %" PetscInt_FMT " local entries, not %" PetscInt_FMT " records x %" PetscInt_FMT, nloc,
                 (*layout)->nlocal + (*layout)->ncarrier_local, (*layout)->nstate);
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTSSetLayout(TS ts, SpamLayout *layout)
{
  PetscContainer c;

  PetscFunctionBegin;
  PetscCall(PetscContainerCreate(PetscObjectComm((PetscObject)ts), &c));
  PetscCall(PetscContainerSetPointer(c, layout));
  PetscCall(PetscObjectCompose((PetscObject)ts, "SpamLayout", (PetscObject)c));
  PetscCall(PetscContainerDestroy(&c));
  PetscFunctionReturn(0);
}

/* The state must hold particles only: the global slots' records after rank 0's particles are integrated by
   PETSc's own (RK) types, which treat every entry alike. Collective. */
PetscErrorCode SpamTSCheckParticleSlots(TS ts, const SpamLayout *layout)
{
  PetscFunctionBegin;
  PetscCheck(!layout->nglobal_slots, PetscObjectComm((PetscObject)ts), PETSC_ERR_SUP, "-ts_type %s integrates particles' slots only, but the run has %" PetscInt_FMT " global state slots (a term's quantity of no particle): use -ts_type rk",
             ((PetscObject)ts)->type_name, layout->nglobal_slots);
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
   density alone; no viscosity or conduction): the layout says why not. hint: what else the type offers,
   appended to the message. Collective (every rank has the same configuration). */
PetscErrorCode SpamTSCheckPositionForces(TS ts, const SpamLayout *layout, const char hint[])
{
  PetscFunctionBegin;
  PetscCheck(!layout->position_forces_why[0], PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_INCOMP, "-ts_type %s needs forces that depend on positions only, but %s%s", ((PetscObject)ts)->type_name, layout->position_forces_why, hint ? hint : "");
  PetscCall(SpamTSCheckFixedStep(ts));
  PetscFunctionReturn(0);
}
