/* The equation-of-state registry. */
#include <spam/impl/eosimpl.h>

PetscFunctionList SpamEOSList              = NULL;
static PetscBool  SpamEOSRegisterAllCalled = PETSC_FALSE;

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
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSCreate(const char type[], PetscReal mass, SpamEOS *eos)
{
  PetscErrorCode (*create)(SpamEOS);
  SpamEOS e;

  PetscFunctionBegin;
  PetscCall(SpamEOSRegisterAll());
  PetscCall(PetscFunctionListFind(SpamEOSList, type, &create));
  PetscCheck(create, PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown equation of state -spam_eos %s: use ideal, isentropic or rho2m1", type);
  PetscCheck(mass > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The particle mass -spam_mass must be positive, got %g", (double)mass);
  PetscCall(PetscNew(&e));
  PetscCall(PetscStrncpy(e->type, type, sizeof(e->type)));
  e->mass = mass;
  PetscCall((*create)(e));
  *eos = e;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSDestroy(SpamEOS *eos)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(*eos));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamEOSView(SpamEOS eos, PetscViewer viewer)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "equation of state %s%s\n", eos->type, eos->energy_dependent ? " (pressure depends on e)" : " (pressure independent of e)"));
  PetscFunctionReturn(0);
}
