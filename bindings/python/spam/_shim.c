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

int spam_py_begin(PetscOptions options)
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
  flat_options = options;
  return 0;
}

int spam_py_end(int ierr)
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

int spam_last_error(char *message, int len)
{
  if (message && len > 0) snprintf(message, (size_t)len, "%s", flat_msg);
  return (int)flat_code;
}

PetscErrorCode SpamPyFree(void *p)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(p)); /* strings handed out here come from PetscMalloc */
  PetscFunctionReturn(0);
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
