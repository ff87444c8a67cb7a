/* The equation-of-state registry and the lifecycle every type shares. */
#include <spam/impl/eosimpl.h>
#include <spam/impl/utilimpl.h>

PetscFunctionList SpamEOSList              = NULL;
static PetscBool  SpamEOSRegisterAllCalled = PETSC_FALSE;

/*@C
  SpamEOSRegister - Adds an equation of state, selectable as -spam_eos name

  Not collective

  Input Parameters:
+ name   - the type's name
- create - fills an EOS's state, derivatives and energy functions and its ops (one file per type)

  Level: advanced
@*/
PetscErrorCode SpamEOSRegister(const char name[], PetscErrorCode (*create)(SpamEOS))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SpamEOSList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSRegisterAll(void)
{
  PetscFunctionBegin;
  if (SpamEOSRegisterAllCalled) PetscFunctionReturn(0);
  SpamEOSRegisterAllCalled = PETSC_TRUE;
  PetscCall(SpamEOSRegister("ideal", SpamEOSCreate_Ideal));
  PetscCall(SpamEOSRegister("isentropic", SpamEOSCreate_Isentropic));
  PetscCall(SpamEOSRegister("rho2m1", SpamEOSCreate_Rho2m1));
  PetscCall(SpamEOSRegister("dense", SpamEOSCreate_Dense));
  PetscCall(SpamEOSRegister("tait", SpamEOSCreate_Tait));
  PetscCall(SpamEOSRegister("gamma", SpamEOSCreate_Gamma));
  PetscFunctionReturn(0);
}

/* Creates an EOS of the given type whose options are named -<prefix><name>. */
PetscErrorCode SpamEOSCreate(const char type[], const char prefix[], PetscReal mass, SpamEOS *eos)
{
  PetscErrorCode (*create)(SpamEOS);
  SpamEOS e;

  PetscFunctionBegin;
  PetscCall(SpamEOSRegisterAll());
  PetscCall(PetscFunctionListFind(SpamEOSList, type, &create));
  if (!create) {
    char names[512];
    PetscCall(SpamRegistryNames(SpamEOSList, "or", names, sizeof(names)));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown equation of state -spam_eos %s: use %s", type, names);
  }
  PetscCheck(mass > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The particle mass -spam_mass must be positive, got %g", (double)mass);
  PetscCall(PetscNew(&e));
  PetscCall(PetscStrncpy(e->type, type, sizeof(e->type)));
  PetscCall(PetscStrncpy(e->prefix, prefix ? prefix : "", sizeof(e->prefix)));
  e->mass = mass;
  PetscCall((*create)(e));
  PetscCheck(e->state && e->derivatives && e->energy, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Equation of state %s must set its state, derivatives and energy functions", type);
  *eos = e;
  PetscFunctionReturn(0);
}

/* Capabilities of a registered type, filters of SpamRegistryNamesFiltered() for the messages that list the types
   having one: an instance of unit mass, asked and destroyed. */
static PetscErrorCode EOSTypeHas(const char type[], PetscBool linear, PetscBool *has)
{
  SpamEOS eos;

  PetscFunctionBegin;
  PetscCall(SpamEOSCreate(type, "", 1.0, &eos));
  *has = linear ? (PetscBool) !!eos->linear : eos->energy_dependent;
  PetscCall(SpamEOSDestroy(&eos));
  PetscFunctionReturn(0);
}

/* the EOS types with a linearisation (SpamEOSLinearFn) */
PetscErrorCode SpamEOSTypeIsLinear(const char type[], PetscBool *has)
{
  PetscFunctionBegin;
  PetscCall(EOSTypeHas(type, PETSC_TRUE, has));
  PetscFunctionReturn(0);
}

/* the EOS types whose pressure depends on e */
PetscErrorCode SpamEOSTypeIsEnergyDependent(const char type[], PetscBool *has)
{
  PetscFunctionBegin;
  PetscCall(EOSTypeHas(type, PETSC_FALSE, has));
  PetscFunctionReturn(0);
}

/* -<prefix><name>, the name of one of this instance's options. */
PetscErrorCode SpamEOSOptionName(SpamEOS eos, const char name[], char buf[], size_t len)
{
  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(buf, len, "-%s%s", eos->prefix, name));
  PetscFunctionReturn(0);
}

/* Reads the type's parameters; called inside the simulation's PetscOptionsBegin/End block. */
PetscErrorCode SpamEOSSetFromOptions(SpamEOS eos, PetscOptionItems *PetscOptionsObject)
{
  PetscFunctionBegin;
  if (eos->ops.setfromoptions) PetscCall((*eos->ops.setfromoptions)(eos, PetscOptionsObject));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSDestroy(SpamEOS *eos)
{
  PetscFunctionBegin;
  if (!eos || !*eos) PetscFunctionReturn(0);
  if ((*eos)->ops.destroy) PetscCall((*(*eos)->ops.destroy)(*eos));
  else PetscCall(PetscFree((*eos)->data));
  PetscCall(PetscFree(*eos));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSView(SpamEOS eos, PetscViewer viewer)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "equation of state %s%s\n", eos->type, eos->energy_dependent ? " (pressure depends on e)" : " (pressure independent of e)"));
  if (eos->ops.view) {
    PetscCall(PetscViewerASCIIPushTab(viewer));
    PetscCall((*eos->ops.view)(eos, viewer));
    PetscCall(PetscViewerASCIIPopTab(viewer));
  }
  PetscFunctionReturn(0);
}

/*@C
  SpamEOSSetFunctions - Gives an equation of state registered from outside the library its functions

  Not collective

  Input Parameters:
+ eos              - the EOS being created (the argument of the create function given to SpamEOSRegister())
. state            - P/rho^2, P and kT from rho and e; returns false outside the type's range
. derivatives      - dP/drho, dP/de, dkT/drho, dkT/de
. energy           - e from rho and kT, for walls of prescribed temperature
- energy_dependent - whether P depends on e (the position-force integrators refuse such an EOS)

  Level: advanced

.seealso: SpamEOSRegister(), SpamEOSSetSound(), SpamEOSSetData()
@*/
PetscErrorCode SpamEOSSetFunctions(SpamEOS eos, SpamEOSStateFn state, SpamEOSDerivativesFn derivatives, SpamEOSEnergyFn energy, PetscBool energy_dependent)
{
  PetscFunctionBegin;
  eos->state            = state;
  eos->derivatives      = derivatives;
  eos->energy           = energy;
  eos->energy_dependent = energy_dependent;
  PetscFunctionReturn(0);
}

/*@C
  SpamEOSSetSound - A closed form of the adiabatic sound speed squared (otherwise it comes from the derivatives)

  Level: advanced
@*/
PetscErrorCode SpamEOSSetSound(SpamEOS eos, SpamEOSSoundFn sound2)
{
  PetscFunctionBegin;
  eos->sound2 = sound2;
  PetscFunctionReturn(0);
}

/*@C
  SpamEOSSetData - The type's parameters, which its functions read with SpamEOSGetData(); freed with PetscFree()

  Level: advanced
@*/
PetscErrorCode SpamEOSSetData(SpamEOS eos, void *data)
{
  PetscFunctionBegin;
  eos->data = data;
  PetscFunctionReturn(0);
}

/*@C
  SpamEOSGetMass - The particle mass, from inside an equation of state's functions

  Not collective

  Input Parameter:
. eos - the EOS

  Level: advanced

.seealso: SpamEOSSetFunctions()
@*/
/* The particle mass (kT = m e for the built-in types), from inside an EOS's functions. */
PetscReal SpamEOSGetMass(const struct _p_SpamEOS *eos)
{
  return eos->mass;
}

/*@C
  SpamEOSGetData - The type's parameters (SpamEOSSetData()), from inside an equation of state's functions

  Not collective

  Input Parameter:
. eos - the EOS

  Level: advanced

.seealso: SpamEOSSetData(), SpamEOSSetFunctions()
@*/
void *SpamEOSGetData(const struct _p_SpamEOS *eos)
{
  return eos->data;
}

/* Forget the registered EOS types (SpamFinalizePackage): the next SpamEOSRegisterAll() registers them anew. */
PetscErrorCode SpamEOSFinalizePackage(void)
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListDestroy(&SpamEOSList));
  SpamEOSRegisterAllCalled = PETSC_FALSE;
  PetscFunctionReturn(0);
}
