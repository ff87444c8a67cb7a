/* Global state slots (quantities of no particle, integrated by the same TS): a test term registers 7 slots, more
   than one record holds (nstate = 5 in periodic36), with rates k + 1, so that slot k must read (k + 1) t at the
   end, on any number of ranks (the records stay on rank 0 through migration; rank 0 broadcasts their values).
   The particles must not notice: their state is the recorded periodic36 one (-compare FILE). With -checkpoint FILE
   -checkpoint_at K the run writes a checkpoint after step K; a run with -spam_restart FILE continues from it, and the
   slots must read (k + 1) t all the same: the carrier records travel in the checkpoint. */
#include <spam/impl/simimpl.h>
#include "state_compare.h"

static const char help[] = "Global state slots.\n";

#define NSLOT 7

typedef struct {
  PetscInt index[NSLOT];
} Clock;

static PetscErrorCode ClockSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  Clock *c = (Clock *)term->data;
  char   name[32];

  PetscFunctionBeginUser;
  *active = PETSC_TRUE;
  for (PetscInt k = 0; k < NSLOT; k++) {
    PetscCall(PetscSNPrintf(name, sizeof(name), "clock%" PetscInt_FMT, k));
    PetscCall(SpamSimRegisterGlobalSlot(sim, name, &c->index[k]));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode ClockGlobal(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscReal gdot[])
{
  Clock *c = (Clock *)term->data;

  PetscFunctionBeginUser;
  (void)model;
  (void)st;
  for (PetscInt k = 0; k < NSLOT; k++) gdot[c->index[k]] = (PetscReal)(k + 1);
  PetscFunctionReturn(0);
}

static PetscErrorCode CreateClock(SpamTerm term)
{
  Clock *c;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&c));
  term->data       = c;
  term->ops.setup  = ClockSetUp;
  term->ops.global = ClockGlobal;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  SpamSim   sim;
  PetscInt  steps = 100, at = -1, step0;
  PetscReal t, worst        = 0.0;
  char      cfile[PETSC_MAX_PATH_LEN] = "", ckpt[PETSC_MAX_PATH_LEN] = "";

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-compare", cfile, sizeof(cfile), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-checkpoint", ckpt, sizeof(ckpt), NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-checkpoint_at", &at, NULL));
  PetscCall(SpamTermRegister("testclock", CreateClock));
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimGetStepNumber(sim, &step0)); /* 0, or the checkpoint's step after -spam_restart */
  if (ckpt[0] && at > step0) {
    PetscCall(SpamSimStep(sim, at - step0));
    PetscCall(SpamSimCheckpoint(sim, ckpt));
    step0 = at;
  }
  PetscCall(SpamSimStep(sim, steps - step0));
  PetscCall(StateCompare(sim, steps, cfile, 1e-10, PETSC_FALSE));
  PetscCall(SpamSimSolve(sim)); /* no further steps (-ts_max_steps = steps): the figures */
  PetscCall(SpamSimGetTime(sim, &t));
  for (PetscInt k = 0; k < NSLOT; k++) {
    char      name[64];
    PetscReal v;
    PetscBool found;
    PetscCall(PetscSNPrintf(name, sizeof(name), "global_clock%" PetscInt_FMT, k));
    PetscCall(SpamSimGetFigure(sim, name, &v, &found));
    PetscCheck(found, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "No figure %s", name);
    PetscCall(PetscInfo(NULL, "%s = %g, expected %g\n", name, (double)v, (double)((k + 1) * t)));
    worst = PetscMax(worst, PetscAbsReal(v - (k + 1) * t) / ((k + 1) * t));
  }
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%d global slots after t = %g: largest relative error of (k + 1) t %.2e\n", NSLOT, (double)t, (double)worst));
  PetscCheck(worst <= 1e-12, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "The global slots were not integrated: error %.3e", (double)worst);
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
