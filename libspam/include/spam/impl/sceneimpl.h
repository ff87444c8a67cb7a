/* scene/: the scene registry, one builder per file, and what they share (adding particles, reproducible random
   numbers). */
#ifndef SPAM_SCENEIMPL_H
#define SPAM_SCENEIMPL_H

#include <petscviewer.h>
#include <spam/types.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/stageimpl.h>

typedef struct _SpamSceneOps *SpamSceneOps;
struct _SpamSceneOps {
  PetscErrorCode (*setfromoptions)(SpamSim, PetscOptionItems *);
  PetscErrorCode (*build)(SpamSim); /* adds this rank's particles to the swarm */
  PetscErrorCode (*view)(SpamSim, PetscViewer);
  PetscErrorCode (*destroy)(SpamSim);
};

/* The builder of a run's initial state: its type and ops, its own data, and what every scene reads. */
typedef struct _n_SpamScene {
  char                 type[SPAM_NAME_LEN];
  struct _SpamSceneOps ops;
  void                *data;
  SpamParticleData    *given; /* SpamSimSetParticles(): for the particles scene */
  PetscInt             seed;
  PetscReal            e0, kinetic0, perturb;
} SpamScene;

PETSC_INTERN SpamScene     *SpamSimScene(SpamSim);
PETSC_INTERN PetscBool      SpamSimIsSetUp(SpamSim);
PETSC_INTERN PetscErrorCode SpamSceneInitialize(SpamSim);
PETSC_INTERN PetscErrorCode SpamSceneSetFromOptions(SpamSim, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SpamSceneSetFromOptionsBuilder(SpamSim, PetscOptionItems *, PetscBool *);
PETSC_INTERN PetscErrorCode SpamSceneDestroy(SpamSim);

PETSC_INTERN PetscErrorCode    SpamSceneCreate_Particles(SpamSim);
PETSC_INTERN PetscErrorCode    SpamSceneRegisterAll(void);
PETSC_EXTERN PetscFunctionList SpamSceneList;
PETSC_EXTERN PetscErrorCode    SpamSceneRegister(const char[], PetscErrorCode (*)(SpamSim));
PETSC_INTERN PetscErrorCode    SpamSceneFinalizePackage(void);
PETSC_INTERN PetscErrorCode    SpamSceneCreate_Lattice(SpamSim);
PETSC_INTERN PetscErrorCode    SpamSceneCreate_Channel(SpamSim);
PETSC_INTERN PetscErrorCode    SpamSceneCreate_Tube(SpamSim);
PETSC_INTERN PetscReal         SpamRandomUniform(PetscInt64, PetscInt64, PetscInt);
PETSC_INTERN PetscErrorCode    SpamSimAddParticles(SpamSim, PetscInt, const PetscReal[], const PetscInt[], const PetscInt[], const PetscInt[]);

#endif
