/* The term registry: each physics term is one file whose create function fills its ops (termimpl.h). The
   simulation instantiates every registered term, in registration order, and keeps those whose setup says
   they act in the run; that order is the order of their per-particle parts. */
#include <spam/impl/termimpl.h>

PetscFunctionList SpamTermList              = NULL;
static PetscBool  SpamTermRegisterAllCalled = PETSC_FALSE;

/*@C
  SpamTermRegister - Adds a physics term; every simulation instantiates it and asks its setup whether it acts

  Not collective

  Input Parameters:
+ name   - the term's name
- create - fills the term's ops (setfromoptions, setup, particle, energy, view, destroy)

  Level: advanced
@*/
PetscErrorCode SpamTermRegister(const char name[], PetscErrorCode (*create)(SpamTerm))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SpamTermList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermRegisterAll(void)
{
  PetscFunctionBegin;
  if (SpamTermRegisterAllCalled) PetscFunctionReturn(0);
  SpamTermRegisterAllCalled = PETSC_TRUE;
  PetscCall(SpamTermRegister("euler", SpamTermCreate_Euler));
  PetscCall(SpamTermRegister("transport", SpamTermCreate_Transport));
  PetscCall(SpamTermRegister("artvisc", SpamTermCreate_ArtVisc));
  PetscCall(SpamTermRegister("md", SpamTermCreate_MD));
  PetscCall(SpamTermRegister("walls", SpamTermCreate_Walls));
  PetscCall(SpamTermRegister("gravity", SpamTermCreate_Gravity));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate(const char name[], SpamTerm *term)
{
  PetscErrorCode (*create)(SpamTerm);
  SpamTerm t;

  PetscFunctionBegin;
  PetscCall(SpamTermRegisterAll());
  PetscCall(PetscFunctionListFind(SpamTermList, name, &create));
  PetscCheck(create, PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown term %s", name);
  PetscCall(PetscNew(&t));
  PetscCall(PetscStrncpy(t->name, name, sizeof(t->name)));
  PetscCall((*create)(t));
  *term = t;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermDestroy(SpamTerm *term)
{
  PetscFunctionBegin;
  if (!term || !*term) PetscFunctionReturn(0);
  if ((*term)->ops.destroy) PetscCall((*(*term)->ops.destroy)(*term));
  else PetscCall(PetscFree((*term)->data));
  PetscCall(PetscFree(*term));
  PetscFunctionReturn(0);
}

/* Forget the registered terms (SpamFinalizePackage): the next SpamTermRegisterAll() registers them anew. */
PetscErrorCode SpamTermFinalizePackage(void)
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListDestroy(&SpamTermList));
  SpamTermRegisterAllCalled = PETSC_FALSE;
  PetscFunctionReturn(0);
}
