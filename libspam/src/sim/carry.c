/* Options a run takes from the file it continues: a checkpoint (-spam_restart) or a frame of spam's HDF5 output
   (-spam_scene particles -spam_particles_file FILE.h5). Each file records the whole options database of the run
   that wrote it. What is carried is decided by the option's class, in one table (SpamOptionClassTable):

     physics   the model, the terms, the integrator and its step, the monitors' settings: carried when not given;
               at a restart one that is given must agree with the checkpoint's (or the run is refused naming the
               option and both values), since the checkpoint holds the state it made
     scene     how the initial state was built (-spam_scene and its options, seeds, initial energies, the box of
               the particles scene): carried and checked at a restart, never from a frame, whose particles and
               box replace the scene
     report    the experiment's name, headline and reference columns: carried at a restart, free when given;
               never from a frame (a new run)
     run       run control and output (-ts_max_steps, -spam_summary, -spam_output*, -spam_monitor*,
               -spam_checkpoint*, ...): never carried, free

   The first matching pattern of the table decides; an option no pattern names is physics. Only the simulation's
   and its TS's options (-spam_*, -ts_*) are considered: a program's own are not the run's. The run says which
   options it took. */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <spam.h>
#include <spam/impl/ioimpl.h>
#include <ctype.h>
#include <strings.h>
#include <stdlib.h>
#include <string.h>

typedef enum {
  SPAM_OPTION_PHYSICS,
  SPAM_OPTION_SCENE,
  SPAM_OPTION_REPORT,
  SPAM_OPTION_RUN
} SpamOptionClass;

static const char *const SpamOptionClassNames[] = {"physics", "scene", "report", "run"};

/* A trailing * matches any rest of the name. */
static const struct {
  const char     *pattern;
  SpamOptionClass cls;
} SpamOptionClassTable[] = {
  {"-ts_max_steps", SPAM_OPTION_RUN},
  {"-ts_max_time", SPAM_OPTION_RUN},
  {"-ts_exact_final_time", SPAM_OPTION_RUN},
  {"-ts_monitor*", SPAM_OPTION_RUN},
  {"-ts_view*", SPAM_OPTION_RUN},
  {"-spam_summary", SPAM_OPTION_RUN},
  {"-spam_output*", SPAM_OPTION_RUN},
  {"-spam_monitor*", SPAM_OPTION_RUN},
  {"-spam_log", SPAM_OPTION_RUN},
  {"-spam_checkpoint*", SPAM_OPTION_RUN},
  {"-spam_restart", SPAM_OPTION_RUN},
  {"-spam_ensemble*", SPAM_OPTION_RUN},
  {"-spam_twin*", SPAM_OPTION_RUN}, /* a checkpoint holds no twin (refused with one) */
  {"-spam_unused", SPAM_OPTION_RUN},
  {"-spam_view", SPAM_OPTION_RUN},
  {"-spam_plot*", SPAM_OPTION_RUN},
  {"-options_*", SPAM_OPTION_RUN},
  {"-log*", SPAM_OPTION_RUN},
  {"-help", SPAM_OPTION_RUN},
  {"-info", SPAM_OPTION_RUN},
  {"-malloc*", SPAM_OPTION_RUN},
  {"-petsc*", SPAM_OPTION_RUN},
  {"-no_signal_handler", SPAM_OPTION_RUN},
  {"-on_error*", SPAM_OPTION_RUN},
  {"-fp_trap", SPAM_OPTION_RUN},
  {"-spam_name", SPAM_OPTION_REPORT},
  {"-spam_headline", SPAM_OPTION_REPORT},
  {"-spam_ref_*", SPAM_OPTION_REPORT},
  {"-spam_theory_*", SPAM_OPTION_REPORT},
  {"-spam_scene", SPAM_OPTION_SCENE},
  {"-spam_lattice_*", SPAM_OPTION_SCENE},
  {"-spam_channel_*", SPAM_OPTION_SCENE},
  {"-spam_wall_*", SPAM_OPTION_SCENE},
  {"-spam_bulk_temperature", SPAM_OPTION_SCENE},
  {"-spam_tube_*", SPAM_OPTION_SCENE},
  {"-spam_profile_*", SPAM_OPTION_SCENE},
  {"-spam_particles_*", SPAM_OPTION_SCENE},
  {"-spam_box_*", SPAM_OPTION_SCENE},
  {"-spam_periodic", SPAM_OPTION_SCENE},
  {"-spam_seed", SPAM_OPTION_SCENE},
  {"-spam_e0", SPAM_OPTION_SCENE},
  {"-spam_kinetic_energy", SPAM_OPTION_SCENE},
  {"-spam_perturb", SPAM_OPTION_SCENE},
};

static PetscBool PatternMatches(const char pattern[], const char name[])
{
  size_t n = strlen(pattern);

  if (n && pattern[n - 1] == '*') return (PetscBool)!strncasecmp(pattern, name, n - 1);
  return (PetscBool)!strcasecmp(pattern, name);
}

/* The options of the simulation and its TS: the others in the database (a test program's, PETSc's own) are none
   of a restart's business. */
static PetscBool OptionOfSpam(const char name[])
{
  return (PetscBool)(!strncasecmp(name, "-spam_", 6) || !strncasecmp(name, "-ts_", 4));
}

static SpamOptionClass OptionClass(const char name[])
{
  for (size_t k = 0; k < sizeof(SpamOptionClassTable) / sizeof(SpamOptionClassTable[0]); k++)
    if (PatternMatches(SpamOptionClassTable[k].pattern, name)) return SpamOptionClassTable[k].cls;
  return SPAM_OPTION_PHYSICS;
}

/*@C
  SpamOptionClassesView - Prints which options a run takes from the file it continues, as a Markdown table of option
  patterns and their classes (physics, scene, report, run; README.md's table)

  Not collective

  Input Parameter:
. viewer - an ASCII viewer, or NULL for stdout

  Notes:
  A run from a checkpoint (-spam_restart) takes the physics, scene and report options it is not given from the
  checkpoint, and refuses a given physics or scene option that differs from the checkpoint's; a run from an HDF5
  frame (-spam_scene particles -spam_particles_file) takes the physics options it is not given. Run options are
  never taken. An option no pattern names is physics.

  Level: intermediate

.seealso: SpamSimSetFromOptions()
@*/
PetscErrorCode SpamOptionClassesView(PetscViewer viewer)
{
  PetscFunctionBegin;
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PETSC_COMM_WORLD, &viewer));
  PetscCall(PetscViewerASCIIPrintf(viewer, "| option | class |\n|---|---|\n"));
  for (size_t k = 0; k < sizeof(SpamOptionClassTable) / sizeof(SpamOptionClassTable[0]); k++) PetscCall(PetscViewerASCIIPrintf(viewer, "| `%s` | %s |\n", SpamOptionClassTable[k].pattern, SpamOptionClassNames[SpamOptionClassTable[k].cls]));
  PetscCall(PetscViewerASCIIPrintf(viewer, "| any other | physics |\n"));
  PetscFunctionReturn(0);
}

/* An options text (PetscOptionsGetAll()'s: -name [value] ...) as pairs. A word that starts with a dash and a
   letter names an option; any other word is the value of the option before it, so -spam_box_lo -30,-30 is one
   pair. names[k] and values[k] point into text, which is modified; values[k] is NULL for an option without one. */
typedef struct {
  PetscInt n;
  char   **names, **values;
  char    *text;
} OptionList;

static PetscBool NamesOption(const char w[])
{
  return (PetscBool)(w[0] == '-' && (isalpha((unsigned char)w[1]) || w[1] == '_'));
}

static PetscErrorCode OptionListParse(const char text[], OptionList *list)
{
  char  *at, *save = NULL;
  size_t len;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(list, sizeof(*list)));
  PetscCall(PetscStrallocpy(text ? text : "", &list->text));
  PetscCall(PetscStrlen(list->text, &len));
  PetscCall(PetscMalloc2(len / 2 + 1, &list->names, len / 2 + 1, &list->values));
  for (at = strtok_r(list->text, " \t\n", &save); at; at = strtok_r(NULL, " \t\n", &save)) {
    if (NamesOption(at)) {
      list->names[list->n]    = at;
      list->values[list->n++] = NULL;
    } else if (list->n && !list->values[list->n - 1]) list->values[list->n - 1] = at;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode OptionListDestroy(OptionList *list)
{
  PetscFunctionBegin;
  PetscCall(PetscFree2(list->names, list->values));
  PetscCall(PetscFree(list->text));
  PetscFunctionReturn(0);
}

static const char *OptionListFind(const OptionList *list, const char name[], PetscBool *found)
{
  for (PetscInt k = list->n - 1; k >= 0; k--) /* the last value given wins, as in PETSc */
    if (!strcasecmp(list->names[k], name)) {
      *found = PETSC_TRUE;
      return list->values[k];
    }
  *found = PETSC_FALSE;
  return NULL;
}

static PetscBool IsTrue(const char v[])
{
  return (PetscBool)(!v || !v[0] || !strcasecmp(v, "true") || !strcasecmp(v, "yes") || !strcasecmp(v, "on") || !strcmp(v, "1"));
}

/* Equal as values: the same text, the same numbers element by element (1.5 and 1.50, 6,6 and 6, 6), or both true. */
static PetscBool ValuesAgree(const char a[], const char b[])
{
  const char *p = a ? a : "", *q = b ? b : "";

  if (!strcasecmp(p, q)) return PETSC_TRUE;
  if (IsTrue(a) && IsTrue(b)) return PETSC_TRUE;
  while (*p && *q) {
    char  *ep, *eq;
    double x = strtod(p, &ep), y = strtod(q, &eq);
    if (ep == p || eq == q || x != y) return PETSC_FALSE;
    p = ep;
    q = eq;
    while (*p == ',' || *p == ' ') p++;
    while (*q == ',' || *q == ' ') q++;
  }
  return (PetscBool)(!*p && !*q);
}

/* Before a simulation reads its options (comm, its database): take those of the file it continues. */
PetscErrorCode SpamOptionsCarry(MPI_Comm comm, PetscOptions options)
{
  char        file[PETSC_MAX_PATH_LEN], scene[64] = "", *given_text, *file_text = NULL, taken[4096] = "";
  PetscBool   restart, frame = PETSC_FALSE, has_scene;
  OptionList  given, recorded;
  const char *which;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetString(options, NULL, "-spam_restart", file, sizeof(file), &restart));
  restart = (PetscBool)(restart && file[0]);
  if (!restart) {
    size_t len;
    PetscCall(PetscOptionsGetString(options, NULL, "-spam_scene", scene, sizeof(scene), &has_scene));
    PetscCall(PetscOptionsGetString(options, NULL, "-spam_particles_file", file, sizeof(file), &frame));
    PetscCall(PetscStrlen(file, &len));
    /* spam's HDF5 and extended-XYZ frames record their run's options */
    frame = (PetscBool)(frame && has_scene && !strcmp(scene, "particles") && ((len > 3 && !strcmp(file + len - 3, ".h5")) || (len > 4 && !strcmp(file + len - 4, ".xyz")) || (len > 7 && !strcmp(file + len - 7, ".extxyz"))));
  }
  if (!restart && !frame) PetscFunctionReturn(0);
  which = restart ? "-spam_restart" : "-spam_particles_file";
  PetscCall(SpamFileOptions(comm, file, which, &file_text));
  if (!file_text) PetscFunctionReturn(0); /* a file of a spam that did not record its options: the later checks speak */
  PetscCall(PetscOptionsGetAll(options, &given_text));
  PetscCall(OptionListParse(given_text, &given));
  PetscCall(OptionListParse(file_text, &recorded));
  /* at a restart, what is given must be what made the checkpoint; the options that decide the most first */
  for (PetscInt pass = 0; restart && pass < 2; pass++) {
    for (PetscInt k = 0; k < given.n; k++) {
      static const char *const first[] = {"-spam_scene", "-spam_dim", "-spam_model", "-spam_types"};
      SpamOptionClass          cls     = OptionClass(given.names[k]);
      const char              *theirs;
      PetscBool                found, early = PETSC_FALSE;
      for (size_t f = 0; f < sizeof(first) / sizeof(first[0]); f++) early = (PetscBool)(early || !strcasecmp(given.names[k], first[f]));
      if (early != (pass == 0) || cls == SPAM_OPTION_RUN || cls == SPAM_OPTION_REPORT || !OptionOfSpam(given.names[k])) continue;
      theirs = OptionListFind(&recorded, given.names[k], &found);
      PetscCheck(found, comm, PETSC_ERR_ARG_INCOMP, "-spam_restart %s was written by a run that did not set %s (it ran with the default), this run has %s%s%s: a restart continues the run that wrote it; leave %s out (the %s options of the table in README.md are taken from the checkpoint)", file,
                 given.names[k], given.names[k], given.values[k] ? " " : "", given.values[k] ? given.values[k] : "", given.names[k], SpamOptionClassNames[cls]);
      PetscCheck(ValuesAgree(given.values[k], theirs), comm, PETSC_ERR_ARG_INCOMP, "-spam_restart %s was written with %s %s, this run has %s %s: a restart continues the run that wrote it; leave %s out (it is taken from the checkpoint)", file, given.names[k], theirs ? theirs : "(no value)",
                 given.names[k], given.values[k] ? given.values[k] : "(no value)", given.names[k]);
    }
  }
  /* what is not given comes from the file */
  for (PetscInt k = 0; k < recorded.n; k++) {
    SpamOptionClass cls = OptionClass(recorded.names[k]);
    PetscBool       found, dup = PETSC_FALSE;
    if (cls == SPAM_OPTION_RUN || (frame && cls != SPAM_OPTION_PHYSICS) || !OptionOfSpam(recorded.names[k])) continue;
    (void)OptionListFind(&given, recorded.names[k], &found);
    if (found) continue;
    for (PetscInt j = k + 1; j < recorded.n && !dup; j++) dup = (PetscBool)!strcasecmp(recorded.names[j], recorded.names[k]);
    if (dup) continue; /* the last value recorded is the one that acted */
    PetscCall(PetscOptionsSetValue(options, recorded.names[k], recorded.values[k]));
    PetscCall(PetscStrlcat(taken, " ", sizeof(taken)));
    PetscCall(PetscStrlcat(taken, recorded.names[k], sizeof(taken)));
    if (recorded.values[k]) {
      PetscCall(PetscStrlcat(taken, " ", sizeof(taken)));
      PetscCall(PetscStrlcat(taken, recorded.values[k], sizeof(taken)));
    }
  }
  if (taken[0]) PetscCall(PetscPrintf(comm, "spam: options taken from %s %s (not given here):%s\n", which, file, taken));
  PetscCall(OptionListDestroy(&given));
  PetscCall(OptionListDestroy(&recorded));
  PetscCall(PetscFree(given_text));
  PetscCall(PetscFree(file_text));
  PetscFunctionReturn(0);
}
