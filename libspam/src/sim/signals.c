/* Clean stops on SIGINT and SIGTERM. The handler only records the signal (a sig_atomic_t); the step loop
   (SpamSimAdvance) asks every rank once per step, with one small all-reduce, and all stop together after the
   same step: the run then finishes as a whole run does (final checkpoint, last frame, summary), marked stopped.
   Only the CLI and Python's solve()/run() install the handler, and they restore the one they replaced. */
#define _POSIX_C_SOURCE 200809L /* sigaction in C99 */
#include <spam/impl/simimpl.h>
#include <signal.h>
#include <string.h>

static volatile sig_atomic_t spam_signal_caught = 0;
static int                   spam_signal_depth  = 0; /* SpamSignalsPush() minus SpamSignalsPop() */
static struct sigaction      spam_signal_old[2];
static const int             spam_signal_list[2] = {SIGINT, SIGTERM};

static void SpamSignalHandler(int sig)
{
  spam_signal_caught = (sig_atomic_t)sig; /* nothing else is safe here */
}

/*@C
  SpamSignalsPush - Installs spam's handler for SIGINT and SIGTERM: a run then stops cleanly at the end of the step
  in which the signal came, on every rank (the final checkpoint when -spam_checkpoint is set, the last output frame,
  the summary with "stopped": "SIGTERM at step N"), and SpamSimGetStopSignal() says so

  Not Collective, but every rank of a run must call it (the ranks then agree once per step)

  Notes:
  Calls nest; the first installs the handler, the matching SpamSignalsPop() restores the handlers it replaced.
  A signal that arrives while no run is stepping stops the next one before its first step.

  Level: intermediate

.seealso: SpamSignalsPop(), SpamSimGetStopSignal(), SpamSimSolve()
@*/
PetscErrorCode SpamSignalsPush(void)
{
  PetscFunctionBegin;
  if (spam_signal_depth++ == 0) {
    struct sigaction sa;

    memset(&sa, 0, sizeof(sa));
    sa.sa_handler = SpamSignalHandler;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags        = SA_RESTART; /* system calls in progress (file writes) complete */
    spam_signal_caught = 0;
    for (int k = 0; k < 2; k++) PetscCheck(!sigaction(spam_signal_list[k], &sa, &spam_signal_old[k]), PETSC_COMM_SELF, PETSC_ERR_SYS, "Cannot install the handler of signal %d", spam_signal_list[k]);
  }
  PetscFunctionReturn(0);
}

/*@C
  SpamSignalsPop - Restores the SIGINT and SIGTERM handlers that the matching SpamSignalsPush() replaced

  Not Collective

  Level: intermediate

.seealso: SpamSignalsPush()
@*/
PetscErrorCode SpamSignalsPop(void)
{
  PetscFunctionBegin;
  PetscCheck(spam_signal_depth > 0, PETSC_COMM_SELF, PETSC_ERR_ORDER, "SpamSignalsPop() without SpamSignalsPush()");
  if (--spam_signal_depth == 0) {
    for (int k = 0; k < 2; k++) PetscCheck(!sigaction(spam_signal_list[k], &spam_signal_old[k], NULL), PETSC_COMM_SELF, PETSC_ERR_SYS, "Cannot restore the handler of signal %d", spam_signal_list[k]);
    spam_signal_caught = 0;
  }
  PetscFunctionReturn(0);
}

/* Whether any rank caught a signal: collective when the handler is installed (on every rank, as
   SpamSignalsPush() requires), free otherwise. The signal with the largest number wins (SIGTERM). */
PetscErrorCode SpamSignalsCheck(SpamSim sim, PetscBool *stop)
{
  PetscMPIInt caught, any;

  PetscFunctionBegin;
  *stop = PETSC_FALSE;
  if (!spam_signal_depth) PetscFunctionReturn(0);
  caught = (PetscMPIInt)spam_signal_caught;
  PetscCall(MPIU_Allreduce(&caught, &any, 1, MPI_INT, MPI_MAX, PetscObjectComm((PetscObject)sim)));
  if (any) {
    PetscInt step;
    PetscCall(TSGetStepNumber(sim->ts, &step));
    sim->stop_signal = any;
    sim->stop_step   = step;
    *stop            = PETSC_TRUE;
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "STOPPED by %s at step %" PetscInt_FMT "\n", any == SIGINT ? "SIGINT" : (any == SIGTERM ? "SIGTERM" : "a signal"), step));
  }
  PetscFunctionReturn(0);
}

/* The name of the signal that stopped the run, "" if none. */
const char *SpamSignalName(PetscInt sig)
{
  return sig == SIGINT ? "SIGINT" : (sig == SIGTERM ? "SIGTERM" : (sig ? "a signal" : ""));
}

/*@C
  SpamSimGetStopSignal - The signal (SIGINT 2, SIGTERM 15) that stopped the last SpamSimSolve() or SpamSimStep() of
  the simulation at the end of a step, or 0 when none did

  Not Collective

  Input Parameter:
. sim - the simulation

  Output Parameters:
+ sig  - the signal number, or 0
- step - the step after which the run stopped (may be NULL)

  Level: intermediate

.seealso: SpamSignalsPush()
@*/
PetscErrorCode SpamSimGetStopSignal(SpamSim sim, PetscInt *sig, PetscInt *step)
{
  PetscFunctionBegin;
  PetscValidHeaderSpecific(sim, SPAM_SIM_CLASSID, 1);
  *sig = sim->stop_signal;
  if (step) *step = sim->stop_step;
  PetscFunctionReturn(0);
}
