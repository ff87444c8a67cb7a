/* Figures and the JSON summary: the run's figures, their references (monitor/references.c), its cost,
   and every option in the database. Written to FILE.part and renamed, so no half-written summary remains. */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include <spam/impl/simimpl.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* The figure named name, created if new (its value released if it had one). */
static PetscErrorCode FigureSlot(SpamSim sim, const char name[], SpamFigure **fig)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < sim->nfigures; k++) {
    PetscBool same;
    PetscCall(PetscStrcmp(sim->figures[k].name, name, &same));
    if (same) {
      *fig = &sim->figures[k];
      PetscCall(PetscFree((*fig)->list));
      PetscCall(PetscFree((*fig)->string));
      (*fig)->nlist = 0;
      PetscFunctionReturn(0);
    }
  }
  if (sim->nfigures == sim->capfigures) {
    sim->capfigures = PetscMax(2 * sim->capfigures, 32);
    PetscCall(PetscRealloc(sizeof(SpamFigure) * sim->capfigures, &sim->figures));
  }
  *fig = &sim->figures[sim->nfigures++];
  PetscCall(PetscMemzero(*fig, sizeof(**fig)));
  PetscCall(PetscStrncpy((*fig)->name, name, SPAM_NAME_LEN));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetFigure - Sets a figure of the run to a number (it appears in the summary and in SpamSimViewFigures())

  Not collective

  Input Parameters:
+ sim   - the simulation
. name  - the figure's name, snake_case
- value - its value

  Level: intermediate

.seealso: SpamSimSetFigureList(), SpamSimSetFigureString(), SpamSimGetFigure()
@*/
PetscErrorCode SpamSimSetFigure(SpamSim sim, const char name[], PetscReal value)
{
  SpamFigure *fig;

  PetscFunctionBegin;
  PetscCall(FigureSlot(sim, name, &fig));
  fig->kind  = SPAM_FIGURE_NUMBER;
  fig->value = value;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetFigureList - Sets a figure of the run to a list of numbers (e.g. a spectrum)

  Not collective

  Input Parameters:
+ sim    - the simulation
. name   - the figure's name, snake_case
. n      - the list's length
- values - the numbers (copied)

  Level: intermediate

.seealso: SpamSimSetFigure(), SpamSimSetFigureString()
@*/
PetscErrorCode SpamSimSetFigureList(SpamSim sim, const char name[], PetscInt n, const PetscReal values[])
{
  SpamFigure *fig;

  PetscFunctionBegin;
  PetscCheck(n >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Figure %s: a list of %" PetscInt_FMT " numbers", name, n);
  PetscCall(FigureSlot(sim, name, &fig));
  fig->kind  = SPAM_FIGURE_LIST;
  fig->nlist = n;
  fig->value = n ? values[0] : 0.0;
  PetscCall(PetscMalloc1(n + 1, &fig->list));
  PetscCall(PetscArraycpy(fig->list, values, n));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetFigureString - Sets a figure of the run to a string (e.g. why a run stopped)

  Not collective

  Input Parameters:
+ sim   - the simulation
. name  - the figure's name, snake_case
- value - the text (copied)

  Level: intermediate

.seealso: SpamSimSetFigure(), SpamSimSetFigureList()
@*/
PetscErrorCode SpamSimSetFigureString(SpamSim sim, const char name[], const char value[])
{
  SpamFigure *fig;

  PetscFunctionBegin;
  PetscCall(FigureSlot(sim, name, &fig));
  fig->kind = SPAM_FIGURE_STRING;
  PetscCall(PetscStrallocpy(value ? value : "", &fig->string));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetFigure - Gets a figure of the run that is a number

  Not collective

  Input Parameters:
+ sim  - the simulation
- name - the figure's name

  Output Parameters:
+ value - its value
- found - whether the run has that figure as a number

  Level: intermediate

.seealso: SpamSimSetFigure(), SpamSimSolve()
@*/
PetscErrorCode SpamSimGetFigure(SpamSim sim, const char name[], PetscReal *value, PetscBool *found)
{
  PetscFunctionBegin;
  *found = PETSC_FALSE;
  for (PetscInt k = 0; k < sim->nfigures; k++) {
    PetscBool same;
    PetscCall(PetscStrcmp(sim->figures[k].name, name, &same));
    if (same && sim->figures[k].kind == SPAM_FIGURE_NUMBER) {
      *value = sim->figures[k].value;
      *found = PETSC_TRUE;
      break;
    }
  }
  PetscFunctionReturn(0);
}

/* Releases the figures' lists and strings, then the figures. */
PetscErrorCode SpamSimFiguresDestroy(SpamSim sim)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < sim->nfigures; k++) {
    PetscCall(PetscFree(sim->figures[k].list));
    PetscCall(PetscFree(sim->figures[k].string));
  }
  PetscCall(PetscFree(sim->figures));
  sim->nfigures = sim->capfigures = 0;
  PetscFunctionReturn(0);
}

static void JSONString(FILE *fp, const char *s)
{
  fputc('"', fp);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') fputc('\\', fp);
    if ((unsigned char)*s < 0x20) continue;
    fputc(*s, fp);
  }
  fputc('"', fp);
}

static void JSONNumber(FILE *fp, PetscReal v)
{
  if (PetscIsInfOrNanReal(v)) fprintf(fp, "null");
  else fprintf(fp, "%.17g", (double)v);
}

static void JSONFigure(FILE *fp, const SpamFigure *fig)
{
  switch (fig->kind) {
  case SPAM_FIGURE_NUMBER: JSONNumber(fp, fig->value); break;
  case SPAM_FIGURE_STRING: JSONString(fp, fig->string); break;
  case SPAM_FIGURE_LIST:
    fputc('[', fp);
    for (PetscInt q = 0; q < fig->nlist; q++) {
      if (q) fprintf(fp, ", ");
      JSONNumber(fp, fig->list[q]);
    }
    fputc(']', fp);
    break;
  }
}

/* "-a 1 -b -2.5 -flag" as JSON members; a token is an option when '-' is followed by a letter. */
static void JSONOptions(FILE *fp, const char *all)
{
  char        buf[4096];
  PetscBool   first = PETSC_TRUE, pending = PETSC_FALSE;
  const char *p = all;

  fprintf(fp, "{");
  while (*p) {
    const char *q;
    size_t      len;
    while (*p == ' ') p++;
    if (!*p) break;
    q = p;
    while (*q && *q != ' ') q++;
    len = (size_t)(q - p) < sizeof(buf) - 1 ? (size_t)(q - p) : sizeof(buf) - 1;
    memcpy(buf, p, len);
    buf[len] = 0;
    if (buf[0] == '-' && ((buf[1] >= 'a' && buf[1] <= 'z') || (buf[1] >= 'A' && buf[1] <= 'Z') || buf[1] == '_')) {
      if (pending) fprintf(fp, "true");
      fprintf(fp, "%s", first ? "" : ", ");
      JSONString(fp, buf + 1);
      fprintf(fp, ": ");
      first   = PETSC_FALSE;
      pending = PETSC_TRUE;
    } else if (pending) {
      JSONString(fp, buf);
      pending = PETSC_FALSE;
    }
    p = q;
  }
  if (pending) fprintf(fp, "true");
  fprintf(fp, "}");
}

/* The figures that have a seed's value (kind 0), whose seed's value is at other parameters than the run's (as
   true or false: 1), with the parameters it belongs to (2), the continuum's value (3) and where it comes from (4), as
   JSON members. */
static PetscErrorCode JSONReferences(FILE *fp, SpamSim sim, PetscInt kind)
{
  PetscInt n = 0;

  PetscFunctionBegin;
  for (PetscInt k = 0; k < sim->nfigures; k++) {
    SpamFigureRefs r;
    PetscCall(SpamFigureReferences(sim, sim->figures[k].name, &r));
    if (kind <= 2 ? !r.has_seed || (kind == 2 && !r.seed_at[0] && !r.seed_state[0]) : !r.has_theory) continue;
    fprintf(fp, "%s\n    ", n++ ? "," : "");
    JSONString(fp, sim->figures[k].name);
    fprintf(fp, ": ");
    switch (kind) {
    case 0: JSONNumber(fp, r.seed); break;
    case 1: fprintf(fp, "%s", r.seed_other ? "true" : "false"); break;
    case 2:
      fprintf(fp, "{\"seed\": ");
      JSONString(fp, r.seed_at);
      fprintf(fp, ", \"state\": ");
      JSONString(fp, r.seed_state);
      fprintf(fp, ", \"differs\": ");
      JSONString(fp, r.seed_differs);
      fprintf(fp, "}");
      break;
    case 3: JSONNumber(fp, r.theory); break;
    default: JSONString(fp, r.theory_formula);
    }
  }
  PetscFunctionReturn(0);
}

/* The summary's header up to its monitors' sections, with the cost SpamSimGetCost() gave (collective, so taken
   before); rank 0 only. */
static PetscErrorCode SummaryHead(SpamSim sim, FILE *fp, const char *all, PetscMPIInt size, PetscReal wall, PetscInt64 rhs, PetscInt64 pairs)
{
  PetscFunctionBegin;
  fprintf(fp, "{\n  \"spam_version\": \"%d.%d\",\n  \"scene\": ", SPAM_VERSION_MAJOR, SPAM_VERSION_MINOR);
  JSONString(fp, sim->scene.type);
  fprintf(fp, ",\n  \"name\": ");
  JSONString(fp, sim->run_name[0] ? sim->run_name : sim->scene.type);
  fprintf(fp, ",\n  \"particles\": %" PetscInt_FMT ",\n  \"ranks\": %d,\n  \"headline\": [", sim->particles.nglobal, size);
  for (PetscInt k = 0; k < sim->nheadline; k++) {
    if (k) fprintf(fp, ", ");
    JSONString(fp, sim->headline[k]);
  }
  fprintf(fp, "],\n  \"figures\": {");
  for (PetscInt k = 0; k < sim->nfigures; k++) {
    fprintf(fp, "%s\n    ", k ? "," : "");
    JSONString(fp, sim->figures[k].name);
    fprintf(fp, ": ");
    JSONFigure(fp, &sim->figures[k]);
  }
  /* the seed's values (reference), flagged where the run's parameters are not the seed's, and the continuum's */
  fprintf(fp, "\n  },\n  \"reference\": {");
  PetscCall(JSONReferences(fp, sim, 0));
  fprintf(fp, "\n  },\n  \"reference_at_other_parameters\": {");
  PetscCall(JSONReferences(fp, sim, 1));
  fprintf(fp, "\n  },\n  \"reference_parameters\": {");
  PetscCall(JSONReferences(fp, sim, 2));
  fprintf(fp, "\n  },\n  \"theory\": {");
  PetscCall(JSONReferences(fp, sim, 3));
  fprintf(fp, "\n  },\n  \"theory_source\": {");
  PetscCall(JSONReferences(fp, sim, 4));
  fprintf(fp, "\n  },\n  \"cost\": {\n    \"wall_seconds\": ");
  JSONNumber(fp, wall);
  fprintf(fp, ",\n    \"rhs_evaluations\": %lld,\n    \"pair_evaluations\": %lld,\n    \"rebuilds\": %lld,\n    \"step_redos\": %lld", (long long)rhs, (long long)pairs, (long long)sim->rebuilds, (long long)sim->redos);
  /* the Verlet skin adapts where a fixed step would have stopped (solve.c): where it went */
  fprintf(fp, ",\n    \"skin_start\": ");
  JSONNumber(fp, sim->lists.skin_start);
  fprintf(fp, ",\n    \"skin_final\": ");
  JSONNumber(fp, sim->lists.skin);
  fprintf(fp, ",\n    \"skin_max\": ");
  JSONNumber(fp, sim->lists.skin_max);
  fprintf(fp, ",\n    \"skin_changes\": %lld,\n    \"skin_history\": [", (long long)sim->lists.skin_changes);
  for (PetscInt k = 0; k < sim->lists.skin_nhist; k++) {
    fprintf(fp, "%s[%" PetscInt_FMT ", ", k ? ", " : "", sim->lists.skin_hist_step[k]);
    JSONNumber(fp, sim->lists.skin_hist[k]);
    fprintf(fp, "]");
  }
  fprintf(fp, "]\n  },\n  \"options\": ");
  JSONOptions(fp, all);
  PetscFunctionReturn(0);
}

/* Before the first step: the summary's directory must take a file (probed with FILE.part, removed again), so that a
   bad path stops the run before it costs anything; and (clear) a summary of an earlier run under the same name is removed,
   so that a run that fails or is killed leaves none that looks like its own. Collective. */
PetscErrorCode SpamSummaryPrepare(SpamSim sim, const char file[], PetscBool clear)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt rank;
  int         err = 0;
  char        part[PETSC_MAX_PATH_LEN + 8];

  PetscFunctionBegin;
  if (!file || !file[0]) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscSNPrintf(part, sizeof(part), "%s.part", file));
  if (rank == 0) {
    struct stat st;
    FILE       *fp = NULL;
    if (!stat(file, &st) && S_ISDIR(st.st_mode)) err = EISDIR; /* nor is a directory removed below */
    else if (!(fp = fopen(part, "w"))) err = errno ? errno : EIO;
    else {
      (void)fclose(fp);
      (void)remove(part);
      if (clear) (void)remove(file);
    }
  }
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(!err, comm, PETSC_ERR_FILE_OPEN, "Cannot write the summary -spam_summary %s: %s", file, strerror(err));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimWriteSummary - Writes the JSON summary: figures, references, cost, every option, the monitors' series; under FILE.part, then renamed

  Collective

  Input Parameters:
+ sim - the simulation
- file - the summary's name

  Level: beginner

.seealso: SpamSimSolve(), SpamSimViewFigures(), SpamSimGetSummary()
@*/
PetscErrorCode SpamSimWriteSummary(SpamSim sim, const char file[])
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt    rank, size;
  char           part[PETSC_MAX_PATH_LEN + 8], *all;
  FILE          *fp   = NULL;
  int            err  = 0;
  PetscErrorCode ierr = 0, jerr;
  PetscReal      wall;
  PetscInt64     rhs, pairs;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(SpamSimGetCost(sim, &wall, &rhs, &pairs));
  PetscCall(PetscOptionsGetAll(((PetscObject)sim)->options, &all));
  PetscCall(PetscSNPrintf(part, sizeof(part), "%s.part", file));
  if (rank == 0) {
    fp = fopen(part, "w");
    if (!fp) err = errno ? errno : EIO;
  }
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm)); /* every rank stops, not rank 0 alone before a collective */
  if (err) PetscCall(PetscFree(all));
  PetscCheck(!err, comm, PETSC_ERR_FILE_OPEN, "Cannot write the summary -spam_summary %s: %s", file, strerror(err));
  if (rank == 0) ierr = SummaryHead(sim, fp, all, size, wall, rhs, pairs);
  jerr = SpamSimMonitorsJSON(sim, fp); /* collective */
  if (!ierr) ierr = jerr;
  if (rank == 0) {
    /* on every failure the .part goes: no half-written summary stays behind */
    if (!ierr) fprintf(fp, "\n}\n");
    if (ferror(fp)) err = errno ? errno : EIO;
    if (fclose(fp) && !err) err = errno ? errno : EIO;
    if (!ierr && !err && rename(part, file)) err = errno ? errno : EIO;
    if (ierr || err) (void)remove(part);
  }
  PetscCall(PetscFree(all));
  PetscCall(ierr);
  PetscCheck(!err, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "Writing the summary -spam_summary %s failed: %s", file, strerror(err));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimGetSummary - The JSON summary (as SpamSimWriteSummary() writes it) as a string, on every rank

  Collective

  Input Parameter:
. sim - the simulation

  Output Parameter:
. json - the text; free it with PetscFree()

  Level: intermediate

.seealso: SpamSimWriteSummary()
@*/
PetscErrorCode SpamSimGetSummary(SpamSim sim, char **json)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt    rank, size;
  char          *mem   = NULL, *all;
  size_t         msize = 0;
  FILE          *fp    = NULL;
  long           len   = -1;
  PetscErrorCode ierr  = 0, jerr;
  PetscReal      wall;
  PetscInt64     rhs, pairs;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(SpamSimGetCost(sim, &wall, &rhs, &pairs));
  PetscCall(PetscOptionsGetAll(((PetscObject)sim)->options, &all));
  if (rank == 0) {
    fp = open_memstream(&mem, &msize);
    if (fp) ierr = SummaryHead(sim, fp, all, size, wall, rhs, pairs);
  }
  jerr = SpamSimMonitorsJSON(sim, fp); /* collective; fp NULL but on rank 0 */
  if (!ierr) ierr = jerr;
  if (rank == 0 && fp) {
    fprintf(fp, "\n}\n");
    if (fclose(fp) == 0 && !ierr) len = (long)msize;
  }
  PetscCall(PetscFree(all));
  PetscCallMPI(MPI_Bcast(&len, 1, MPI_LONG, 0, comm));
  if (len < 0) free(mem);
  PetscCall(ierr);
  PetscCheck(len >= 0 && len < PETSC_MPI_INT_MAX, comm, PETSC_ERR_MEM, "The summary could not be made in memory");
  PetscCall(PetscMalloc1((size_t)len + 1, json));
  if (rank == 0) PetscCall(PetscArraycpy(*json, mem, (size_t)len));
  free(mem);
  PetscCallMPI(MPI_Bcast(*json, (PetscMPIInt)len, MPI_CHAR, 0, comm));
  (*json)[len] = 0;
  PetscFunctionReturn(0);
}

/* One line of the table: the seed's value in parentheses where it is at other parameters than the run's, the
   theory's marked given where an option gave it; counts those for the notes below the table. */
static PetscErrorCode ViewFigure(SpamSim sim, PetscViewer viewer, const SpamFigure *fig, PetscInt *nother, PetscInt *ngiven)
{
  char           col[2][48];
  SpamFigureRefs r;

  PetscFunctionBegin;
  PetscCall(SpamFigureReferences(sim, fig->name, &r));
  if (!r.has_seed) PetscCall(PetscStrncpy(col[0], "-", sizeof(col[0])));
  else if (r.seed_other) PetscCall(PetscSNPrintf(col[0], sizeof(col[0]), "(%.6g)", (double)r.seed));
  else PetscCall(PetscSNPrintf(col[0], sizeof(col[0]), "%.6g", (double)r.seed));
  if (!r.has_theory) PetscCall(PetscStrncpy(col[1], "-", sizeof(col[1])));
  else PetscCall(PetscSNPrintf(col[1], sizeof(col[1]), r.theory_given ? "%.6g given" : "%.6g", (double)r.theory));
  if (fig->kind != SPAM_FIGURE_STRING) {
    *nother += r.has_seed && r.seed_other;
    *ngiven += r.has_theory && r.theory_given;
  }
  if (fig->kind == SPAM_FIGURE_NUMBER) PetscCall(PetscViewerASCIIPrintf(viewer, "%-42s %20.10g %14s %14s\n", fig->name, (double)fig->value, col[0], col[1]));
  else if (fig->kind == SPAM_FIGURE_STRING) PetscCall(PetscViewerASCIIPrintf(viewer, "%-42s %s\n", fig->name, fig->string));
  else {
    PetscCall(PetscViewerASCIIPrintf(viewer, "%-42s [", fig->name));
    PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_FALSE));
    for (PetscInt q = 0; q < fig->nlist; q++) PetscCall(PetscViewerASCIIPrintf(viewer, "%s%.6g", q ? ", " : "", (double)fig->list[q]));
    PetscCall(PetscViewerASCIIPrintf(viewer, "] %14s %14s\n", col[0], col[1]));
    PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_TRUE));
  }
  PetscFunctionReturn(0);
}

/* Below the table: which seed's values are at other parameters, and which, and that given theory values are options. */
static PetscErrorCode ViewReferenceNotes(SpamSim sim, PetscViewer viewer, PetscInt nother, PetscInt ngiven)
{
  PetscFunctionBegin;
  if (nother) {
    PetscCall(PetscViewerASCIIPrintf(viewer, "seed values in parentheses are the seed's at other parameters or another state than this run's:\n"));
    for (PetscInt k = 0; k < sim->nfigures; k++) {
      SpamFigureRefs r;
      if (sim->figures[k].kind == SPAM_FIGURE_STRING) continue;
      PetscCall(SpamFigureReferences(sim, sim->figures[k].name, &r));
      if (r.has_seed && r.seed_other) PetscCall(PetscViewerASCIIPrintf(viewer, "  %s: %s\n", sim->figures[k].name, r.seed_differs));
    }
  }
  if (ngiven) PetscCall(PetscViewerASCIIPrintf(viewer, "theory values marked given are the options' -spam_theory_<figure>, not computed from this run's parameters\n"));
  PetscFunctionReturn(0);
}

/*@C
  SpamSimViewFigures - Prints the run's figures beside the seed's (-spam_ref_<figure>, in parentheses where its -spam_ref_<figure>_at parameters are not the run's) and the continuum's (computed from the run's parameters, monitor/theory.c, or -spam_theory_<figure>, marked given), and the cost

  Collective

  Input Parameters:
+ sim - the simulation
- viewer - an ASCII viewer, or NULL for stdout

  Level: beginner

.seealso: SpamSimWriteSummary()
@*/
PetscErrorCode SpamSimViewFigures(SpamSim sim, PetscViewer viewer)
{
  PetscReal  wall;
  PetscInt64 rhs, pairs;
  PetscInt   nother = 0, ngiven = 0;

  PetscFunctionBegin;
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PetscObjectComm((PetscObject)sim), &viewer));
  PetscCall(PetscViewerASCIIPrintf(viewer, "%-42s %20s %14s %14s\n", "figure", "spam", "seed", "theory"));
  /* the scene's headline figures first, in the order of -spam_headline, then the others in the order they were set */
  for (PetscInt q = 0; q < sim->nheadline; q++)
    for (PetscInt k = 0; k < sim->nfigures; k++) {
      PetscBool same;
      PetscCall(PetscStrcmp(sim->headline[q], sim->figures[k].name, &same));
      if (same) PetscCall(ViewFigure(sim, viewer, &sim->figures[k], &nother, &ngiven));
    }
  if (sim->nheadline) PetscCall(PetscViewerASCIIPrintf(viewer, "%-42s\n", "--"));
  for (PetscInt k = 0; k < sim->nfigures; k++) {
    PetscBool head = PETSC_FALSE;
    for (PetscInt q = 0; q < sim->nheadline && !head; q++) PetscCall(PetscStrcmp(sim->headline[q], sim->figures[k].name, &head));
    if (!head) PetscCall(ViewFigure(sim, viewer, &sim->figures[k], &nother, &ngiven));
  }
  PetscCall(ViewReferenceNotes(sim, viewer, nother, ngiven));
  PetscCall(SpamSimGetCost(sim, &wall, &rhs, &pairs));
  PetscCall(PetscViewerASCIIPrintf(viewer, "cost: %.3f s wall, %lld RHS evaluations, %lld pair evaluations, %lld rebuilds, %lld steps redone\n", (double)wall, (long long)rhs, (long long)pairs, (long long)sim->rebuilds, (long long)sim->redos));
  if (sim->lists.skin_changes)
    PetscCall(PetscViewerASCIIPrintf(viewer, "Verlet skin: -spam_skin %g, grown to at most %g where a step jumped past half of it, %g at the end (%" PetscInt_FMT " changes)\n", (double)sim->lists.skin_start, (double)sim->lists.skin_max,
                                     (double)sim->lists.skin, sim->lists.skin_changes));
  PetscFunctionReturn(0);
}
