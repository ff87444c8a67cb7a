/* spam's options reader, in front of PETSc's: options files whose includes resolve relative to the including
   file, include cycles and values given twice in one file as errors, (name, value) pairs handed to
   PetscOptionsSetValue(); the check for options nothing read; an error message that names the option. */
#include <spam.h>
#include <petsc/private/petscimpl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define SPAM_OPTIONS_MAX_DEPTH 16

/* appends t to s (size len), cutting it short: PETSc 3.18's PetscStrlcat bounds by t's length, not the space left */
static void OptionsAppend(char s[], size_t len, const char t[])
{
  size_t used = strlen(s), add = strlen(t);

  if (used + 1 >= len) return;
  if (add > len - used - 1) add = len - used - 1;
  memcpy(s + used, t, add);
  s[used + add] = 0;
}

/* the files being read, outermost first: an include of one of them is a cycle */
typedef struct {
  char     path[SPAM_OPTIONS_MAX_DEPTH][PETSC_MAX_PATH_LEN];
  PetscInt depth;
} OptionsStack;

/* one option line of a file: what a second line of the same option is reported against */
typedef struct {
  char    *name;
  PetscInt line;
} OptionsSeen;

static PetscErrorCode OptionsReadWhole(const char path[], char **text, PetscBool *found)
{
  FILE  *fp;
  long   len;
  size_t got;

  PetscFunctionBegin;
  *text  = NULL;
  *found = PETSC_FALSE;
  {
    struct stat st;
    if (!stat(path, &st)) PetscCheck(!S_ISDIR(st.st_mode), PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "The options file %s is a directory", path);
  }
  fp = fopen(path, "rb");
  if (!fp) PetscFunctionReturn(0);
  PetscCheck(!fseek(fp, 0, SEEK_END) && (len = ftell(fp)) >= 0 && !fseek(fp, 0, SEEK_SET), PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "Cannot read the options file %s", path);
  PetscCall(PetscMalloc1((size_t)len + 1, text));
  got          = fread(*text, 1, (size_t)len, fp);
  (*text)[got] = 0;
  (void)fclose(fp);
  /* a binary file would be read as far as its first NUL, silently */
  if (strlen(*text) != got) {
    size_t at = strlen(*text);
    PetscCall(PetscFree(*text));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "The options file %s is not text (a NUL byte at offset %zu)", path, at);
  }
  *found = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* The next word of a line, as PETSc's files split them: blanks separate, a word in double quotes may hold blanks
   (the quotes are dropped), # outside quotes starts a comment. Returns NULL at the end of the line. */
static PetscErrorCode OptionsNextWord(char **at, const char file[], PetscInt line, char **word)
{
  char *s = *at;

  PetscFunctionBegin;
  *word = NULL;
  while (*s == ' ' || *s == '\t' || *s == '\r') s++;
  if (!*s || *s == '#') {
    *at = s;
    PetscFunctionReturn(0);
  }
  if (*s == '"') {
    char *end = strchr(s + 1, '"');
    PetscCheck(end, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s:%" PetscInt_FMT ": a double quote is not closed", file, line);
    *end  = 0;
    *word = s + 1;
    *at   = end + 1;
    PetscFunctionReturn(0);
  }
  *word = s;
  while (*s && *s != ' ' && *s != '\t' && *s != '\r' && *s != '#') s++;
  if (*s == '#') {
    *s  = 0; /* the comment starts here: nothing after it counts */
    *at = s;
  } else if (*s) {
    *s  = 0;
    *at = s + 1;
  } else *at = s;
  PetscFunctionReturn(0);
}

/* FILE named on a line of FROM: relative to FROM's directory; ~ and absolute paths as they are */
static PetscErrorCode OptionsResolve(const char from[], const char file[], char out[], size_t len)
{
  char        joined[PETSC_MAX_PATH_LEN];
  const char *slash = from ? strrchr(from, '/') : NULL;

  PetscFunctionBegin;
  if (file[0] == '/' || file[0] == '~' || !slash) PetscCall(PetscStrncpy(joined, file, sizeof(joined)));
  else PetscCall(PetscSNPrintf(joined, sizeof(joined), "%.*s/%s", (int)(slash - from), from, file));
  PetscCall(PetscGetFullPath(joined, out, len));
  PetscFunctionReturn(0);
}

static PetscErrorCode OptionsInsertFile(PetscOptions options, const char path[], OptionsStack *stack, const char from[], PetscInt fromline)
{
  char        *text, *line, *next, real[PETSC_MAX_PATH_LEN];
  PetscBool    found;
  PetscInt     lineno = 0, nseen = 0, maxseen = 0;
  OptionsSeen *seen = NULL;

  PetscFunctionBegin;
  PetscCall(OptionsReadWhole(path, &text, &found));
  if (from) PetscCheck(found, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "Cannot open the options file %s, included by -options_file on line %" PetscInt_FMT " of %s", path, fromline, from);
  else PetscCheck(found, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "Cannot open the options file %s", path);
  PetscCall(PetscGetRealPath(path, real));
  for (PetscInt k = 0; k < stack->depth; k++) {
    PetscBool same;
    PetscCall(PetscStrcmp(stack->path[k], real, &same));
    if (same) {
      char chain[4096] = "";
      for (PetscInt j = k; j < stack->depth; j++) {
        OptionsAppend(chain, sizeof(chain), stack->path[j]);
        OptionsAppend(chain, sizeof(chain), " -> ");
      }
      OptionsAppend(chain, sizeof(chain), real);
      PetscCall(PetscFree(text));
      SETERRQ(PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "Options files include each other in a cycle: %s (-options_file on line %" PetscInt_FMT " of %s)", chain, fromline, from);
    }
  }
  PetscCheck(stack->depth < SPAM_OPTIONS_MAX_DEPTH, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "Options files nested more than %d deep at %s", SPAM_OPTIONS_MAX_DEPTH, path);
  PetscCall(PetscStrncpy(stack->path[stack->depth++], real, PETSC_MAX_PATH_LEN));

  for (line = text; line; line = next) {
    char    *at, *words[4] = {NULL, NULL, NULL, NULL};
    PetscInt nwords = 0;

    lineno++;
    next = strchr(line, '\n');
    if (next) *next++ = 0;
    at = line;
    for (nwords = 0; nwords < 4; nwords++) {
      PetscCall(OptionsNextWord(&at, path, lineno, &words[nwords]));
      if (!words[nwords]) break;
    }
    if (!nwords) continue;
    if (words[0][0] == '-') {
      PetscBool valid, include, dup = PETSC_FALSE;
      PetscCall(PetscOptionsValidKey(words[0], &valid));
      PetscCheck(valid, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s:%" PetscInt_FMT ": %s is not an option name", path, lineno, words[0]);
      if (nwords > 1) {
        PetscCall(PetscOptionsValidKey(words[1], &valid));
        PetscCheck(!valid, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s:%" PetscInt_FMT ": two options on one line (%s %s): one option a line", path, lineno, words[0], words[1]);
      }
      PetscCheck(nwords <= 2, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s:%" PetscInt_FMT ": %s takes one value, got more (%s %s ...): put a value with blanks in double quotes", path, lineno, words[0], words[1], words[2]);
      PetscCall(PetscStrcasecmp(words[0], "-options_file", &include));
      if (include) {
        char inc[PETSC_MAX_PATH_LEN];
        PetscCheck(nwords == 2 && words[1][0], PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s:%" PetscInt_FMT ": -options_file takes a file name", path, lineno);
        PetscCall(OptionsResolve(path, words[1], inc, sizeof(inc)));
        PetscCall(OptionsInsertFile(options, inc, stack, path, lineno));
        continue;
      }
      /* a second value in the same file is a mistake: one of them is not what the author meant */
      for (PetscInt k = 0; k < nseen && !dup; k++) {
        PetscCall(PetscStrcasecmp(seen[k].name, words[0], &dup));
        PetscCheck(!dup, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s is given twice in %s, on lines %" PetscInt_FMT " and %" PetscInt_FMT ": keep one (an including file or the command line may override a value)", words[0], path, seen[k].line, lineno);
      }
      if (nseen == maxseen) {
        OptionsSeen *more;
        maxseen = maxseen ? 2 * maxseen : 32;
        PetscCall(PetscMalloc1(maxseen, &more));
        if (nseen) PetscCall(PetscArraycpy(more, seen, nseen));
        PetscCall(PetscFree(seen));
        seen = more;
      }
      PetscCall(PetscStrallocpy(words[0], &seen[nseen].name));
      seen[nseen++].line = lineno;
      PetscCall(PetscOptionsSetValue(options, words[0], nwords > 1 ? words[1] : NULL));
    } else {
      PetscBool alias;
      PetscCall(PetscStrcasecmp(words[0], "alias", &alias));
      PetscCheck(alias, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s:%" PetscInt_FMT ": expected -name [value] (or alias -new -old), got %s", path, lineno, words[0]);
      PetscCheck(nwords == 3, PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s:%" PetscInt_FMT ": alias takes two option names", path, lineno);
      PetscCall(PetscOptionsSetAlias(options, words[1], words[2]));
    }
  }
  for (PetscInt k = 0; k < nseen; k++) PetscCall(PetscFree(seen[k].name));
  PetscCall(PetscFree(seen));
  PetscCall(PetscFree(text));
  stack->depth--;
  PetscFunctionReturn(0);
}

/*@C
  SpamOptionsCheckFinite - Stops with an error naming the option if a value of spam's or the TS's options (-spam_*,
  -ts_*) is a number that is not finite (nan, inf, 1e999), in any element of a list

  Not collective (every rank holds the same options)

  Input Parameters:
+ comm - the communicator of the error
- options - the database (NULL: the global one)

  Notes:
  No option of spam takes a non-finite number, nor an integer beyond PetscInt (PETSc would wrap it); the options whose values are text (names of files, figures, the
  run, pair rules) are not looked at. Called at the end of SpamSimSetFromOptions(), after the checks that have a
  message of their own.

  Level: developer

.seealso: SpamSimSetFromOptions()
@*/
PetscErrorCode SpamOptionsCheckFinite(MPI_Comm comm, PetscOptions options)
{
  static const char *const text[] = {"-spam_name", "-spam_summary", "-spam_output", "-spam_headline", "-spam_rule_", "-spam_particles_file", "-spam_ref_", "-spam_theory_", "-spam_unused"};
  char                    *all, *at;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetAll(options, &all));
  /* names have no blanks; a value with blanks is text, which is skipped anyway */
  for (at = all; *at;) {
    char     *name = at, *value, save;
    size_t    n    = strcspn(at, " ");
    PetscBool look = PETSC_FALSE;

    at += n;
    save = *at;
    *at  = 0;
    if (!strncmp(name, "-spam_", 6) || !strncmp(name, "-ts_", 4)) look = PETSC_TRUE;
    for (size_t k = 0; k < sizeof(text) / sizeof(text[0]) && look; k++)
      if (!strncmp(name, text[k], strlen(text[k]))) look = PETSC_FALSE;
    *at = save;
    while (*at == ' ') at++;
    value = at;
    if (*value == '-' && value[1] && !(value[1] >= '0' && value[1] <= '9') && value[1] != '.' && !strchr("iInN", value[1])) continue; /* the next name: a flag */
    n = strcspn(at, " ");
    at += n;
    if (look) {
      char   tok[128];
      size_t s = 0;
      while (s < n) {
        size_t l = strcspn(value + s, ",");
        if (l > n - s) l = n - s;
        if (l && l < sizeof(tok)) {
          char  *end;
          double v;
          PetscCall(PetscStrncpy(tok, value + s, l + 1));
          v = strtod(tok, &end);
          if (end != tok && !*end && PetscIsInfOrNanReal((PetscReal)v)) {
            char opt[256];
            PetscCall(PetscStrncpy(opt, name, PetscMin(sizeof(opt), strcspn(name, " ") + 1)));
            PetscCall(PetscFree(all));
            SETERRQ(comm, PETSC_ERR_ARG_OUTOFRANGE, "%s: '%s' is not a finite number", opt, tok);
          }
          /* PETSc casts an integer's text to PetscInt unchecked: 2147483648 would become -2147483648 */
          if (end != tok && !*end && tok[strspn(tok, "+-0123456789")] == 0 && PetscAbsReal((PetscReal)v) > (PetscReal)PETSC_MAX_INT) {
            char opt[256];
            PetscCall(PetscStrncpy(opt, name, PetscMin(sizeof(opt), strcspn(name, " ") + 1)));
            PetscCall(PetscFree(all));
            SETERRQ(comm, PETSC_ERR_ARG_OUTOFRANGE, "%s: '%s' does not fit an integer (at most %" PetscInt_FMT " in magnitude; a real this large is written with an exponent, e.g. %.3g)", opt, tok, PETSC_MAX_INT, v);
          }
        }
        s += l + 1;
      }
    }
    while (*at == ' ') at++;
  }
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

/*@C
  SpamOptionsCopy - Copies every option of one database into another as (name, value) pairs, so that no value is
  ever read again as text (a value with blanks stays one value)

  Not collective

  Input Parameters:
+ from - the database copied (NULL: the global one); which of its options count as used does not change
- to - the database that receives them (its own options of the same names are replaced)

  Notes:
  PETSc 3.18 has no copy of a database: its text (PetscOptionsGetAll()) is walked name by name, each value taken
  from the database itself (PetscOptionsLeftGet() for those not yet used, PetscOptionsFindPair() for the others,
  which marks nothing new), and its length skipped.

  Level: developer

.seealso: SpamOptionsInsertFile()
@*/
PetscErrorCode SpamOptionsCopy(PetscOptions from, PetscOptions to)
{
  char    *all, *at, **lnames, **lvalues;
  PetscInt nleft;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetAll(from, &all));
  PetscCall(PetscOptionsLeftGet(from, &nleft, &lnames, &lvalues));
  for (at = all; *at;) {
    char        name[512];
    const char *value = NULL;
    size_t      n     = strcspn(at, " "), vlen;
    PetscBool   found = PETSC_FALSE;

    PetscCheck(at[0] == '-' && n < sizeof(name), PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cannot copy the options database at: %.40s", at);
    PetscCall(PetscStrncpy(name, at, n + 1));
    for (PetscInt k = 0; k < nleft && !found; k++) {
      PetscCall(PetscStrcasecmp(lnames[k], name + 1, &found));
      if (found) value = lvalues[k];
    }
    if (!found) PetscCall(PetscOptionsFindPair(from, NULL, name, &value, &found)); /* used already: nothing changes */
    PetscCheck(found, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cannot copy the option %s", name);
    at += n;
    if (value) {
      PetscCall(PetscStrlen(value, &vlen));
      PetscCheck(at[0] == ' ' && !strncmp(at + 1, value, vlen), PETSC_COMM_SELF, PETSC_ERR_PLIB, "Cannot copy the option %s", name);
      at += 1 + vlen;
    }
    while (*at == ' ') at++;
    PetscCall(PetscOptionsSetValue(to, name, value));
  }
  PetscCall(PetscOptionsLeftRestore(from, &nleft, &lnames, &lvalues));
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

/*@C
  SpamOptionsInsertFile - Inserts the options of a file into a database: one option a line, -name [value], # comments

  Not collective (every rank reads the file)

  Input Parameters:
+ options - the database (NULL: the global one)
- file - the options file

  Notes:
  A line -options_file OTHER includes OTHER at that point, named relative to the directory of the file that
  includes it (absolute and ~ paths as they are); later lines override the included file's values. Include cycles
  are an error naming the files. An option given twice in one file is an error naming both lines. A value with
  blanks goes in double quotes; # outside quotes starts a comment. Values go to PetscOptionsSetValue() as they
  are, never re-read as text. Options that PETSc reads inside PetscInitialize() only (-log_view, -malloc_debug)
  have no effect from a file inserted afterwards.

  Level: intermediate

.seealso: SpamInitialize(), SpamOptionsCheckUnused()
@*/
PetscErrorCode SpamOptionsInsertFile(PetscOptions options, const char file[])
{
  OptionsStack *stack;
  char          full[PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  PetscValidCharPointer(file, 2);
  PetscCall(PetscNew(&stack));
  PetscCall(OptionsResolve(NULL, file, full, sizeof(full)));
  PetscCall(OptionsInsertFile(options, full, stack, NULL, 0));
  PetscCall(PetscFree(stack));
  PetscFunctionReturn(0);
}

/*@C
  SpamInitialize - PetscInitialize() with the -options_file arguments read by SpamOptionsInsertFile()

  Collective on MPI_COMM_WORLD

  Input Parameters:
+ argc - the argument count
. argv - the arguments; every -options_file FILE pair is taken out before PetscInitialize() sees it
. file - as for PetscInitialize()
- help - as for PetscInitialize()

  Notes:
  The files are read after PetscInitialize() in the order given, then the other command-line options are
  inserted again on top, so the command line overrides the files wherever it stands.

  Level: beginner

.seealso: SpamOptionsInsertFile(), PetscInitialize()
@*/
PetscErrorCode SpamInitialize(int *argc, char ***argv, const char file[], const char help[])
{
  char **files  = NULL;
  int    nfiles = 0, kept = 1;

  PetscFunctionBegin;
  if (argc && argv && *argc > 1) {
    files = (char **)malloc(sizeof(char *) * (size_t)*argc);
    if (!files) PetscFunctionReturn(PETSC_ERR_MEM);
    for (int k = 1; k < *argc; k++) {
      if (!strcmp((*argv)[k], "-options_file") && k + 1 < *argc) {
        files[nfiles++] = (*argv)[++k];
        continue;
      }
      (*argv)[kept++] = (*argv)[k];
    }
    for (int k = kept; k < *argc; k++) (*argv)[k] = NULL;
    *argc = kept;
  }
  PetscCall(PetscInitialize(argc, argv, file, help));
  for (int k = 0; k < nfiles; k++) PetscCall(SpamOptionsInsertFile(NULL, files[k]));
  if (nfiles && *argc > 1) PetscCall(PetscOptionsInsertArgs(NULL, *argc - 1, *argv + 1));
  free(files);
  PetscFunctionReturn(0);
}

/* PETSc's own options, read by PetscInitialize(), PetscFinalize() or at the end of a solve, and figures' names */
static PetscErrorCode OptionsExempt(const char name[], PetscBool *exempt)
{
  static const char *const prefixes[] =
    {"spam_ref_", "spam_theory_",  "help",    "info",  "log_", "options_",   "malloc",       "on_error_",   "no_signal_handler",       "start_in_debugger", "debugger_", "stop_for_debugger",    "fp_trap", "version", "petsc_",
     "mpi_",      "display",       "viewer_", "draw_", "nox",  "checkstack", "objects_dump", "memory_view", "check_pointer_intensity", "use_gpu_aware_mpi", "device_",   "root_device_context_", "saws_",   "history", "skip_petscrc",
     "x_virtual", "error_output_", NULL};
  const char *n = name[0] == '-' ? name + 1 : name;

  PetscFunctionBegin;
  *exempt = PETSC_FALSE;
  for (PetscInt k = 0; prefixes[k] && !*exempt; k++) *exempt = (PetscBool)!strncmp(n, prefixes[k], strlen(prefixes[k]));
  /* viewer options (-x_view, -x_view_y) are read when there is something to view, often at the end */
  if (!*exempt) *exempt = (PetscBool)(strstr(n, "_view") != NULL);
  PetscFunctionReturn(0);
}

/*@C
  SpamOptionsCheckUnused - Stops with an error naming options that nothing has read: misspellings, most likely

  Collective

  Input Parameters:
+ comm - the communicator of the error
. options - the database (NULL: the global one)
. n - the number of names given by the user directly (command line, keywords)
. strict - those names, with or without the dash: one of them unused is an error
- print - print a warning for each unused option that is only a warning

  Options Database Key:
. -spam_unused <error,warn,ignore> - what an unused option of the strict ones is: an error (the default), a warning, nothing

  Notes:
  Call it once every object has read its options (after set-up). Unused options outside the strict list (from
  options files: a scene may set options a variant does not use) are warnings. -spam_ref_* and -spam_theory_*
  (read with the figures), PETSc's global options (-log_view, -malloc_*, -on_error_*, -help, -info, ...) and
  viewer options (-x_view, read at the end of a solve) are never reported.

  Level: intermediate

.seealso: SpamOptionsInsertFile(), SpamInitialize()
@*/
PetscErrorCode SpamOptionsCheckUnused(MPI_Comm comm, PetscOptions options, PetscInt n, const char *const strict[], PetscBool print)
{
  static const char *const modes[] = {"error", "warn", "ignore", "SpamUnused", "SPAM_UNUSED_", NULL};
  PetscInt                 mode = 0, nleft, nbad      = 0;
  char                   **names, **values, bad[1024] = "";
  PetscBool                set;
  PetscMPIInt              rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscOptionsGetEList(options, NULL, "-spam_unused", modes, 3, &mode, &set));
  if (mode == 2) PetscFunctionReturn(0);
  PetscCall(PetscOptionsLeftGet(options, &nleft, &names, &values));
  for (PetscInt k = 0; k < nleft; k++) {
    PetscBool exempt, direct = PETSC_FALSE;
    PetscCall(OptionsExempt(names[k], &exempt));
    if (exempt) continue;
    for (PetscInt j = 0; j < n && !direct; j++) PetscCall(PetscStrcasecmp(names[k], strict[j][0] == '-' ? strict[j] + 1 : strict[j], &direct));
    if (direct && mode == 0) {
      if (nbad++) OptionsAppend(bad, sizeof(bad), ", ");
      OptionsAppend(bad, sizeof(bad), "-");
      OptionsAppend(bad, sizeof(bad), names[k]);
    } else if (print) PetscCall(PetscFPrintf(comm, PETSC_STDERR, "spam: warning: -%s%s%s is set%s but nothing read it\n", names[k], values[k] ? " " : "", values[k] ? values[k] : "", direct ? "" : " by an options file"));
  }
  PetscCall(PetscOptionsLeftRestore(options, &nleft, &names, &values));
  PetscCheck(!nbad, comm, PETSC_ERR_ARG_WRONG, "%s %s given but nothing read %s (misspelled? -help lists the options; -spam_unused warn runs anyway)", bad, nbad > 1 ? "are" : "is", nbad > 1 ? "them" : "it");
  PetscFunctionReturn(0);
}

/* the options that hold VALUE and have been read: the one whose conversion failed is among them. An empty VALUE
   stands for two cases PETSc's text cannot show: no value at all (-ts_type '') and an empty element of a list
   (1,,2 or ","), told apart by EMPTY_ELEMENT. */
static PetscErrorCode OptionsWithValue(PetscOptions options, const char value[], PetscBool empty_element, char out[], size_t len)
{
  char *all, *s, *next;

  PetscFunctionBegin;
  out[0] = 0;
  /* PETSc has no list of every option with its use; its text of them all is -name value -flag ..., and the names
     are what it is read for here */
  PetscCall(PetscOptionsGetAll(options, &all));
  for (s = strtok(all, " "); s;) {
    PetscBool key, same = PETSC_FALSE, used = PETSC_FALSE;
    next = strtok(NULL, " ");
    PetscCall(PetscOptionsValidKey(s, &key));
    if (!key) {
      s = next;
      continue;
    }
    if (next) PetscCall(PetscOptionsValidKey(next, &key));
    if (!next || key) { /* s is a flag: the option given without a value */
      if (!value[0] && !empty_element) {
        PetscCall(PetscOptionsUsed(options, s + 1, &used));
        if (used) {
          if (out[0]) PetscCall(PetscStrlcat(out, " or ", len));
          PetscCall(PetscStrlcat(out, s, len));
        }
      }
      s = next;
      continue;
    }
    if (empty_element) same = (PetscBool)(next[0] == ',' || next[strlen(next) - 1] == ',' || strstr(next, ",,"));
    else PetscCall(PetscStrcmp(next, value, &same));
    if (!same && value[0]) { /* an element of an array: 6,x */
      size_t      vl = strlen(value);
      const char *e  = next;
      for (; e && !same; e = strchr(e, ',') ? strchr(e, ',') + 1 : NULL) same = (PetscBool)(!strncmp(e, value, vl) && (e[vl] == ',' || !e[vl]));
    }
    if (same) PetscCall(PetscOptionsUsed(options, s + 1, &used)); /* PETSc 3.18 finds names without the dash here */
    if (used) {                                                   /* several options with this value: name them all, PETSc does not say which it was reading */
      if (out[0]) PetscCall(PetscStrlcat(out, " or ", len));
      PetscCall(PetscStrlcat(out, s, len));
    }
    s = strtok(NULL, " ");
  }
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

/*@C
  SpamOptionsErrorMessage - PETSc's message for a value it could not read, restated to name the option: "-spam_h: 'abc' is not a real number"

  Not collective

  Input Parameters:
+ options - the database the value was read from (NULL: the global one)
- mess - PETSc's message

  Output Parameter:
. out - the message naming the option, or PETSc's message as it is when it is not about a value or the option is not found

  Input Parameter:
. len - the size of out

  Level: developer

.seealso: SpamOptionsCheckUnused()
@*/
PetscErrorCode SpamOptionsErrorMessage(PetscOptions options, const char mess[], char out[], size_t len)
{
  static const struct {
    const char *head, *tail, *what;
  } forms[] = {
    {"Input string ", " has no numeric value", "is not a real number"},
    {"Input string ", " has no integer value (do not include . in it)", "is not an integer"},
    {"Unknown logical value: ", "", "is not a truth value (true, false, yes, no, 1, 0)"},
    {"Unknown TS type: ", "", "is not a known type (-help lists them)"},
    {"Unknown TSAdapt type \"", "\" given", "is not a known type (-help lists them)"},
    {"Unknown type. Check for miss-spelling or missing package: ", "", "is not a known type (-help lists them)"},
  };
  char value[256], name[256];

  PetscFunctionBegin;
  PetscCall(PetscStrncpy(out, mess ? mess : "", len));
  if (!mess) PetscFunctionReturn(0);
  if (strstr(mess, "tring of length zero has no numerical value")) { /* a list with an empty element (reals: "String", ints: "character string") */
    PetscCall(OptionsWithValue(options, "", PETSC_TRUE, name, sizeof(name)));
    if (name[0]) PetscCall(PetscSNPrintf(out, len, "%s: a list with an empty element (numbers separated by single commas, e.g. 0,-1)", name));
    PetscFunctionReturn(0);
  }
  for (size_t f = 0; f < sizeof(forms) / sizeof(forms[0]); f++) {
    size_t hl = strlen(forms[f].head), tl = strlen(forms[f].tail), ml = strlen(mess), vl;
    if (ml < hl + tl || strncmp(mess, forms[f].head, hl) || strcmp(mess + ml - tl, forms[f].tail)) continue;
    vl = ml - hl - tl;
    if (vl >= sizeof(value)) break;
    memcpy(value, mess + hl, vl);
    value[vl] = 0;
    PetscCall(OptionsWithValue(options, value, PETSC_FALSE, name, sizeof(name)));
    if (name[0]) PetscCall(PetscSNPrintf(out, len, "%s: '%s' %s", name, value, forms[f].what));
    break;
  }
  PetscFunctionReturn(0);
}
