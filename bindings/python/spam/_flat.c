/* The flat C layer behind the Python package: implements _flat.h with spam.h and PETSc's public API.
   Compiled by cffi in API mode (see _build.py) as part of the extension module spam._spam_cffi.

   Each exported function clears the error record, pushes an error handler that captures PETSc's
   first message (PETSc prints nothing then, and petsc4py's handler, if any, stays untouched
   underneath), runs a PETSc-style implementation function, pops the handler and returns the code. */
#include <spam.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "_flat.h"

struct spam_sim {
  SpamSim      sim;
  PetscOptions options;      /* private database: see spam_sim_create */
  PetscBool    setup;        /* SpamSimSetUp succeeded: the state exists */
  PetscBool    setup_failed; /* a half-built simulation is only good for destroying */
};

/* ---------------------------------------------------------------- errors */

#define FLAT_MSG_LEN 4096
static char           flat_msg[FLAT_MSG_LEN]; /* message, then one "  in f() at file:line" line per level */
static PetscErrorCode flat_code;              /* code of the first error since the call began */
static PetscOptions   flat_options;           /* the database the call reads: a bad value's message names its option */

static void FlatAppend(const char *s)
{
  size_t used = strlen(flat_msg);
  if (used + 1 < FLAT_MSG_LEN) strncat(flat_msg, s, FLAT_MSG_LEN - used - 1);
}

/* Record the first error of a call with PETSc's message, then the call chain as PETSc unwinds it.
   The first call is normally PETSC_ERROR_INITIAL; a code returned without SETERRQ starts at a
   PETSC_ERROR_REPEAT with a blank message, and then the generic text of the code stands in. */
static PetscErrorCode FlatErrorHandler(MPI_Comm comm, int line, const char *func, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  char where[512];

  (void)comm;
  (void)ctx;
  (void)p;
  if (!flat_code) {
    const char *text = NULL;
    size_t      k;

    flat_code   = n;
    flat_msg[0] = 0;
    /* SETERRQ messages are specific; PetscCallMPI and friends may only give a blank */
    if (mess && mess[strspn(mess, " \t\n")]) {
      char named[1024];
      if (flat_options && !SpamOptionsErrorMessage(flat_options, mess, named, sizeof(named))) FlatAppend(named);
      else FlatAppend(mess);
    } else if (!PetscErrorMessage(n, &text, NULL) && text) FlatAppend(text);
    else FlatAppend("PETSc error");
    for (k = 0; flat_msg[k]; k++)
      if (flat_msg[k] == '\n') flat_msg[k] = ' '; /* the first line is the whole message */
  }
  if (flat_code) {
    snprintf(where, sizeof(where), "\n  in %s() at %s:%d", func ? func : "?", file ? file : "?", line);
    FlatAppend(where);
  }
  return n;
}

/* An error detected here rather than inside PETSc. */
static int FlatFail(PetscErrorCode code, const char *message)
{
  if (!flat_code) {
    flat_code = code;
    snprintf(flat_msg, FLAT_MSG_LEN, "%s", message);
  }
  return (int)code;
}

static PetscErrorCode FlatEnter(void)
{
  PetscBool      running = PETSC_FALSE, done = PETSC_FALSE;
  PetscErrorCode ierr;

  flat_code    = 0;
  flat_msg[0]  = 0;
  flat_options = NULL;
  ierr         = PetscInitialized(&running);
  if (!ierr) ierr = PetscFinalized(&done);
  if (ierr) return FlatFail(ierr, "Cannot query the state of PETSc");
  if (!running || done) return FlatFail(PETSC_ERR_ORDER, done ? "PETSc has been finalized in this process" : "PETSc is not initialized: call spam_initialize() first");
  ierr = PetscPushErrorHandler(FlatErrorHandler, NULL);
  if (ierr) return FlatFail(ierr, "Cannot push the spam error handler");
  return 0;
}

static int FlatLeave(PetscErrorCode ierr)
{
  PetscErrorCode perr = PetscPopErrorHandler();

  if (!ierr && perr) return FlatFail(perr, "Cannot pop the spam error handler");
  if (ierr && !flat_code) {
    /* a code returned without PetscError(): say at least what it means */
    const char *text = NULL;
    char        buf[256];
    if (PetscErrorMessage(ierr, &text, NULL) || !text) text = "unknown error";
    snprintf(buf, sizeof(buf), "PETSc error %d: %s", (int)ierr, text);
    return FlatFail(ierr, buf);
  }
  return (int)ierr;
}

/* Run one PETSc-style implementation function with the error handler in place. */
#define FLAT_CALL(expr) \
  do { \
    PetscErrorCode flat_ierr_ = FlatEnter(); \
    if (flat_ierr_) return (int)flat_ierr_; \
    return FlatLeave(expr); \
  } while (0)

int spam_last_error(char *message, int len)
{
  if (message && len > 0) snprintf(message, (size_t)len, "%s", flat_msg);
  return (int)flat_code;
}

static PetscErrorCode FlatFree(void *p)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(p)); /* strings handed out here come from PetscMalloc */
  PetscFunctionReturn(0);
}

int spam_free(void *p)
{
  FLAT_CALL(FlatFree(p));
}

/* ---------------------------------------------------------------- PETSc lifecycle */

static int    flat_started; /* spam_initialize called PetscInitialize */
static int    flat_argc;
static char **flat_argv; /* PETSc keeps argv (PetscGetArgs): the copy lives until spam_finalize */

static const char flat_help[] = "spam: smoothed-particle applied mechanics and molecular dynamics (Python bindings)\n";

static void FlatFreeArgs(void)
{
  for (int k = 0; k < flat_argc; k++) free(flat_argv[k]);
  free(flat_argv);
  flat_argv = NULL;
  flat_argc = 0;
}

int spam_initialize(int argc, char **argv)
{
  PetscBool      running = PETSC_FALSE, done = PETSC_FALSE;
  PetscErrorCode ierr;

  flat_code   = 0;
  flat_msg[0] = 0;
  ierr        = PetscInitialized(&running);
  if (!ierr) ierr = PetscFinalized(&done);
  if (ierr) return FlatFail(ierr, "Cannot query the state of PETSc");
  if (done) return FlatFail(PETSC_ERR_ORDER, "PETSc has been finalized in this process and cannot be started again");
  if (running) {
    /* someone else (petsc4py) started PETSc: their database is the global one, add ours to it */
    if (argc > 1) FLAT_CALL(PetscOptionsInsertArgs(NULL, argc - 1, argv + 1));
    return 0;
  }
  if (argc <= 1) {
    ierr = PetscInitializeNoArguments();
  } else {
    flat_argv = (char **)calloc((size_t)argc + 1, sizeof(char *));
    if (!flat_argv) return FlatFail(PETSC_ERR_MEM, "Out of memory copying the PETSc arguments");
    for (flat_argc = 0; flat_argc < argc; flat_argc++) {
      flat_argv[flat_argc] = (char *)malloc(strlen(argv[flat_argc]) + 1);
      if (!flat_argv[flat_argc]) {
        FlatFreeArgs();
        return FlatFail(PETSC_ERR_MEM, "Out of memory copying the PETSc arguments");
      }
      strcpy(flat_argv[flat_argc], argv[flat_argc]);
    }
    ierr = SpamInitialize(&flat_argc, &flat_argv, NULL, flat_help); /* -options_file as spam reads it */
  }
  if (ierr) return FlatFail(ierr, "PetscInitialize() failed");
  flat_started = 1;
  return 0;
}

/* ---------------------------------------------------------------- printing through Python

   PETSc prints through its function pointer PetscVFPrintf; text for stdout goes to spam_py_write, a Python
   function (cffi extern "Python", declared before this file), which writes to sys.stdout as it is at the
   time: redirect_stdout and notebooks see it. Other streams (stderr) keep PETSc's own printing. */
static PetscErrorCode (*flat_vfprintf_petsc)(FILE *, const char[], va_list);
static char  *flat_print_buf;
static size_t flat_print_cap;

static PetscErrorCode FlatVFPrintf(FILE *fd, const char format[], va_list ap)
{
  va_list again;
  int     len;

  if (fd != stdout && fd != PETSC_STDOUT) return flat_vfprintf_petsc(fd, format, ap);
  va_copy(again, ap);
  len = vsnprintf(flat_print_buf, flat_print_cap, format, ap);
  if (len >= 0 && (size_t)len >= flat_print_cap) {
    size_t cap = (size_t)len + 1024;
    char  *buf = (char *)realloc(flat_print_buf, cap);
    if (!buf) {
      va_end(again);
      return PETSC_ERR_MEM;
    }
    flat_print_buf = buf;
    flat_print_cap = cap;
    len            = vsnprintf(flat_print_buf, flat_print_cap, format, again);
  }
  va_end(again);
  if (len > 0) (void)spam_py_write(flat_print_buf, len);
  return 0;
}

int spam_print_through_python(int on)
{
  if (!flat_vfprintf_petsc) flat_vfprintf_petsc = PetscVFPrintf;
  PetscVFPrintf = on ? FlatVFPrintf : flat_vfprintf_petsc;
  return 0;
}

int spam_finalize(void)
{
  PetscBool      done = PETSC_FALSE;
  PetscErrorCode ierr;

  flat_code   = 0;
  flat_msg[0] = 0;
  if (!flat_started) return 0; /* not ours to finalize (petsc4py's, or never started) */
  ierr = PetscFinalized(&done);
  if (ierr) return FlatFail(ierr, "Cannot query the state of PETSc");
  flat_started = 0;
  if (done) return 0;
  ierr = PetscFinalize();
  FlatFreeArgs();
  if (ierr) return FlatFail(ierr, "PetscFinalize() failed");
  return 0;
}

int spam_petsc_state(int *initialized, int *finalized, int *started_by_spam)
{
  PetscBool      running = PETSC_FALSE, done = PETSC_FALSE;
  PetscErrorCode ierr;

  flat_code   = 0;
  flat_msg[0] = 0;
  ierr        = PetscInitialized(&running);
  if (!ierr) ierr = PetscFinalized(&done);
  if (ierr) return FlatFail(ierr, "Cannot query the state of PETSc");
  *initialized     = running ? 1 : 0;
  *finalized       = done ? 1 : 0;
  *started_by_spam = flat_started;
  return 0;
}

static PetscErrorCode FlatCommWorld(int *rank, int *size)
{
  PetscMPIInt r, s;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &r));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &s));
  *rank = r;
  *size = s;
  PetscFunctionReturn(0);
}

static PetscErrorCode FlatCommAny(int flag, int *any)
{
  PetscFunctionBegin;
  PetscCallMPI(MPI_Allreduce(&flag, any, 1, MPI_INT, MPI_LOR, PETSC_COMM_WORLD));
  PetscFunctionReturn(0);
}

int spam_comm_any(int flag, int *any)
{
  FLAT_CALL(FlatCommAny(flag, any));
}

int spam_comm_world(int *rank, int *size)
{
  FLAT_CALL(FlatCommWorld(rank, size));
}

static PetscErrorCode FlatMemoryUsage(double *bytes)
{
  PetscLogDouble m;

  PetscFunctionBegin;
  PetscCall(PetscMallocGetCurrentUsage(&m));
  *bytes = (double)m;
  PetscFunctionReturn(0);
}

int spam_memory_usage(double *bytes)
{
  FLAT_CALL(FlatMemoryUsage(bytes));
}

/* ---------------------------------------------------------------- options */

static PetscErrorCode FlatOptionGet(spam_sim *s, const char *name, char *value, int len, int *found)
{
  char        key[256];
  const char *v = NULL;
  PetscBool   flg;

  PetscFunctionBegin;
  PetscCheck(name && name[0], PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "An option name is required");
  PetscCheck(value && len > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "A value buffer is required");
  PetscCall(PetscSNPrintf(key, sizeof(key), "%s%s", name[0] == '-' ? "" : "-", name));
  PetscCall(PetscOptionsFindPair(s ? s->options : NULL, NULL, key, &v, &flg));
  *found   = flg ? 1 : 0;
  value[0] = 0;
  if (flg && v) {
    size_t vlen;
    PetscCall(PetscStrlen(v, &vlen));
    PetscCheck(vlen < (size_t)len, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "The value of %s is %zu characters, longer than the buffer", key, vlen);
    PetscCall(PetscStrncpy(value, v, (size_t)len));
  }
  PetscFunctionReturn(0);
}

int spam_option_get(spam_sim *sim, const char *name, char *value, int len, int *found)
{
  FLAT_CALL(FlatOptionGet(sim, name, value, len, found));
}

/* ---------------------------------------------------------------- simulation lifecycle */

static PetscErrorCode FlatSimDestroy(spam_sim **sp)
{
  spam_sim *s;

  PetscFunctionBegin;
  if (!sp || !*sp) PetscFunctionReturn(0);
  s   = *sp;
  *sp = NULL;
  PetscCall(SpamSimDestroy(&s->sim));
  /* after the simulation: its TS and swarm read this database until they are gone */
  if (s->options) PetscCall(PetscOptionsDestroy(&s->options));
  PetscCall(PetscFree(s));
  PetscFunctionReturn(0);
}

/* A private database, seeded with the global one (command line, petsc4py, spam_initialize args),
   so each simulation sees exactly what it was given and leaves nothing behind for the next. */
static PetscErrorCode FlatSimCreate(spam_sim **out)
{
  spam_sim *s;

  PetscFunctionBegin;
  PetscCall(PetscNew(&s));
  *out = s; /* from here on a failure leaves something for spam_sim_create to destroy */
  PetscCall(PetscOptionsCreate(&s->options));
  PetscCall(SpamOptionsCopy(NULL, s->options)); /* pairs, not text: a value with blanks stays one value */
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &s->sim));
  PetscCall(PetscObjectSetOptions((PetscObject)s->sim, s->options));
  PetscFunctionReturn(0);
}

int spam_sim_create(spam_sim **sim)
{
  PetscErrorCode ierr;

  *sim = NULL;
  ierr = FlatEnter();
  if (ierr) return (int)ierr;
  ierr = FlatSimCreate(sim);
  if (ierr) (void)FlatSimDestroy(sim); /* the first error's message is the one kept */
  return FlatLeave(ierr);
}

int spam_sim_destroy(spam_sim **sim)
{
  FLAT_CALL(FlatSimDestroy(sim));
}

int spam_sim_insert_options_file(spam_sim *sim, const char *file)
{
  FLAT_CALL(SpamOptionsInsertFile(sim->options, file));
}

int spam_sim_insert_options(spam_sim *sim, const char *options)
{
  FLAT_CALL(PetscOptionsInsertString(sim->options, options));
}

static PetscErrorCode FlatSimSetParticles(spam_sim *s, int dim, int n, const double *x, const double *v, const double *e, const long long *id, const int *type, const int *group)
{
  PetscInt *pid = NULL, *ptype = NULL, *pgroup = NULL;

  PetscFunctionBegin;
  PetscCheck(!s->setup && !s->setup_failed, PetscObjectComm((PetscObject)s->sim), PETSC_ERR_ORDER, "Particles are given before set-up");
  PetscCall(PetscMalloc3(id ? n + 1 : 0, &pid, type ? n + 1 : 0, &ptype, group ? n + 1 : 0, &pgroup));
  for (int p = 0; p < n; p++) {
    if (id) pid[p] = (PetscInt)id[p];
    if (type) ptype[p] = (PetscInt)type[p];
    if (group) pgroup[p] = (PetscInt)group[p];
  }
  PetscCall(SpamSimSetParticles(s->sim, dim, n, x, v, e, id ? pid : NULL, type ? ptype : NULL, group ? pgroup : NULL));
  PetscCall(PetscFree3(pid, ptype, pgroup));
  PetscFunctionReturn(0);
}

int spam_sim_set_particles(spam_sim *sim, int dim, int n, const double *x, const double *v, const double *e, const long long *id, const int *type, const int *group)
{
  FLAT_CALL(FlatSimSetParticles(sim, dim, n, x, v, e, id, type, group));
}

static PetscErrorCode FlatSimSetState(spam_sim *s, int n, const long long *id, const double *x, const double *v, const double *e)
{
  PetscInt *pid = NULL;

  PetscFunctionBegin;
  if (id) {
    PetscCall(PetscMalloc1(n + 1, &pid));
    for (int p = 0; p < n; p++) pid[p] = (PetscInt)id[p];
  }
  PetscCall(SpamSimSetState(s->sim, n, pid, x, v, e));
  PetscCall(PetscFree(pid));
  PetscFunctionReturn(0);
}

int spam_sim_set_state(spam_sim *sim, int n, const long long *id, const double *x, const double *v, const double *e)
{
  FLAT_CALL(FlatSimSetState(sim, n, id, x, v, e));
}

static PetscErrorCode FlatSimSetFromOptions(spam_sim *s)
{
  PetscFunctionBegin;
  PetscCheck(!s->setup && !s->setup_failed, PetscObjectComm((PetscObject)s->sim), PETSC_ERR_ORDER, "Options are read before set-up: create a new simulation to change them");
  flat_options = s->options;
  PetscCall(SpamSimSetFromOptions(s->sim));
  PetscFunctionReturn(0);
}

int spam_sim_set_from_options(spam_sim *sim)
{
  FLAT_CALL(FlatSimSetFromOptions(sim));
}

/* Set-up, also done by the first step: remember whether it worked, because a state exists only then. */
static PetscErrorCode FlatSimEnsureSetUp(spam_sim *s)
{
  PetscErrorCode ierr;

  PetscFunctionBegin;
  if (s->setup) PetscFunctionReturn(0);
  PetscCheck(!s->setup_failed, PetscObjectComm((PetscObject)s->sim), PETSC_ERR_ORDER, "The set-up of this simulation failed earlier: destroy it and create a new one");
  flat_options = s->options;
  ierr         = SpamSimSetUp(s->sim);
  if (ierr) s->setup_failed = PETSC_TRUE;
  PetscCall(ierr);
  s->setup = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static PetscErrorCode FlatSimNeedSetUp(spam_sim *s)
{
  PetscFunctionBegin;
  PetscCheck(s->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "The simulation has no state yet: call spam_sim_setup() first");
  PetscFunctionReturn(0);
}

int spam_sim_setup(spam_sim *sim)
{
  FLAT_CALL(FlatSimEnsureSetUp(sim));
}

/* Monitors print with C stdio; Python's own output comes next, so do not keep ours buffered.
   Best effort: a closed stdout must not fail a step. */
static void FlatFlushStdout(void)
{
  (void)fflush(stdout);
}

static PetscErrorCode FlatSimStep(spam_sim *s, int nsteps)
{
  PetscFunctionBegin;
  PetscCall(FlatSimEnsureSetUp(s));
  PetscCall(SpamSimStep(s->sim, (PetscInt)nsteps));
  FlatFlushStdout();
  PetscFunctionReturn(0);
}

int spam_sim_step(spam_sim *sim, int nsteps)
{
  FLAT_CALL(FlatSimStep(sim, nsteps));
}

static PetscErrorCode FlatSimSolve(spam_sim *s)
{
  PetscFunctionBegin;
  PetscCall(FlatSimEnsureSetUp(s));
  PetscCall(SpamSimSolve(s->sim));
  FlatFlushStdout();
  PetscFunctionReturn(0);
}

int spam_sim_solve(spam_sim *sim)
{
  FLAT_CALL(FlatSimSolve(sim));
}

static PetscErrorCode FlatSimView(spam_sim *s, PetscBool figures)
{
  PetscFunctionBegin;
  if (figures) PetscCall(SpamSimViewFigures(s->sim, PETSC_VIEWER_STDOUT_WORLD));
  else PetscCall(SpamSimView(s->sim, PETSC_VIEWER_STDOUT_WORLD));
  PetscCall(PetscViewerFlush(PETSC_VIEWER_STDOUT_WORLD));
  FlatFlushStdout();
  PetscFunctionReturn(0);
}

int spam_sim_view(spam_sim *sim)
{
  FLAT_CALL(FlatSimView(sim, PETSC_FALSE));
}

int spam_sim_view_figures(spam_sim *sim)
{
  FLAT_CALL(FlatSimView(sim, PETSC_TRUE));
}

static PetscErrorCode FlatSimUnusedOptions(spam_sim *s, char **names)
{
  PetscInt n;
  char   **keys, **values, *buf;
  size_t   len = 1;

  PetscFunctionBegin;
  PetscCall(PetscOptionsLeftGet(s->options, &n, &keys, &values));
  for (PetscInt k = 0; k < n; k++) {
    size_t kl;
    PetscCall(PetscStrlen(keys[k], &kl));
    len += kl + 1;
  }
  PetscCall(PetscCalloc1(len, &buf));
  /* by hand: PETSc 3.18's PetscStrlcat bounds by the source's length, not the space left */
  for (PetscInt k = 0, at = 0; k < n; k++) {
    size_t kl;
    PetscCall(PetscStrlen(keys[k], &kl));
    if (k) buf[at++] = ' ';
    PetscCall(PetscMemcpy(buf + at, keys[k], kl));
    at += (PetscInt)kl;
  }
  PetscCall(PetscOptionsLeftRestore(s->options, &n, &keys, &values));
  *names = buf;
  PetscFunctionReturn(0);
}

/* NAMES: space-separated, the options given directly (keywords): one of them unread at set-up is an error */
static PetscErrorCode FlatSimCheckUnused(spam_sim *s, const char *names)
{
  char       *copy, *w;
  const char *list[256];
  PetscInt    n = 0;

  PetscFunctionBegin;
  PetscCheck(!s->setup && !s->setup_failed, PetscObjectComm((PetscObject)s->sim), PETSC_ERR_ORDER, "The check of unused options is asked for before set-up");
  PetscCall(PetscStrallocpy(names ? names : "", &copy));
  for (w = strtok(copy, " "); w; w = strtok(NULL, " ")) {
    PetscCheck(n < 256, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "More than 256 options given directly");
    list[n++] = w;
  }
  PetscCall(SpamSimSetCheckUnused(s->sim, n, list, PETSC_FALSE));
  PetscCall(PetscFree(copy));
  PetscFunctionReturn(0);
}

int spam_sim_check_unused(spam_sim *sim, const char *names)
{
  FLAT_CALL(FlatSimCheckUnused(sim, names));
}

int spam_sim_unused_options(spam_sim *sim, char **names)
{
  *names = NULL;
  FLAT_CALL(FlatSimUnusedOptions(sim, names));
}

/* ---------------------------------------------------------------- state and observables */

static PetscErrorCode FlatSimGetSizes(spam_sim *s, int *dim, int *nlocal, int *nglobal)
{
  PetscInt d, nl, ng;

  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimGetDimension(s->sim, &d));
  PetscCall(SpamSimGetLocalSize(s->sim, &nl));
  PetscCall(SpamSimGetGlobalSize(s->sim, &ng));
  *dim     = (int)d;
  *nlocal  = (int)nl;
  *nglobal = (int)ng;
  PetscFunctionReturn(0);
}

int spam_sim_get_sizes(spam_sim *sim, int *dim, int *nlocal, int *nglobal)
{
  FLAT_CALL(FlatSimGetSizes(sim, dim, nlocal, nglobal));
}

static PetscErrorCode FlatSimGetTime(spam_sim *s, double *time, int *step)
{
  PetscReal t;
  PetscInt  k;

  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimGetTime(s->sim, &t));
  PetscCall(SpamSimGetStepNumber(s->sim, &k));
  *time = (double)t;
  *step = (int)k;
  PetscFunctionReturn(0);
}

int spam_sim_get_time(spam_sim *sim, double *time, int *step)
{
  FLAT_CALL(FlatSimGetTime(sim, time, step));
}

static PetscErrorCode FlatSimGetTimeStep(spam_sim *s, double *dt)
{
  TS        ts;
  PetscReal h;

  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimGetTS(s->sim, &ts));
  PetscCall(TSGetTimeStep(ts, &h));
  *dt = (double)h;
  PetscFunctionReturn(0);
}

int spam_sim_get_time_step(spam_sim *sim, double *dt)
{
  FLAT_CALL(FlatSimGetTimeStep(sim, dt));
}

static PetscErrorCode FlatSimGetState(spam_sim *s, const double **u, int *nlocal, int *stride, int *dim)
{
  const PetscReal *x, *keep;
  PetscInt         bs, nl, d;

  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimGetLocalSize(s->sim, &nl));
  PetscCall(SpamSimGetDimension(s->sim, &d));
  PetscCall(SpamSimGetStateArray(s->sim, &x, &bs));
  keep = x; /* Restore nulls the pointer; the memory stays the swarm's until it is migrated */
  PetscCall(SpamSimRestoreStateArray(s->sim, &x));
  *u      = keep;
  *nlocal = (int)nl;
  *stride = (int)bs;
  *dim    = (int)d;
  PetscFunctionReturn(0);
}

int spam_sim_get_state(spam_sim *sim, const double **u, int *nlocal, int *stride, int *dim)
{
  *u = NULL;
  FLAT_CALL(FlatSimGetState(sim, u, nlocal, stride, dim));
}

static PetscErrorCode FlatCheckLength(spam_sim *s, int n)
{
  PetscInt nl;

  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimGetLocalSize(s->sim, &nl));
  PetscCheck((PetscInt)n == nl, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "The array has %d entries but this rank owns %" PetscInt_FMT " particles", n, nl);
  PetscFunctionReturn(0);
}

static PetscErrorCode FlatSimGetDensity(spam_sim *s, double *rho, int n)
{
  const PetscReal *r;

  PetscFunctionBegin;
  PetscCall(FlatCheckLength(s, n));
  PetscCall(SpamSimGetDensity(s->sim, &r));
  for (int p = 0; p < n; p++) rho[p] = (double)r[p];
  PetscFunctionReturn(0);
}

int spam_sim_get_density(spam_sim *sim, double *rho, int n)
{
  FLAT_CALL(FlatSimGetDensity(sim, rho, n));
}

static PetscErrorCode FlatSimGetIds(spam_sim *s, long long *ids, int n)
{
  const PetscInt *id;

  PetscFunctionBegin;
  PetscCall(FlatCheckLength(s, n));
  PetscCall(SpamSimGetParticleIds(s->sim, &id));
  for (int p = 0; p < n; p++) ids[p] = (long long)id[p];
  PetscFunctionReturn(0);
}

int spam_sim_get_ids(spam_sim *sim, long long *ids, int n)
{
  FLAT_CALL(FlatSimGetIds(sim, ids, n));
}

static PetscErrorCode FlatSimGetTypes(spam_sim *s, int *types, int n)
{
  const PetscInt *t;

  PetscFunctionBegin;
  PetscCall(FlatCheckLength(s, n));
  PetscCall(SpamSimGetParticleTypes(s->sim, &t));
  for (int p = 0; p < n; p++) types[p] = (int)t[p];
  PetscFunctionReturn(0);
}

int spam_sim_get_types(spam_sim *sim, int *types, int n)
{
  FLAT_CALL(FlatSimGetTypes(sim, types, n));
}

static PetscErrorCode FlatSimGetEnergies(spam_sim *s, double out[7])
{
  SpamEnergies en;

  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimGetEnergies(s->sim, &en));
  out[0] = (double)en.kinetic;
  out[1] = (double)en.internal;
  out[2] = (double)en.potential;
  out[3] = (double)en.total;
  for (int d = 0; d < 3; d++) out[4 + d] = (double)en.momentum[d];
  PetscFunctionReturn(0);
}

int spam_sim_get_energies(spam_sim *sim, double out[7])
{
  FLAT_CALL(FlatSimGetEnergies(sim, out));
}

static PetscErrorCode FlatSimGetCost(spam_sim *s, double *wall, long long *rhs, long long *pairs)
{
  PetscReal  w;
  PetscInt64 r, p;

  PetscFunctionBegin;
  PetscCall(SpamSimGetCost(s->sim, &w, &r, &p));
  *wall  = (double)w;
  *rhs   = (long long)r;
  *pairs = (long long)p;
  PetscFunctionReturn(0);
}

int spam_sim_get_cost(spam_sim *sim, double *wall_seconds, long long *rhs_evaluations, long long *pair_evaluations)
{
  FLAT_CALL(FlatSimGetCost(sim, wall_seconds, rhs_evaluations, pair_evaluations));
}

static PetscErrorCode FlatSimGetFigure(spam_sim *s, const char *name, double *value, int *found)
{
  PetscReal v = 0.0;
  PetscBool flg;

  PetscFunctionBegin;
  PetscCall(SpamSimGetFigure(s->sim, name, &v, &flg));
  *value = (double)v;
  *found = flg ? 1 : 0;
  PetscFunctionReturn(0);
}

int spam_sim_get_figure(spam_sim *sim, const char *name, double *value, int *found)
{
  FLAT_CALL(FlatSimGetFigure(sim, name, value, found));
}

int spam_sim_set_figure(spam_sim *sim, const char *name, double value)
{
  FLAT_CALL(SpamSimSetFigure(sim->sim, name, (PetscReal)value));
}

/* Rank 0 writes and reads the file; every rank learns the length first, so a failed read on rank 0
   becomes an error on all ranks instead of a hang in the broadcast. */
int spam_sim_summary(spam_sim *sim, char **json)
{
  *json = NULL;
  FLAT_CALL(SpamSimGetSummary(sim->sim, json));
}

static PetscErrorCode FlatSimWrite(spam_sim *s, const char *file)
{
  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimWrite(s->sim, file));
  PetscFunctionReturn(0);
}

int spam_sim_write(spam_sim *sim, const char *file)
{
  FLAT_CALL(FlatSimWrite(sim, file));
}

static PetscErrorCode FlatSimCheckpoint(spam_sim *s, const char *file)
{
  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimCheckpoint(s->sim, file));
  PetscFunctionReturn(0);
}

int spam_sim_checkpoint(spam_sim *sim, const char *file)
{
  FLAT_CALL(FlatSimCheckpoint(sim, file));
}

static PetscErrorCode FlatSimGetHandles(spam_sim *s, void **ts, void **swarm, void **solution)
{
  TS  t;
  DM  sw;
  Vec X;

  PetscFunctionBegin;
  PetscCall(FlatSimNeedSetUp(s));
  PetscCall(SpamSimGetTS(s->sim, &t));
  PetscCall(SpamSimGetSwarm(s->sim, &sw));
  PetscCall(SpamSimGetSolution(s->sim, &X));
  *ts       = (void *)t;
  *swarm    = (void *)sw;
  *solution = (void *)X;
  PetscFunctionReturn(0);
}

int spam_sim_get_handles(spam_sim *sim, void **ts, void **swarm, void **solution)
{
  FLAT_CALL(FlatSimGetHandles(sim, ts, swarm, solution));
}

static PetscErrorCode FlatObjectCompose(void *carrier, const char *name, void *object)
{
  PetscFunctionBegin;
  PetscCheck(carrier && object, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "Compose needs a carrier and an object");
  PetscCall(PetscObjectCompose((PetscObject)carrier, name, (PetscObject)object));
  PetscFunctionReturn(0);
}

int spam_object_compose(void *carrier, const char *name, void *object)
{
  FLAT_CALL(FlatObjectCompose(carrier, name, object));
}
