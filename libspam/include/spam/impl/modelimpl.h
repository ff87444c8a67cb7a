/* model/: the sequencer of an RHS evaluation (pipeline.c) and of re-neighbouring (rebuild.c), the observables
   at a state, the public accessors. */
#ifndef SPAM_MODELIMPL_H
#define SPAM_MODELIMPL_H

#include <spam.h>
#include <spam/impl/pairsimpl.h>
#include <spam/impl/stageimpl.h>

PETSC_EXTERN PetscLogEvent SPAM_RHSEval, SPAM_Observe, SPAM_Output;

/* The observers' stage and what they compute at an observed state, apart from the RHS's (model/pipeline.c). */
typedef struct _n_SpamObservers {
  PetscInt   cap;
  PetscReal *rec, *rho, *T; /* observers' records (owned and ghosts), owned densities and kT */
  PetscInt   pcap;
  PetscReal *prho, *pu, *pkT, *pvir, *pw2; /* section 10's private densities, smoothed velocities, kT; virial shares */
  SpamStage  stage;                        /* the sweeps' view of rec */
  PetscReal *density;                      /* owned densities handed out by SpamSimGetDensity */
  PetscInt   density_cap;
} SpamObservers;

PETSC_INTERN SpamObservers *SpamSimObservers(SpamSim);

PETSC_INTERN PetscErrorCode SpamSimRHSFunction(TS, PetscReal, Vec, Vec, void *);
PETSC_INTERN PetscErrorCode SpamPipelineRHS(SpamSim, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineLoadOwned(SpamSim, const PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObserveDensity(SpamSim, const PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObserveDensityHalo(SpamSim, const PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObservePotential(SpamSim, const PetscReal[], PetscReal *, PetscReal *);
PETSC_INTERN PetscErrorCode SpamPipelineObserveVirial(SpamSim, const PetscReal[], PetscReal *);
PETSC_INTERN PetscErrorCode SpamPipelineObservePrivate(SpamSim, const PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObserveVirialShares(SpamSim, const PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObservePotentialShares(SpamSim, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObserveExchange(SpamSim, const PetscReal[], void **, SpamPairVisit, void *);
PETSC_INTERN PetscErrorCode SpamPipelineObserveExchangeFree(void **);
PETSC_INTERN PetscErrorCode SpamPipelineJVP(SpamSim, SpamLinearStage *, PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPipelineObserveGrid(SpamSim, const PetscReal[], const PetscInt[], PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamStageInitialize(SpamStage *);
PETSC_INTERN PetscErrorCode SpamPipelineDestroy(SpamSim);
PETSC_INTERN void           SpamPipelineCountRHS(SpamSim);
PETSC_EXTERN PetscErrorCode SpamRebuild(SpamSim);
PETSC_INTERN PetscErrorCode SpamRebuildDestroy(SpamSim);
PETSC_INTERN PetscErrorCode SpamCheckDisplacement(SpamSim, PetscBool *);
PETSC_INTERN PetscErrorCode SpamSkinSetFromOptions(SpamSim, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SpamSkinSetUp(SpamSim);
PETSC_INTERN PetscErrorCode SpamSkinGrow(SpamSim, PetscInt, PetscBool *);
PETSC_INTERN PetscErrorCode SpamSkinAfterStep(SpamSim, PetscInt);
#define SPAM_SKIN_NREC 24
PETSC_INTERN void           SpamSkinSave(const SpamLists *, PetscReal[]);
PETSC_INTERN PetscErrorCode SpamSkinLoad(SpamSim, const PetscReal[], PetscBool);
PETSC_INTERN PetscErrorCode SpamModelInitialize(SpamModel *);
PETSC_INTERN PetscErrorCode SpamModelSetFromOptions(SpamSim, PetscOptionItems *, PetscInt *, PetscBool *, PetscBool *);
PETSC_INTERN PetscErrorCode SpamModelSetFromOptionsEnd(SpamSim, PetscInt, PetscBool, PetscBool);
PETSC_INTERN PetscErrorCode SpamModelSetMass(SpamSim, PetscReal, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SpamModelSetWalls(SpamSim, PetscBool);
PETSC_INTERN PetscErrorCode SpamModelSetUpPhysics(SpamSim);
PETSC_INTERN PetscErrorCode SpamModelSetUpPresent(SpamSim);
PETSC_INTERN PetscErrorCode SpamModelDestroy(SpamSim);
PETSC_INTERN PetscErrorCode SpamModelSetFromOptionsTerms(SpamSim, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SpamMassesSetFromOptions(SpamSim, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SpamMassesSetUp(SpamSim);
PETSC_INTERN PetscReal      SpamMassOfType(SpamSim, PetscInt);
PETSC_INTERN PetscErrorCode SpamTypesSetFromOptions(SpamSim, PetscOptionItems *);
PETSC_INTERN PetscErrorCode SpamTypesSetUp(SpamSim);
PETSC_INTERN PetscReal      SpamTypesMDRange(SpamSim);
PETSC_INTERN PetscBool      SpamTypesContinuumPresent(SpamSim);
PETSC_INTERN PetscErrorCode SpamTypesView(SpamSim, PetscViewer);
PETSC_INTERN PetscErrorCode SpamTypesDestroy(SpamSim);
PETSC_INTERN PetscErrorCode SpamComputeEnergies(SpamSim, const PetscReal[], SpamEnergies *);

#endif
