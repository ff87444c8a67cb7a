/* The scene registry, and what every scene builder shares: adding particles, reproducible random numbers. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/sceneimpl.h>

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

/* The defaults, at SpamSimCreate. */
PetscErrorCode SpamSceneInitialize(SpamSim sim)
{
  SpamScene     *scene     = SpamSimScene(sim);
  SpamParticles *particles = SpamSimParticles(sim);

  PetscFunctionBegin;
  for (PetscInt d = 0; d < SPAM_MAX_DIM; d++) particles->periodic[d] = PETSC_TRUE; /* the box, until a scene sets it */
  PetscCall(PetscStrncpy(scene->type, "lattice", SPAM_NAME_LEN));
  scene->seed     = 1;
  scene->e0       = 1.0;
  scene->kinetic0 = 1.0;
  scene->perturb  = 0.0;
  PetscFunctionReturn(0);
}

/* Inside the simulation's options block: which scene, and what every scene reads. */
PetscErrorCode SpamSceneSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamScene *scene = SpamSimScene(sim);

  PetscFunctionBegin;
  PetscCall(PetscOptionsFList("-spam_scene", "Scene builder", "SpamSceneRegister", SpamSceneList, scene->type, scene->type, SPAM_NAME_LEN, NULL));
  PetscCall(PetscOptionsInt("-spam_seed", "Seed of the random start: initial velocities and a scene's jitter", "SpamSimSetFromOptions", scene->seed, &scene->seed, NULL));
  PetscCall(PetscOptionsReal("-spam_e0", "Initial specific internal energy e of each smoothed particle", "SpamSimSetFromOptions", scene->e0, &scene->e0, NULL));
  PetscCall(PetscOptionsReal("-spam_kinetic_energy", "Initial total kinetic energy", "SpamSimSetFromOptions", scene->kinetic0, &scene->kinetic0, NULL));
  PetscCall(PetscOptionsReal("-spam_perturb", "Offset added to the x coordinate of particle 0", "SpamSimSetFromOptions", scene->perturb, &scene->perturb, NULL));
  PetscCheck(scene->e0 >= 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "The internal energy -spam_e0 must not be negative, got %g", (double)scene->e0);
  PetscCheck(scene->kinetic0 >= 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "The kinetic energy -spam_kinetic_energy must not be negative, got %g", (double)scene->kinetic0);
  PetscFunctionReturn(0);
}

/* Last in the simulation's options block (the scene may read what the terms set): the builder of the scene named,
   which reads its own options; known is false for a name no scene is registered under. */
PetscErrorCode SpamSceneSetFromOptionsBuilder(SpamSim sim, PetscOptionItems *PetscOptionsObject, PetscBool *known)
{
  SpamScene *scene                        = SpamSimScene(sim);
  PetscErrorCode (*scene_create)(SpamSim) = NULL;

  PetscFunctionBegin;
  PetscCall(PetscFunctionListFind(SpamSceneList, scene->type, &scene_create));
  *known = scene_create ? PETSC_TRUE : PETSC_FALSE;
  if (!scene_create) PetscFunctionReturn(0);
  if (scene->ops.destroy) PetscCall((*scene->ops.destroy)(sim));
  PetscCall(SpamModelSetWalls(sim, PETSC_FALSE));
  PetscCall(PetscMemzero(&scene->ops, sizeof(scene->ops)));
  PetscCall((*scene_create)(sim));
  PetscCall(PetscObjectChangeTypeName((PetscObject)sim, scene->type));
  if (scene->ops.setfromoptions) PetscCall((*scene->ops.setfromoptions)(sim, PetscOptionsObject));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSceneDestroy(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);

  PetscFunctionBegin;
  if (scene->ops.destroy) PetscCall((*scene->ops.destroy)(sim));
  PetscCall(PetscMemzero(&scene->ops, sizeof(scene->ops)));
  PetscCall(SpamParticleDataDestroy(&scene->given));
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
  SpamParticles *particles = SpamSimParticles(sim);
  PetscInt       nold, bs, *fid, *ftype, *fgroup;
  PetscReal     *fu;

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(particles->swarm, &nold));
  PetscCall(DMSwarmAddNPoints(particles->swarm, n));
  PetscCall(DMSwarmGetField(particles->swarm, "u", &bs, NULL, (void **)&fu));
  PetscCall(DMSwarmGetField(particles->swarm, "id", NULL, NULL, (void **)&fid));
  PetscCall(DMSwarmGetField(particles->swarm, "type", NULL, NULL, (void **)&ftype));
  PetscCall(DMSwarmGetField(particles->swarm, "group", NULL, NULL, (void **)&fgroup));
  for (PetscInt p = 0; p < n; p++) {
    for (PetscInt k = 0; k < bs; k++) fu[(nold + p) * bs + k] = k < particles->nvar ? u[p * particles->nvar + k] : 0.0;
    fid[nold + p]    = id[p];
    ftype[nold + p]  = type[p];
    fgroup[nold + p] = group ? group[p] : 0;
  }
  PetscCall(DMSwarmRestoreField(particles->swarm, "group", NULL, NULL, (void **)&fgroup));
  PetscCall(DMSwarmRestoreField(particles->swarm, "type", NULL, NULL, (void **)&ftype));
  PetscCall(DMSwarmRestoreField(particles->swarm, "id", NULL, NULL, (void **)&fid));
  PetscCall(DMSwarmRestoreField(particles->swarm, "u", &bs, NULL, (void **)&fu));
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
