/* scene/: the scene registry, one builder per file, and what they share (adding particles, reproducible random
   numbers). */
#ifndef SPAM_SCENEIMPL_H
#define SPAM_SCENEIMPL_H

#include <petscviewer.h>
#include <spam/types.h>

typedef struct _SpamSceneOps *SpamSceneOps;
struct _SpamSceneOps {
  PetscErrorCode (*setfromoptions)(SpamSim, PetscOptionItems *);
  PetscErrorCode (*build)(SpamSim); /* adds this rank's particles to the swarm */
  PetscErrorCode (*view)(SpamSim, PetscViewer);
  PetscErrorCode (*destroy)(SpamSim);
};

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
