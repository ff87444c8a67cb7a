/* The term registry: each physics term is one file whose create function fills its ops (termimpl.h). The
   simulation instantiates every registered term, in registration order, and keeps those whose setup says
   they act in the run; that order is the order of their per-particle parts. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>
#include <spam/impl/utilimpl.h>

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
  PetscCall(SpamTermRegister("thermostat", SpamTermCreate_Thermostat)); /* last: it balances the others' forces */
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate(const char name[], SpamTerm *term)
{
  PetscErrorCode (*create)(SpamTerm);
  SpamTerm t;

  PetscFunctionBegin;
  PetscCall(SpamTermRegisterAll());
  PetscCall(PetscFunctionListFind(SpamTermList, name, &create));
  if (!create) {
    char names[512];
    PetscCall(SpamRegistryNames(SpamTermList, "and", names, sizeof(names)));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown term %s: the registered terms are %s", name, names);
  }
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

/* A per-particle field of pass 1 that a term computes (its density op) and needs on ghosts: a slot of the aux
   record, refreshed with it. Called from a term's setup, before the work arrays exist; registering a name twice
   returns the same slot. */
PetscErrorCode SpamSimRegisterGhostField(SpamSim sim, const char name[], PetscInt *offset)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  PetscBool      same;

  PetscFunctionBegin;
  PetscCheck(!particles->nalloc, PetscObjectComm((PetscObject)sim), PETSC_ERR_ORDER, "Ghost field %s registered after the work arrays were laid out: register it in the term's setup", name);
  for (PetscInt k = 0; k < model->nxaux; k++) {
    PetscCall(PetscStrcmp(model->xaux_names[k], name, &same));
    if (same) {
      *offset = k;
      PetscFunctionReturn(0);
    }
  }
  PetscCheck(model->nxaux < SPAM_MAX_AUX, PetscObjectComm((PetscObject)sim), PETSC_ERR_SUP, "More than %d ghost fields", SPAM_MAX_AUX);
  PetscCall(PetscStrncpy(model->xaux_names[model->nxaux], name, sizeof(model->xaux_names[0])));
  *offset = model->nxaux++;
  PetscFunctionReturn(0);
}

/* Before the terms' setups, which register the global slots again. */
PetscErrorCode SpamTermsClearGlobalSlots(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);

  PetscFunctionBegin;
  particles->nglobal_slots = 0;
  PetscFunctionReturn(0);
}

/* A state slot of no particle (a thermostat's friction), integrated by the TS with the rest: called from a
   term's setup; its value at a stage is the stage's gslot[index] on every rank, its rate the term's global op. */
PetscErrorCode SpamSimRegisterGlobalSlot(SpamSim sim, const char name[], PetscInt *index)
{
  SpamParticles *particles = SpamSimParticles(sim);
  PetscBool      same;

  PetscFunctionBegin;
  PetscCheck(!particles->nalloc, PetscObjectComm((PetscObject)sim), PETSC_ERR_ORDER, "Global slot %s registered after the state was laid out: register it in the term's setup", name);
  for (PetscInt k = 0; k < particles->nglobal_slots; k++) {
    PetscCall(PetscStrcmp(particles->global_names[k], name, &same));
    if (same) {
      *index = k;
      PetscFunctionReturn(0);
    }
  }
  PetscCheck(particles->nglobal_slots < SPAM_MAX_GLOBAL, PetscObjectComm((PetscObject)sim), PETSC_ERR_SUP, "More than %d global slots", SPAM_MAX_GLOBAL);
  PetscCall(PetscStrncpy(particles->global_names[particles->nglobal_slots], name, sizeof(particles->global_names[0])));
  *index = particles->nglobal_slots++;
  PetscFunctionReturn(0);
}

/* The ops.jvp of a term whose linearisation lies wholly in the linearised pair passes, or that has none (a
   uniform body force): nothing per particle. */
PetscErrorCode SpamTermJVPInPairs(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscInt K, const PetscReal dtan[], PetscReal drate[])
{
  PetscFunctionBegin;
  (void)term;
  (void)model;
  (void)st;
  (void)K;
  (void)dtan;
  (void)drate;
  PetscFunctionReturn(0);
}

/* The model being built, for a term's setfromoptions, setup and view (which take the simulation): a term file needs
   no _p_SpamSim. */
SpamModel *SpamTermModel(SpamSim sim)
{
  SpamModel *model = SpamSimModel(sim);
  return model;
}
