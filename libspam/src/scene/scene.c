/* The scene registry, and what every scene builder shares: adding particles, reproducible random numbers. */
#include <spam/impl/simimpl.h>

PetscFunctionList SpamSceneList              = NULL;
static PetscBool  SpamSceneRegisterAllCalled = PETSC_FALSE;

/*@C
  SpamSceneRegister - Adds a scene builder, selectable as -spam_scene name

  Not collective

  Input Parameters:
+ name - the scene's name
- create - sets the simulation's scene ops (options, build, view, destroy)

  Level: advanced

.seealso: SpamSimSetFromOptions()
@*/
PetscErrorCode SpamSceneRegister(const char name[], PetscErrorCode (*create)(SpamSim))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SpamSceneList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSceneRegisterAll(void)
{
  PetscFunctionBegin;
  if (SpamSceneRegisterAllCalled) PetscFunctionReturn(0);
  SpamSceneRegisterAllCalled = PETSC_TRUE;
  PetscCall(SpamSceneRegister("lattice", SpamSceneCreate_Lattice));
  PetscCall(SpamSceneRegister("channel", SpamSceneCreate_Channel));
  PetscCall(SpamSceneRegister("tube", SpamSceneCreate_Tube));
  PetscCall(SpamSceneRegister("particles", SpamSceneCreate_Particles));
  PetscFunctionReturn(0);
}

/* A counter-based generator (splitmix64 of seed, particle id and component): the same numbers for a
   particle whatever the number of ranks. Uniform on [0, 1). */
PetscReal SpamRandomUniform(PetscInt64 seed, PetscInt64 id, PetscInt comp)
{
  unsigned long long z = (unsigned long long)seed * 0x9E3779B97F4A7C15ULL + (unsigned long long)id * 0xBF58476D1CE4E5B9ULL + (unsigned long long)comp * 0x94D049BB133111EBULL;

  for (int k = 0; k < 2; k++) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z = z ^ (z >> 31);
  }
  return (PetscReal)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* Append n particles to this rank's swarm: records u (stride nvar), ids and types. */
/* group[] (may be NULL: all 0) tells which wall a wall particle belongs to. */
PetscErrorCode SpamSimAddParticles(SpamSim sim, PetscInt n, const PetscReal u[], const PetscInt id[], const PetscInt type[], const PetscInt group[])
{
  PetscInt   nold, bs, *fid, *ftype, *fgroup;
  PetscReal *fu;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sim->swarm, &nold));
  PetscCall(DMSwarmAddNPoints(sim->swarm, n));
  PetscCall(DMSwarmGetField(sim->swarm, "u", &bs, NULL, (void **)&fu));
  PetscCall(DMSwarmGetField(sim->swarm, "id", NULL, NULL, (void **)&fid));
  PetscCall(DMSwarmGetField(sim->swarm, "type", NULL, NULL, (void **)&ftype));
  PetscCall(DMSwarmGetField(sim->swarm, "group", NULL, NULL, (void **)&fgroup));
  for (PetscInt p = 0; p < n; p++) {
    for (PetscInt k = 0; k < bs; k++) fu[(nold + p) * bs + k] = k < sim->nvar ? u[p * sim->nvar + k] : 0.0;
    fid[nold + p]    = id[p];
    ftype[nold + p]  = type[p];
    fgroup[nold + p] = group ? group[p] : 0;
  }
  PetscCall(DMSwarmRestoreField(sim->swarm, "group", NULL, NULL, (void **)&fgroup));
  PetscCall(DMSwarmRestoreField(sim->swarm, "type", NULL, NULL, (void **)&ftype));
  PetscCall(DMSwarmRestoreField(sim->swarm, "id", NULL, NULL, (void **)&fid));
  PetscCall(DMSwarmRestoreField(sim->swarm, "u", &bs, NULL, (void **)&fu));
  PetscFunctionReturn(0);
}

/* Forget the registered scenes (SpamFinalizePackage): the next SpamSceneRegisterAll() registers them anew. */
PetscErrorCode SpamSceneFinalizePackage(void)
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListDestroy(&SpamSceneList));
  SpamSceneRegisterAllCalled = PETSC_FALSE;
  PetscFunctionReturn(0);
}
