/* Package registration: the SpamSim class, log events and the registries. */
#include <spam/impl/kernelimpl.h>
#include <spam/impl/eosimpl.h>
#include <spam/impl/potentialimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/layoutimpl.h>
#include <spam/impl/sceneimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/parallelimpl.h>

PetscClassId  SPAM_SIM_CLASSID;
PetscLogEvent SPAM_Migrate, SPAM_HaloBuild, SPAM_NeighborBuild, SPAM_GhostRefresh;
PetscLogEvent SPAM_PassDensity, SPAM_PassGradients, SPAM_PassRates, SPAM_RHSEval, SPAM_Observe, SPAM_Output, SPAM_PairTable;

static PetscBool SpamPackageInitialized = PETSC_FALSE;

/*@C
  SpamFinalizePackage - Empties spam's registries (kernels, EOS, potentials, scenes, terms); called by PetscFinalize()

  Not collective

  Level: developer

  Note: types registered by the user must be registered again after a later SpamInitializePackage().

.seealso: SpamInitializePackage()
@*/
PetscErrorCode SpamFinalizePackage(void)
{
  PetscFunctionBegin;
  /* the registries, emptied and marked unregistered, so that SpamInitializePackage() fills them again */
  PetscCall(SpamKernelFinalizePackage());
  PetscCall(SpamEOSFinalizePackage());
  PetscCall(SpamPotentialFinalizePackage());
  PetscCall(SpamSceneFinalizePackage());
  PetscCall(SpamTermFinalizePackage());
  SpamPackageInitialized = PETSC_FALSE;
  PetscFunctionReturn(0);
}

/*@C
  SpamInitializePackage - Registers the SpamSim class, its log events, the built-in types and spam's TS types

  Not collective

  Level: developer

.seealso: SpamFinalizePackage()
@*/
PetscErrorCode SpamInitializePackage(void)
{
  PetscFunctionBegin;
  if (SpamPackageInitialized) PetscFunctionReturn(0);
  SpamPackageInitialized = PETSC_TRUE;
  PetscCall(PetscClassIdRegister("SpamSim", &SPAM_SIM_CLASSID));
  PetscCall(PetscLogEventRegister("SpamMigrate", SPAM_SIM_CLASSID, &SPAM_Migrate));
  PetscCall(PetscLogEventRegister("SpamHaloBuild", SPAM_SIM_CLASSID, &SPAM_HaloBuild));
  PetscCall(PetscLogEventRegister("SpamNbrBuild", SPAM_SIM_CLASSID, &SPAM_NeighborBuild));
  PetscCall(PetscLogEventRegister("SpamGhostRefresh", SPAM_SIM_CLASSID, &SPAM_GhostRefresh));
  PetscCall(PetscLogEventRegister("SpamRHS", SPAM_SIM_CLASSID, &SPAM_RHSEval));
  PetscCall(PetscLogEventRegister("SpamPairTable", SPAM_SIM_CLASSID, &SPAM_PairTable));
  PetscCall(PetscLogEventRegister("SpamPass1Density", SPAM_SIM_CLASSID, &SPAM_PassDensity));
  PetscCall(PetscLogEventRegister("SpamPass2Grad", SPAM_SIM_CLASSID, &SPAM_PassGradients));
  PetscCall(PetscLogEventRegister("SpamPass3Rates", SPAM_SIM_CLASSID, &SPAM_PassRates));
  PetscCall(PetscLogEventRegister("SpamObserve", SPAM_SIM_CLASSID, &SPAM_Observe));
  PetscCall(PetscLogEventRegister("SpamOutput", SPAM_SIM_CLASSID, &SPAM_Output));
  PetscCall(SpamKernelRegisterAll());
  PetscCall(SpamEOSRegisterAll());
  PetscCall(SpamPotentialRegisterAll());
  PetscCall(SpamSceneRegisterAll());
  PetscCall(SpamTermRegisterAll());
  /* spam's TS types, before any TSSetFromOptions: -ts_type leapfrog, -ts_type stoermer4 */
  PetscCall(TSRegister("leapfrog", SpamTSCreate_Leapfrog));
  PetscCall(TSRegister("stoermer4", SpamTSCreate_Stoermer4));
  PetscCall(PetscRegisterFinalize(SpamFinalizePackage));
  PetscFunctionReturn(0);
}
