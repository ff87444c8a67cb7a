/* The pair-potential registry. */
#include <spam/impl/potentialimpl.h>
#include <spam/impl/utilimpl.h>

PetscFunctionList SpamPotentialList              = NULL;
static PetscBool  SpamPotentialRegisterAllCalled = PETSC_FALSE;

/*@C
  SpamPotentialRegister - Adds a pair potential, selectable as -spam_potential name

  Not collective

  Input Parameters:
+ name - the potential's name
- create - fills the potential, for a type from outside the library with SpamPotentialSetFunction()

  Level: advanced

.seealso: SpamPotentialSetFunction()
@*/
PetscErrorCode SpamPotentialRegister(const char name[], PetscErrorCode (*create)(SpamPotential))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SpamPotentialList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialRegisterAll(void)
{
  PetscFunctionBegin;
  if (SpamPotentialRegisterAllCalled) PetscFunctionReturn(0);
  SpamPotentialRegisterAllCalled = PETSC_TRUE;
  PetscCall(SpamPotentialRegister("kernel", SpamPotentialCreate_Kernel));
  PetscCall(SpamPotentialRegister("quartic", SpamPotentialCreate_Quartic));
  PetscFunctionReturn(0);
}

/* Creates a potential of the given type whose options are named -<prefix><name>; eps = sigma = 1 unless set. */
PetscErrorCode SpamPotentialCreate(const char type[], const char prefix[], SpamPotential *pot)
{
  PetscErrorCode (*create)(SpamPotential);
  SpamPotential p;

  PetscFunctionBegin;
  PetscCall(SpamPotentialRegisterAll());
  PetscCall(PetscFunctionListFind(SpamPotentialList, type, &create));
  if (!create) {
    char names[512];
    PetscCall(SpamRegistryNames(SpamPotentialList, "or", names, sizeof(names)));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown pair potential -spam_potential %s: use %s", type, names);
  }
  PetscCall(PetscNew(&p));
  PetscCall(PetscStrncpy(p->type, type, sizeof(p->type)));
  PetscCall(PetscStrncpy(p->prefix, prefix ? prefix : "", sizeof(p->prefix)));
  p->eps   = 1.0;
  p->sigma = 1.0;
  PetscCall((*create)(p));
  *pot = p;
  PetscFunctionReturn(0);
}

/* Whether the registered potential type has phi'' (SpamPotentialSecondFn), a filter of
   SpamRegistryNamesFiltered(): the messages that list the potentials with a second derivative. */
PetscErrorCode SpamPotentialTypeHasSecond(const char type[], PetscBool *has)
{
  SpamPotential p;

  PetscFunctionBegin;
  PetscCall(SpamPotentialCreate(type, "", &p));
  *has = (PetscBool) !!p->second;
  PetscCall(SpamPotentialDestroy(&p));
  PetscFunctionReturn(0);
}

/* The energy and length scales every potential has, then the type's own parameters; inside the simulation's
   options block. */
PetscErrorCode SpamPotentialSetFromOptions(SpamPotential p, PetscOptionItems *PetscOptionsObject)
{
  char name[128];

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(name, sizeof(name), "-%seps", p->prefix));
  PetscCall(PetscOptionsReal(name, "Energy scale of the pair potential", "SpamPotentialSetFromOptions", p->eps, &p->eps, NULL));
  PetscCall(PetscSNPrintf(name, sizeof(name), "-%ssigma", p->prefix));
  PetscCall(PetscOptionsReal(name, "Length scale (range) of the pair potential", "SpamPotentialSetFromOptions", p->sigma, &p->sigma, NULL));
  if (p->ops.setfromoptions) PetscCall((*p->ops.setfromoptions)(p, PetscOptionsObject));
  PetscFunctionReturn(0);
}

/* Borrows the simulation's weight function and fixes the range. */
PetscErrorCode SpamPotentialSetUp(SpamPotential p, SpamKernel kernel)
{
  PetscFunctionBegin;
  PetscCheck(p->sigma > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The potential range -%ssigma must be positive, got %g", p->prefix, (double)p->sigma);
  PetscCheck(!PetscIsInfOrNanReal(p->eps), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The potential energy scale -%seps must be finite", p->prefix);
  p->kernel = kernel;
  if (p->ops.setup) PetscCall((*p->ops.setup)(p));
  else p->range = p->range_sigma * p->sigma;
  PetscCheck(p->eval && p->range > 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Pair potential %s has no function or no range: its create function must call SpamPotentialSetFunction()", p->type);
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialDestroy(SpamPotential *pot)
{
  PetscFunctionBegin;
  if (!pot || !*pot) PetscFunctionReturn(0);
  if ((*pot)->ops.destroy) PetscCall((*(*pot)->ops.destroy)(*pot));
  else PetscCall(PetscFree((*pot)->data));
  PetscCall(PetscFree(*pot));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPotentialView(SpamPotential p, PetscViewer viewer)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "pair potential %s, eps = %g, range = %g\n", p->type, (double)p->eps, (double)p->range));
  PetscFunctionReturn(0);
}

/*@C
  SpamPotentialSetFunction - Gives a pair potential registered from outside the library its function

  Not collective

  Input Parameters:
+ p     - the potential being created (the argument of the create function given to SpamPotentialRegister())
. eval  - phi(r) and dphi/dr
- range - where phi vanishes, in units of sigma (-spam_potential_sigma)

  Level: advanced

.seealso: SpamPotentialRegister(), SpamPotentialGetEps(), SpamPotentialGetSigma()
@*/
PetscErrorCode SpamPotentialSetFunction(SpamPotential p, SpamPotentialFn eval, PetscReal range)
{
  PetscFunctionBegin;
  PetscCheck(eval && range > 0.0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Potential %s: a function and a positive range are required", p->type);
  p->eval        = eval;
  p->range_sigma = range;
  PetscFunctionReturn(0);
}

/*@C
  SpamPotentialGetEps - The energy scale -spam_potential_eps, from inside a potential's function

  Not collective

  Input Parameter:
. p - the potential

  Level: advanced

.seealso: SpamPotentialSetFunction()
@*/
/* The energy and length scales, from inside a potential's function. */
PetscReal SpamPotentialGetEps(const struct _p_SpamPotential *p)
{
  return p->eps;
}

/*@C
  SpamPotentialGetSigma - The length scale -spam_potential_sigma, from inside a potential's function

  Not collective

  Input Parameter:
. p - the potential

  Level: advanced

.seealso: SpamPotentialSetFunction()
@*/
PetscReal SpamPotentialGetSigma(const struct _p_SpamPotential *p)
{
  return p->sigma;
}

/* Forget the registered potentials (SpamFinalizePackage): the next SpamPotentialRegisterAll() registers them anew. */
PetscErrorCode SpamPotentialFinalizePackage(void)
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListDestroy(&SpamPotentialList));
  SpamPotentialRegisterAllCalled = PETSC_FALSE;
  PetscFunctionReturn(0);
}
