/* spam: smoothed-particle applied mechanics and molecular dynamics on PETSc.
   The public API: an opaque simulation object with the PETSc lifecycle. */
#ifndef SPAM_H
#define SPAM_H

#include <petscts.h>
#include <petscdmswarm.h>
#include <spam/types.h>

#define SPAM_VERSION_MAJOR 0
#define SPAM_VERSION_MINOR 1

/* Particle types: every pair loop looks at both members' types. */
typedef enum {
  SPAM_TYPE_FLUID = 0, /* smoothed particle: density, pressure, internal energy */
  SPAM_TYPE_ATOM  = 1, /* MD atom: pair potential with every neighbour */
  SPAM_TYPE_WALL  = 2  /* boundary particle: prescribed velocity and energy */
} SpamParticleType;

/* Totals over all ranks at the current state. */
typedef struct {
  PetscReal kinetic;     /* sum m v^2 / 2 */
  PetscReal internal;    /* sum m e (smoothed particles) */
  PetscReal potential;   /* sum phi over pairs with an atom */
  PetscReal total;       /* kinetic + internal + potential */
  PetscReal momentum[3]; /* sum m v */
} SpamEnergies;

PETSC_EXTERN PetscClassId SPAM_SIM_CLASSID;

PETSC_EXTERN PetscErrorCode SpamInitializePackage(void);
PETSC_EXTERN PetscErrorCode SpamFinalizePackage(void);

/* Options files (includes relative to the including file, duplicates and cycles as errors) and options nothing read */
PETSC_EXTERN PetscErrorCode SpamInitialize(int *, char ***, const char[], const char[]);
PETSC_EXTERN PetscErrorCode SpamOptionsInsertFile(PetscOptions, const char[]);
PETSC_EXTERN PetscErrorCode SpamOptionsCopy(PetscOptions, PetscOptions);
PETSC_EXTERN PetscErrorCode SpamOptionsCheckFinite(MPI_Comm, PetscOptions);
PETSC_EXTERN PetscErrorCode SpamOptionsCheckUnused(MPI_Comm, PetscOptions, PetscInt, const char *const[], PetscBool);
PETSC_EXTERN PetscErrorCode SpamOptionsErrorMessage(PetscOptions, const char[], char[], size_t);
PETSC_EXTERN PetscErrorCode SpamOptionClassesView(PetscViewer);

PETSC_EXTERN PetscErrorCode SpamSimCreate(MPI_Comm, SpamSim *);
PETSC_EXTERN PetscErrorCode SpamSimSetOptionsPrefix(SpamSim, const char[]);
PETSC_EXTERN PetscErrorCode SpamSimSetFromOptions(SpamSim);
PETSC_EXTERN PetscErrorCode SpamSimSetCheckUnused(SpamSim, PetscInt, const char *const[], PetscBool);
PETSC_EXTERN PetscErrorCode SpamSimSetUp(SpamSim);
PETSC_EXTERN PetscErrorCode SpamSimSolve(SpamSim);
PETSC_EXTERN PetscErrorCode SpamSimStep(SpamSim, PetscInt);
/* Clean stops on SIGINT/SIGTERM at the end of a step (the CLI and Python's solve()/run() install the handler) */
PETSC_EXTERN PetscErrorCode SpamSignalsPush(void);
PETSC_EXTERN PetscErrorCode SpamSignalsPop(void);
PETSC_EXTERN PetscErrorCode SpamSimGetStopSignal(SpamSim, PetscInt *, PetscInt *);
PETSC_EXTERN PetscErrorCode SpamSimSetParticles(SpamSim, PetscInt, PetscInt, const PetscReal[], const PetscReal[], const PetscReal[], const PetscInt[], const PetscInt[], const PetscInt[]);
PETSC_EXTERN PetscErrorCode SpamSimSetState(SpamSim, PetscInt, const PetscInt[], const PetscReal[], const PetscReal[], const PetscReal[]);
PETSC_EXTERN PetscErrorCode SpamSimView(SpamSim, PetscViewer);
PETSC_EXTERN PetscErrorCode SpamSimDestroy(SpamSim *);

/* Access */
PETSC_EXTERN PetscErrorCode SpamSimGetTS(SpamSim, TS *);
PETSC_EXTERN PetscErrorCode SpamSimGetSwarm(SpamSim, DM *);
PETSC_EXTERN PetscErrorCode SpamSimGetSolution(SpamSim, Vec *);
PETSC_EXTERN PetscErrorCode SpamSimGetDimension(SpamSim, PetscInt *);
PETSC_EXTERN PetscErrorCode SpamSimGetLocalSize(SpamSim, PetscInt *);
PETSC_EXTERN PetscErrorCode SpamSimGetGlobalSize(SpamSim, PetscInt *);
PETSC_EXTERN PetscErrorCode SpamSimGetTime(SpamSim, PetscReal *);
PETSC_EXTERN PetscErrorCode SpamSimGetStepNumber(SpamSim, PetscInt *);
PETSC_EXTERN PetscErrorCode SpamSimGetEnergies(SpamSim, SpamEnergies *);
PETSC_EXTERN PetscErrorCode SpamSimGetBox(SpamSim, PetscReal[], PetscReal[]);
PETSC_EXTERN PetscErrorCode SpamSimGetPeriodic(SpamSim, PetscBool[]);
PETSC_EXTERN PetscErrorCode SpamSimGetGridFields(SpamSim, const PetscInt[], PetscReal[], PetscReal[]);
PETSC_EXTERN PetscErrorCode SpamSimGetCost(SpamSim, PetscReal *, PetscInt64 *, PetscInt64 *);

/* Borrowed views of the owned particles (valid until the next step or rebuild).
   The state of particle p is u[p*stride + ...]: positions (dim), velocities (dim), e. */
PETSC_EXTERN PetscErrorCode SpamSimGetStateArray(SpamSim, const PetscReal **, PetscInt *);
PETSC_EXTERN PetscErrorCode SpamSimRestoreStateArray(SpamSim, const PetscReal **);
PETSC_EXTERN PetscErrorCode SpamSimGetDensity(SpamSim, const PetscReal **);
PETSC_EXTERN PetscErrorCode SpamSimGetParticleIds(SpamSim, const PetscInt **);
PETSC_EXTERN PetscErrorCode SpamSimGetParticleTypes(SpamSim, const PetscInt **);

/* Figures of the run (named in snake_case): numbers, lists of numbers or strings. SpamSimGetFigure finds numbers;
   a figure not yet known, or not a number, is reported as not found. */
PETSC_EXTERN PetscErrorCode SpamSimGetFigure(SpamSim, const char[], PetscReal *, PetscBool *);
PETSC_EXTERN PetscErrorCode SpamSimSetFigure(SpamSim, const char[], PetscReal);
PETSC_EXTERN PetscErrorCode SpamSimSetFigureList(SpamSim, const char[], PetscInt, const PetscReal[]);
PETSC_EXTERN PetscErrorCode SpamSimSetFigureString(SpamSim, const char[], const char[]);
PETSC_EXTERN PetscErrorCode SpamSimWriteSummary(SpamSim, const char[]);
PETSC_EXTERN PetscErrorCode SpamSimGetSummary(SpamSim, char **);
PETSC_EXTERN PetscErrorCode SpamSimWrite(SpamSim, const char[]);
PETSC_EXTERN PetscErrorCode SpamSimCheckpoint(SpamSim, const char[]);
PETSC_EXTERN PetscErrorCode SpamSimViewFigures(SpamSim, PetscViewer);
PETSC_EXTERN PetscErrorCode SpamSimGetUnstable(SpamSim, PetscBool *, PetscInt *, PetscInt *, const char **, PetscReal *, const char **);

/* Registries: a new weight function, equation of state, pair potential or scene is a create function and one
   registration call, before the first SpamSimSetFromOptions() that names it. The create function of a kernel,
   EOS or potential fills the new object through the setters below. */
PETSC_EXTERN PetscErrorCode SpamKernelRegister(const char[], PetscErrorCode (*)(SpamKernel));
PETSC_EXTERN PetscErrorCode SpamEOSRegister(const char[], PetscErrorCode (*)(SpamEOS));
PETSC_EXTERN PetscErrorCode SpamPotentialRegister(const char[], PetscErrorCode (*)(SpamPotential));
PETSC_EXTERN PetscErrorCode SpamSceneRegister(const char[], PetscErrorCode (*)(SpamSim));
PETSC_EXTERN PetscErrorCode SpamTermRegister(const char[], PetscErrorCode (*)(SpamTerm));

PETSC_EXTERN PetscErrorCode SpamKernelSetShape(SpamKernel, SpamKernelShapeFn, const PetscReal[]);
PETSC_EXTERN PetscErrorCode SpamEOSSetFunctions(SpamEOS, SpamEOSStateFn, SpamEOSDerivativesFn, SpamEOSEnergyFn, PetscBool);
PETSC_EXTERN PetscErrorCode SpamEOSSetSound(SpamEOS, SpamEOSSoundFn);
PETSC_EXTERN PetscErrorCode SpamEOSSetData(SpamEOS, void *);
PETSC_EXTERN PetscReal      SpamEOSGetMass(const struct _p_SpamEOS *);
PETSC_EXTERN void          *SpamEOSGetData(const struct _p_SpamEOS *);
PETSC_EXTERN PetscErrorCode SpamPotentialSetFunction(SpamPotential, SpamPotentialFn, PetscReal);
PETSC_EXTERN PetscReal      SpamPotentialGetEps(const struct _p_SpamPotential *);
PETSC_EXTERN PetscReal      SpamPotentialGetSigma(const struct _p_SpamPotential *);

/* Two runs in lockstep: the twin's separation from the main run is recorded each step. */
PETSC_EXTERN PetscErrorCode SpamSimCompare(SpamSim, SpamSim, PetscReal *, PetscReal *);

#endif
