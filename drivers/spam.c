static const char help[] = "spam: smoothed-particle applied mechanics and molecular dynamics.\n"
                           "Run a scene: spam -options_file share/scenes/periodic36.opts [-spam_summary out.json] [-help]\n";

#include <spam.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* -help: what PETSc prints (its help, the type lists of the options read, the usage), kept here and printed once the
   simulation has read its options, spam's first */
static char  *help_text;
static size_t help_len, help_cap;
static PetscErrorCode (*vfprintf_petsc)(FILE *, const char[], va_list); /* PETSc's, for the rest */

static PetscErrorCode DriverHelpAppend(const char format[], va_list ap)
{
  va_list aq;
  int     n;

  va_copy(aq, ap);
  n = vsnprintf(NULL, 0, format, aq);
  va_end(aq);
  if (n <= 0) return 0;
  if (help_len + (size_t)n + 1 > help_cap) {
    char *more;
    help_cap = 2 * (help_len + (size_t)n + 1);
    more     = (char *)realloc(help_text, help_cap);
    if (!more) return PETSC_ERR_MEM;
    help_text = more;
  }
  (void)vsnprintf(help_text + help_len, help_cap - help_len, format, ap);
  help_len += (size_t)n;
  return 0;
}

static PetscErrorCode DriverHelpPrintf(MPI_Comm comm, const char format[], ...)
{
  va_list        ap;
  PetscErrorCode ierr;
  PetscMPIInt    rank = 0;

  if (comm != MPI_COMM_NULL) (void)MPI_Comm_rank(comm, &rank);
  if (rank) return 0;
  va_start(ap, format);
  ierr = DriverHelpAppend(format, ap);
  va_end(ap);
  return ierr;
}

static PetscErrorCode DriverHelpVFPrintf(FILE *fd, const char format[], va_list ap)
{
  if (fd != stdout) return (*vfprintf_petsc)(fd, format, ap);
  return DriverHelpAppend(format, ap);
}

/* Blocks after a line of dashes, most with a title line "... options:"; spam's blocks (titled SpamSim) and the
   -spam_ lines of the lists of types come first, then PETSc's. The text before the first rule is the usage, the
   lists of types (lines "  -...") and PETSc's banner. */
static PetscErrorCode DriverPrintHelp(void)
{
  static const char rule[] = "----------------------------------------\n";
  const char        own[]  = "spam driver options:\n"
                             "  -options_file <file>: an options file (a scene); its -options_file lines name files relative to it; the command line overrides it\n"
                             "  -spam_view: print the configuration before the run\n"
                             "  -spam_unused <error : error> warn ignore: what an option given on the command line that nothing read is (options files: a warning)\n"
                             "  -spam_debug: PETSc's full error traceback instead of one line\n"
                             "  -spam_ref_<figure> <real or none>: the seed's value of a figure, shown beside it (none: no value, over an included scene's)\n"
                             "  -spam_ref_<figure>_at <\"name=value ...\">: the options the seed's value belongs to (value none: unset); where the run's differ it is shown in parentheses and flagged in the summary\n"
                             "  -spam_ref_<figure>_state <\"figure=number ...\">: the state the seed's value belongs to (e.g. atom_kT=1): the run's figures must be within 3 of their errors of it, else the same\n"
                             "  -spam_theory_<figure> <real or none>: overrides the continuum's value of a figure that spam computes from the run's parameters, marked given (none: no value)\n";
  char             *text, *block, *next;

  PetscFunctionBegin;
  if (vfprintf_petsc) PetscVFPrintf = vfprintf_petsc;
  if (!help_text) PetscFunctionReturn(0);
  for (int pass = 0; pass < 3; pass++) {
    /* pass 0: the usage; 1: spam's options; 2: PETSc's */
    PetscCall(PetscStrallocpy(help_text, &text));
    for (block = text; block; block = next) {
      const char *eol = strchr(block, '\n');
      next            = strstr(block, rule);
      if (next) {
        *next = 0;
        next += sizeof(rule) - 1;
      }
      if (block == text) {
        PetscBool banner = PETSC_FALSE;
        for (char *ln = block, *end; ln && *ln; ln = end) {
          int to;
          end = strchr(ln, '\n');
          if (end) *end++ = 0;
          if (!strncmp(ln, "Petsc Release", 13)) banner = PETSC_TRUE;
          to = !strncmp(ln, "  -spam_", 8) ? 1 : (!strncmp(ln, "  -", 3) || banner ? 2 : 0);
          if (to == pass) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s\n", ln));
        }
        continue;
      }
      if (pass == 0) continue;
      if ((pass == 1) == (eol && strstr(block, "(Spam") && strstr(block, "(Spam") < eol)) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s%s", rule, block));
    }
    PetscCall(PetscFree(text));
    if (pass == 1) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s%s", rule, own));
  }
  PetscFunctionReturn(0);
}

/* One line naming the option instead of PETSc's traceback: the first call of an error has its message */
static PetscErrorCode DriverErrorHandler(MPI_Comm comm, int line, const char *func, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  char        out[4096];
  const char *text = NULL;
  PetscMPIInt rank = 0;

  (void)line;
  (void)file;
  (void)ctx;
  if (p != PETSC_ERROR_INITIAL) return n;
  if (comm != MPI_COMM_NULL) (void)MPI_Comm_rank(comm, &rank);
  if (rank) return n; /* a collective error: rank 0 of its communicator says it */
  if (!mess || !mess[strspn(mess, " \t\n")]) {
    if (PetscErrorMessage(n, &text, NULL) || !text) text = "PETSc error";
    mess = text;
  }
  if (n == PETSC_ERR_MEM) /* PETSc's message is empty or the function's name: say what to change */
    snprintf(out, sizeof(out), "Out of memory in %s: the run asks for more than there is; ask for fewer particles (-spam_lattice_n, -spam_channel_n, -spam_tube_n), members (-spam_ensemble) or tangent vectors (-spam_lyapunov)", func ? func : "spam");
  else if (SpamOptionsErrorMessage(NULL, mess, out, sizeof(out))) snprintf(out, sizeof(out), "%s", mess);
  for (char *c = out; *c; c++)
    if (*c == '\n') *c = ' ';
  fprintf(stderr, "spam: %s\n", out);
  (void)fflush(stderr);
  return n;
}

/* An option given twice on the command line with different values is a mistake, as within an options file: PETSc
   would keep the last silently. A key's value is the next word unless that is a key itself. */
static PetscErrorCode DriverCheckTwice(int argc, char **argv)
{
  PetscFunctionBegin;
  for (int k = 1; k < argc; k++) {
    PetscBool   key;
    const char *val;
    PetscCall(PetscOptionsValidKey(argv[k], &key));
    if (!key) continue;
    val = "";
    if (k + 1 < argc) {
      PetscCall(PetscOptionsValidKey(argv[k + 1], &key));
      if (!key) val = argv[k + 1];
    }
    for (int m = k + 1; m < argc; m++) {
      const char *val2 = "";
      if (strcmp(argv[m], argv[k])) continue;
      if (m + 1 < argc) {
        PetscCall(PetscOptionsValidKey(argv[m + 1], &key));
        if (!key) val2 = argv[m + 1];
      }
      PetscCheck(!strcmp(val, val2), PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s is given twice on the command line, as '%s' and '%s': keep one (the command line overrides an options file's value)", argv[k], val, val2);
    }
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode DriverRun(int argc, char **argv, int nfiles, char **files, PetscBool helping, PetscBool *unstable, PetscInt *stopped)
{
  SpamSim      sim;
  PetscBool    view = PETSC_FALSE, debug = PETSC_FALSE;
  const char **names;
  PetscInt     nnames = 0;

  PetscFunctionBegin;
  /* errors as one line, unless a traceback is asked for (PETSc's -on_error_* set their own handlers) */
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-spam_debug", &debug, NULL));
  for (int k = 1; k < argc; k++)
    if (!strncmp(argv[k], "-on_error_", 10)) debug = PETSC_TRUE;
  if (!debug) PetscCall(PetscPushErrorHandler(DriverErrorHandler, NULL));
  PetscCall(DriverCheckTwice(argc, argv));
  /* the files first, then the command line again on top: it overrides them wherever it stands */
  for (int k = 0; k < nfiles; k++) PetscCall(SpamOptionsInsertFile(NULL, files[k]));
  if (nfiles && argc > 1) PetscCall(PetscOptionsInsertArgs(NULL, argc - 1, argv + 1));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-spam_view", &view, NULL));
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  /* one given on the command line and not read by the end of set-up is a mistake (-help reads everything) */
  PetscCall(PetscMalloc1(argc, &names));
  for (int k = 1; k < argc; k++) {
    PetscBool key;
    PetscCall(PetscOptionsValidKey(argv[k], &key));
    if (key) names[nnames++] = argv[k];
  }
  if (!helping) PetscCall(SpamSimSetCheckUnused(sim, nnames, names, PETSC_TRUE));
  PetscCall(PetscFree(names));
  PetscCall(SpamSimSetUp(sim));
  if (helping) {
    PetscCall(DriverPrintHelp());
    PetscCall(SpamSimDestroy(&sim));
    PetscFunctionReturn(0);
  }
  if (view) PetscCall(SpamSimView(sim, PETSC_VIEWER_STDOUT_WORLD));
  /* SIGINT and SIGTERM stop the run after the present step, whole (README "Stopping a run") */
  PetscCall(SpamSignalsPush());
  PetscCall(SpamSimSolve(sim));
  PetscCall(SpamSignalsPop());
  PetscCall(SpamSimGetStopSignal(sim, stopped, NULL));
  PetscCall(SpamSimViewFigures(sim, PETSC_VIEWER_STDOUT_WORLD));
  {
    PetscReal u = 0.0;
    PetscBool found;
    PetscCall(SpamSimGetFigure(sim, "unstable", &u, &found));
    *unstable = (PetscBool)(found && u != 0.0);
  }
  PetscCall(SpamSimDestroy(&sim));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr;
  PetscMPIInt    size    = 1;
  PetscBool      helping = PETSC_FALSE, unstable = PETSC_FALSE;
  PetscInt       stopped = 0;
  char         **files;
  int            nfiles = 0, kept = 1;

  /* -options_file FILE is spam's to read (SpamOptionsInsertFile): PETSc must not see it */
  files = (char **)malloc(sizeof(char *) * (size_t)argc);
  if (!files) return 1;
  for (int k = 1; k < argc; k++) {
    if (!strcmp(argv[k], "-options_file") && k + 1 < argc) {
      files[nfiles++] = argv[++k];
      continue;
    }
    if (!strcmp(argv[k], "-help") && !(k + 1 < argc && !strcmp(argv[k + 1], "intro"))) helping = PETSC_TRUE;
    argv[kept++] = argv[k];
  }
  for (int k = kept; k < argc; k++) argv[k] = NULL;
  argc = kept;
  if (helping) {
    PetscHelpPrintf = DriverHelpPrintf;
    vfprintf_petsc  = PetscVFPrintf;
    PetscVFPrintf   = DriverHelpVFPrintf;
  }

  ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  {
    PetscBool classes = PETSC_FALSE;
    (void)PetscOptionsGetBool(NULL, NULL, "-spam_option_classes", &classes, NULL);
    if (classes) { /* the table of README.md's "Continuing a run" */
      ierr = SpamOptionClassesView(NULL);
      free(files);
      free(help_text);
      return ierr ? 1 : (PetscFinalize() ? 1 : 0);
    }
  }
  ierr = DriverRun(argc, argv, nfiles, files, helping, &unstable, &stopped);
  free(files);
  free(help_text);
  if (ierr) {
    /* several ranks may not all have stopped: leave MPI to the launcher then, which ends them */
    (void)MPI_Comm_size(PETSC_COMM_WORLD, &size);
    if (size == 1) (void)PetscFinalize();
    return 1;
  }
  ierr = PetscFinalize();
  /* a run the library stopped as unstable has its figures and summary, and exit status 3; one stopped by a
     signal has them too, and the shell's status for that signal, 128 + its number: 130 SIGINT, 143 SIGTERM (README) */
  return ierr ? 1 : (stopped ? 128 + (int)stopped : (unstable ? 3 : 0));
}
