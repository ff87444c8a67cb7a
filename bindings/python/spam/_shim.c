/* The C shim behind the Python package: what cffi cannot do from Python over spam.h directly. Error capture
   (spam_py_begin/spam_py_end around every call), argv ownership for PetscInitialize, PETSc's stdout routed
   into sys.stdout, PETSC_COMM_WORLD, a simulation's private options database, and PETSc's macros (PetscFree,
   PETSC_VIEWER_STDOUT_WORLD). Everything else Python calls in spam.h itself (_build.py extracts the
   declarations). _shim.h is this file's cdef; cffi's generated code checks both against each other.

   spam_py_begin clears the error record and pushes an error handler that captures PETSc's first message
   (PETSc prints nothing then, and petsc4py's handler, if any, stays untouched underneath); spam_py_end pops
   it and returns the call's code. */
#include <spam.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------- errors */

#define SHIM_MSG_LEN 4096
static char           shim_msg[SHIM_MSG_LEN]; /* message, then one "  in f() at file:line" line per level */
static PetscErrorCode shim_code;              /* code of the first error since the call began */
static PetscOptions   shim_options;           /* the database the call reads: a bad value's message names its option */

static void ShimAppend(const char *s)
{
  size_t used = strlen(shim_msg);
  if (used + 1 < SHIM_MSG_LEN) strncat(shim_msg, s, SHIM_MSG_LEN - used - 1);
}

/* Record the first error of a call with PETSc's message, then the call chain as PETSc unwinds it.
   The first call is normally PETSC_ERROR_INITIAL; a code returned without SETERRQ starts at a
   PETSC_ERROR_REPEAT with a blank message, and then the generic text of the code stands in. */
static PetscErrorCode ShimErrorHandler(MPI_Comm comm, int line, const char *func, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  char where[512];

  (void)comm;
  (void)ctx;
  (void)p;
  if (!shim_code) {
    const char *text = NULL;
    size_t      k;

    shim_code   = n;
    shim_msg[0] = 0;
    /* SETERRQ messages are specific; PetscCallMPI and friends may only give a blank */
    if (mess && mess[strspn(mess, " \t\n")]) {
      char named[1024];
      if (shim_options && !SpamOptionsErrorMessage(shim_options, mess, named, sizeof(named))) ShimAppend(named);
      else ShimAppend(mess);
    } else if (!PetscErrorMessage(n, &text, NULL) && text) ShimAppend(text);
    else ShimAppend("PETSc error");
    for (k = 0; shim_msg[k]; k++)
      if (shim_msg[k] == '\n') shim_msg[k] = ' '; /* the first line is the whole message */
  }
  if (shim_code) {
    snprintf(where, sizeof(where), "\n  in %s() at %s:%d", func ? func : "?", file ? file : "?", line);
    ShimAppend(where);
  }
  return n;
}

/* An error detected here rather than inside PETSc. */
static int ShimFail(PetscErrorCode code, const char *message)
{
  if (!shim_code) {
    shim_code = code;
    snprintf(shim_msg, SHIM_MSG_LEN, "%s", message);
  }
  return (int)code;
}

int spam_py_begin(PetscOptions options)
{
  PetscBool      running = PETSC_FALSE, done = PETSC_FALSE;
  PetscErrorCode ierr;

  shim_code    = 0;
  shim_msg[0]  = 0;
  shim_options = NULL;
  ierr         = PetscInitialized(&running);
  if (!ierr) ierr = PetscFinalized(&done);
  if (ierr) return ShimFail(ierr, "Cannot query the state of PETSc");
  if (!running || done) return ShimFail(PETSC_ERR_ORDER, done ? "PETSc has been finalized in this process" : "PETSc is not initialized: call spam_initialize() first");
  ierr = PetscPushErrorHandler(ShimErrorHandler, NULL);
  if (ierr) return ShimFail(ierr, "Cannot push the spam error handler");
  shim_options = options;
  return 0;
}

int spam_py_end(int ierr)
{
  PetscErrorCode perr = PetscPopErrorHandler();

  shim_options = NULL;
  if (!ierr && perr) return ShimFail(perr, "Cannot pop the spam error handler");
  if (ierr && !shim_code) {
    /* a code returned without PetscError(): say at least what it means */
    const char *text = NULL;
    char        buf[256];
    if (PetscErrorMessage(ierr, &text, NULL) || !text) text = "unknown error";
    snprintf(buf, sizeof(buf), "PETSc error %d: %s", (int)ierr, text);
    return ShimFail(ierr, buf);
  }
  return (int)ierr;
}

int spam_last_error(char *message, int len)
{
  if (message && len > 0) snprintf(message, (size_t)len, "%s", shim_msg);
  return (int)shim_code;
}

PetscErrorCode SpamPyFree(void *p)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(p)); /* strings handed out here come from PetscMalloc */
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------- PETSc lifecycle */

static int    shim_started; /* spam_initialize called PetscInitialize */
static int    shim_argc;
static char **shim_argv; /* PETSc keeps argv (PetscGetArgs): the copy lives until spam_finalize */

static const char shim_help[] = "spam: smoothed-particle applied mechanics and molecular dynamics (Python bindings)\n";

static void ShimFreeArgs(void)
{
  for (int k = 0; k < shim_argc; k++) free(shim_argv[k]);
  free(shim_argv);
  shim_argv = NULL;
  shim_argc = 0;
}

int spam_initialize(int argc, char **argv)
{
  PetscBool      running = PETSC_FALSE, done = PETSC_FALSE;
  PetscErrorCode ierr;

  shim_code   = 0;
  shim_msg[0] = 0;
  ierr        = PetscInitialized(&running);
  if (!ierr) ierr = PetscFinalized(&done);
  if (ierr) return ShimFail(ierr, "Cannot query the state of PETSc");
  if (done) return ShimFail(PETSC_ERR_ORDER, "PETSc has been finalized in this process and cannot be started again");
  if (running) {
    /* someone else (petsc4py) started PETSc: their database is the global one, add ours to it */
    if (argc > 1) {
      ierr = spam_py_begin(NULL);
      if (ierr) return (int)ierr;
      return spam_py_end(PetscOptionsInsertArgs(NULL, argc - 1, argv + 1));
    }
    return 0;
  }
  if (argc <= 1) {
    ierr = PetscInitializeNoArguments();
  } else {
    shim_argv = (char **)calloc((size_t)argc + 1, sizeof(char *));
    if (!shim_argv) return ShimFail(PETSC_ERR_MEM, "Out of memory copying the PETSc arguments");
    for (shim_argc = 0; shim_argc < argc; shim_argc++) {
      shim_argv[shim_argc] = (char *)malloc(strlen(argv[shim_argc]) + 1);
      if (!shim_argv[shim_argc]) {
        ShimFreeArgs();
        return ShimFail(PETSC_ERR_MEM, "Out of memory copying the PETSc arguments");
      }
      strcpy(shim_argv[shim_argc], argv[shim_argc]);
    }
    ierr = SpamInitialize(&shim_argc, &shim_argv, NULL, shim_help); /* -options_file as spam reads it */
  }
  if (ierr) return ShimFail(ierr, "PetscInitialize() failed");
  shim_started = 1;
  return 0;
}

/* ---------------------------------------------------------------- printing through Python

   PETSc prints through its function pointer PetscVFPrintf; text for stdout goes to spam_py_write, a Python
   function (cffi extern "Python", declared before this file), which writes to sys.stdout as it is at the
   time: redirect_stdout and notebooks see it. Other streams (stderr) keep PETSc's own printing. */
static PetscErrorCode (*shim_vfprintf_petsc)(FILE *, const char[], va_list);
static char  *shim_print_buf;
static size_t shim_print_cap;

static PetscErrorCode ShimVFPrintf(FILE *fd, const char format[], va_list ap)
{
  va_list again;
  int     len;

  if (fd != stdout && fd != PETSC_STDOUT) return shim_vfprintf_petsc(fd, format, ap);
  va_copy(again, ap);
  len = vsnprintf(shim_print_buf, shim_print_cap, format, ap);
  if (len >= 0 && (size_t)len >= shim_print_cap) {
    size_t cap = (size_t)len + 1024;
    char  *buf = (char *)realloc(shim_print_buf, cap);
    if (!buf) {
      va_end(again);
      return PETSC_ERR_MEM;
    }
    shim_print_buf = buf;
    shim_print_cap = cap;
    len            = vsnprintf(shim_print_buf, shim_print_cap, format, again);
  }
  va_end(again);
  if (len > 0) (void)spam_py_write(shim_print_buf, len);
  return 0;
}

int spam_print_through_python(int on)
{
  if (!shim_vfprintf_petsc) shim_vfprintf_petsc = PetscVFPrintf;
  PetscVFPrintf = on ? ShimVFPrintf : shim_vfprintf_petsc;
  return 0;
}

int spam_finalize(void)
{
  PetscBool      done = PETSC_FALSE;
  PetscErrorCode ierr;

  shim_code   = 0;
  shim_msg[0] = 0;
  if (!shim_started) return 0; /* not ours to finalize (petsc4py's, or never started) */
  ierr = PetscFinalized(&done);
  if (ierr) return ShimFail(ierr, "Cannot query the state of PETSc");
  shim_started = 0;
  if (done) return 0;
  ierr = PetscFinalize();
  ShimFreeArgs();
  if (ierr) return ShimFail(ierr, "PetscFinalize() failed");
  return 0;
}

int spam_petsc_state(int *initialized, int *finalized, int *started_by_spam)
{
  PetscBool      running = PETSC_FALSE, done = PETSC_FALSE;
  PetscErrorCode ierr;

  shim_code   = 0;
  shim_msg[0] = 0;
  ierr        = PetscInitialized(&running);
  if (!ierr) ierr = PetscFinalized(&done);
  if (ierr) return ShimFail(ierr, "Cannot query the state of PETSc");
  *initialized     = running ? 1 : 0;
  *finalized       = done ? 1 : 0;
  *started_by_spam = shim_started;
  return 0;
}

PetscErrorCode SpamPyCommWorld(int *rank, int *size)
{
  PetscMPIInt r, s;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &r));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &s));
  *rank = r;
  *size = s;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPyCommAny(int flag, int *any)
{
  PetscFunctionBegin;
  PetscCallMPI(MPI_Allreduce(&flag, any, 1, MPI_INT, MPI_LOR, PETSC_COMM_WORLD));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPyAllgatherCounts(int n, int *counts)
{
  PetscFunctionBegin;
  PetscCallMPI(MPI_Allgather(&n, 1, MPI_INT, counts, 1, MPI_INT, PETSC_COMM_WORLD));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPyAllgatherReals(const PetscReal *send, int n, PetscReal *recv, const int *counts)
{
  PetscMPIInt size, *displs;
  PetscReal   dummy = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCall(PetscMalloc1(size, &displs));
  displs[0] = 0;
  for (PetscMPIInt r = 1; r < size; r++) displs[r] = displs[r - 1] + counts[r - 1];
  PetscCallMPI(MPI_Allgatherv(n ? send : &dummy, n, MPIU_REAL, recv ? recv : &dummy, counts, displs, MPIU_REAL, PETSC_COMM_WORLD));
  PetscCall(PetscFree(displs));
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------- options */

PetscErrorCode SpamPyOptionGet(PetscOptions options, const char *name, char *value, size_t len, PetscBool *found)
{
  char        key[256];
  const char *v = NULL;
  PetscBool   flg;

  PetscFunctionBegin;
  PetscCheck(name && name[0], PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "An option name is required");
  PetscCheck(value && len > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "A value buffer is required");
  PetscCall(PetscSNPrintf(key, sizeof(key), "%s%s", name[0] == '-' ? "" : "-", name));
  PetscCall(PetscOptionsFindPair(options, NULL, key, &v, &flg));
  *found   = flg;
  value[0] = 0;
  if (flg && v) {
    size_t vlen;
    PetscCall(PetscStrlen(v, &vlen));
    PetscCheck(vlen < len, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "The value of %s is %zu characters, longer than the buffer", key, vlen);
    PetscCall(PetscStrncpy(value, v, len));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPyOptionsUnused(PetscOptions options, char **names)
{
  PetscInt n;
  char   **keys, **values, *buf;
  size_t   len = 1;

  PetscFunctionBegin;
  *names = NULL;
  PetscCall(PetscOptionsLeftGet(options, &n, &keys, &values));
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
  PetscCall(PetscOptionsLeftRestore(options, &n, &keys, &values));
  *names = buf;
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------- simulation lifecycle */

PetscErrorCode SpamPySimDestroy(SpamSim *sim, PetscOptions *options)
{
  PetscFunctionBegin;
  if (sim && *sim) PetscCall(SpamSimDestroy(sim));
  /* after the simulation: its TS and swarm read this database until they are gone */
  if (options && *options) PetscCall(PetscOptionsDestroy(options));
  PetscFunctionReturn(0);
}

/* A private database, seeded with the global one (command line, petsc4py, spam_initialize args), so each
   simulation sees exactly what it was given and leaves nothing behind for the next. A failure destroys what
   was made; the first error's message is the one kept. */
static PetscErrorCode SpamPySimCreate_Private(SpamSim *sim, PetscOptions *options)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsCreate(options));
  PetscCall(SpamOptionsCopy(NULL, *options)); /* pairs, not text: a value with blanks stays one value */
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, sim));
  PetscCall(PetscObjectSetOptions((PetscObject)*sim, *options));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPySimCreate(SpamSim *sim, PetscOptions *options)
{
  PetscErrorCode ierr;

  *sim     = NULL;
  *options = NULL;
  ierr     = SpamPySimCreate_Private(sim, options);
  if (ierr) (void)SpamPySimDestroy(sim, options);
  return ierr;
}

/* ---------------------------------------------------------------- printing */

PetscErrorCode SpamPyStdoutViewer(PetscViewer *viewer)
{
  PetscFunctionBegin;
  *viewer = PETSC_VIEWER_STDOUT_WORLD;
  PetscCheck(*viewer, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "No stdout viewer on PETSC_COMM_WORLD");
  PetscFunctionReturn(0);
}

/* Monitors print with C stdio; Python's own output comes next, so do not keep ours buffered. Best effort for
   C stdout: a closed stdout must not fail a step. */
void SpamPyFlushStdout(void)
{
  (void)fflush(stdout);
}
