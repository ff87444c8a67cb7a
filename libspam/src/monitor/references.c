/* What a figure is shown beside: the seed's value (-spam_ref_<figure>), with the parameters it belongs to
   (-spam_ref_<figure>_at "name=value ...") compared with the run's options and the state it belongs to
   (-spam_ref_<figure>_state "figure=value ...") with the run's figures, and the continuum's value, computed from the
   run's parameters (monitor/theory.c) unless -spam_theory_<figure> gives one. An ensemble's mean,
   <figure>_ensemble_mean, has its figure's. */
#define _POSIX_C_SOURCE 200809L /* strtok_r, strncasecmp */
#include <petsc/private/petscimpl.h>
#include <spam/impl/monitorimpl.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* -OPT REAL, or -OPT none: no value (over one an included scene file gave). set: the option is in the database. */
static PetscErrorCode ReferenceOption(SpamSim sim, const char opt[], PetscReal *ref, PetscBool *flg, PetscBool *set)
{
  PetscObject obj = (PetscObject)sim;
  char        value[64];
  PetscBool   none = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetString(obj->options, obj->prefix, opt, value, sizeof(value), set));
  *flg = *set;
  if (*set) PetscCall(PetscStrcasecmp(value, "none", &none));
  if (none) *flg = PETSC_FALSE;
  else if (*set) PetscCall(PetscOptionsGetReal(obj->options, obj->prefix, opt, ref, flg));
  PetscFunctionReturn(0);
}

/* the figure's name without _ensemble_mean, into base */
static PetscErrorCode FigureBase(const char name[], char base[], size_t len)
{
  size_t n, m = sizeof("_ensemble_mean") - 1;

  PetscFunctionBegin;
  PetscCall(PetscStrlen(name, &n));
  if (n > m && !strcmp(name + n - m, "_ensemble_mean")) n -= m;
  PetscCall(PetscSNPrintf(base, len, "%.*s", (int)n, name));
  PetscFunctionReturn(0);
}

/* -spam_<kind>_<figure>, else -spam_<kind>_<base> */
static PetscErrorCode FigureOption(SpamSim sim, const char kind[], const char name[], const char base[], PetscReal *ref, PetscBool *flg, PetscBool *set)
{
  char opt[SPAM_NAME_LEN + 32];

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(opt, sizeof(opt), "-spam_%s_%s", kind, name));
  PetscCall(ReferenceOption(sim, opt, ref, flg, set));
  if (!*set && strcmp(name, base)) {
    PetscCall(PetscSNPrintf(opt, sizeof(opt), "-spam_%s_%s", kind, base));
    PetscCall(ReferenceOption(sim, opt, ref, flg, set));
  }
  PetscFunctionReturn(0);
}

/* Two option values the same: as lists of numbers (a,b,...) to rounding, else as words, case aside. */
static PetscBool SameValue(const char a[], const char b[])
{
  while (1) {
    char       *ea, *eb;
    double      x = strtod(a, &ea), y = strtod(b, &eb);
    const char *na = strchr(a, ','), *nb = strchr(b, ',');
    size_t      la = na ? (size_t)(na - a) : strlen(a), lb = nb ? (size_t)(nb - b) : strlen(b);
    if (ea == a + la && eb == b + lb && la && lb) {
      if (PetscAbsReal((PetscReal)(x - y)) > 1e-12 * PetscMax(1.0, PetscMax(PetscAbsReal((PetscReal)x), PetscAbsReal((PetscReal)y)))) return PETSC_FALSE;
    } else if (la != lb || strncasecmp(a, b, la)) return PETSC_FALSE;
    if (!na || !nb) return (PetscBool)(!na && !nb);
    a = na + 1;
    b = nb + 1;
  }
}

/* The run's value of option key from the database's text all (PetscOptionsGetAll), which, unlike a query, does not
   mark the option used: a run's unused options stay reported. The value is the words up to the next option. */
static PetscErrorCode RunOption(const char all[], const char key[], char value[], size_t len, PetscBool *set)
{
  const char *p = all;
  size_t      n = strlen(key);

  PetscFunctionBegin;
  *set     = PETSC_FALSE;
  value[0] = 0;
  while ((p = strchr(p, '-'))) {
    if ((p == all || p[-1] == ' ') && !strncasecmp(p, key, n) && (p[n] == ' ' || !p[n])) {
      const char *q = p + n;
      *set          = PETSC_TRUE;
      while (*q == ' ') q++;
      while (*q) {
        const char *e = strchr(q, ' ');
        size_t      m = e ? (size_t)(e - q) : strlen(q);
        char        word[256];
        PetscBool   iskey;
        PetscCall(PetscSNPrintf(word, sizeof(word), "%.*s", (int)m, q));
        PetscCall(PetscOptionsValidKey(word, &iskey));
        if (iskey) break;
        if (value[0]) PetscCall(PetscStrlcat(value, " ", len));
        PetscCall(PetscStrlcat(value, word, len));
        q += m;
        while (*q == ' ') q++;
      }
      PetscFunctionReturn(0);
    }
    p++;
  }
  PetscFunctionReturn(0);
}

/* The seed's parameters, "name=value name=value ..." (options without their dash: an options file takes one
   option a line; a value none: the run must not set that option), against the run's options: differs lists
   those that are not the seed's ("" when all are). */
static PetscErrorCode CompareParameters(SpamSim sim, const char opt[], const char at[], char differs[], size_t len)
{
  PetscObject obj = (PetscObject)sim;
  char       *words, *save = NULL, *word, *all;

  PetscFunctionBegin;
  differs[0] = 0;
  PetscCall(PetscOptionsGetAll(obj->options, &all));
  PetscCall(PetscStrallocpy(at, &words));
  for (word = strtok_r(words, " \t", &save); word; word = strtok_r(NULL, " \t", &save)) {
    char     *value = strchr(word, '='), key[256], run[256];
    PetscBool iskey = PETSC_FALSE, set, same, none = PETSC_FALSE;
    if (value) *value++ = 0;
    PetscCall(PetscSNPrintf(key, sizeof(key), "-%s", word));
    if (value && value[0]) PetscCall(PetscOptionsValidKey(key, &iskey));
    if (!iskey) PetscCall(PetscFree(words));
    if (!iskey) PetscCall(PetscFree(all));
    PetscCheck(iskey, PetscObjectComm(obj), PETSC_ERR_ARG_WRONG, "%s: give the seed's parameters as words name=value, the option's name without its dash (e.g. spam_eta=1; value none: the seed's run does not set the option)", opt);
    PetscCall(RunOption(all, key, run, sizeof(run), &set));
    PetscCall(PetscStrcasecmp(value, "none", &none));
    if (none) same = (PetscBool)(!set || SameValue(run, "none"));
    else same = (PetscBool)(set && SameValue(run, value));
    if (!same) {
      char item[512];
      PetscCall(PetscSNPrintf(item, sizeof(item), "%s%s %s (the seed's %s)", differs[0] ? ", " : "", key, set ? run : "unset", none ? "unset" : value));
      PetscCall(PetscStrlcat(differs, item, len));
    }
  }
  PetscCall(PetscFree(words));
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

/* The seed's state, "figure=value ..." (-spam_ref_<figure>_state, e.g. atom_kT=1): the run's figure must be that
   value within three of its errors (<figure>_err; to rounding without one), else it is listed in differs. A run
   without the figure is not at the seed's state either. An ensemble's mean is at its members' mean state
   (<figure>_ensemble_mean, _ensemble_err). */
static PetscErrorCode CompareState(SpamSim sim, const char opt[], const char state[], PetscBool ensemble, char differs[], size_t len)
{
  char *words, *save = NULL, *word;

  PetscFunctionBegin;
  PetscCall(PetscStrallocpy(state, &words));
  for (word = strtok_r(words, " \t", &save); word; word = strtok_r(NULL, " \t", &save)) {
    char     *value = strchr(word, '='), *end = NULL, name[SPAM_NAME_LEN + 16], item[512];
    PetscReal seed = 0.0, run = 0.0, err = 0.0;
    PetscBool found = PETSC_FALSE, has_err = PETSC_FALSE;
    if (value) {
      *value++ = 0;
      seed     = (PetscReal)strtod(value, &end);
    }
    if (!value || !value[0] || *end) PetscCall(PetscFree(words));
    PetscCheck(value && value[0] && !*end, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONG, "%s: give the seed's state as words figure=number (e.g. atom_kT=1)", opt);
    PetscCall(PetscSNPrintf(name, sizeof(name), ensemble ? "%s_ensemble_mean" : "%s", word));
    PetscCall(SpamSimGetFigure(sim, name, &run, &found));
    PetscCall(PetscSNPrintf(name, sizeof(name), ensemble ? "%s_ensemble_err" : "%s_err", word));
    PetscCall(SpamSimGetFigure(sim, name, &err, &has_err));
    if (!has_err) err = 0.0;
    if (found && PetscAbsReal(run - seed) <= 3.0 * PetscAbsReal(err) + 1e-9 * PetscMax(1.0, PetscAbsReal(seed))) continue;
    if (found) PetscCall(PetscSNPrintf(item, sizeof(item), "%s%s %.4g +- %.2g (the seed's %s)", differs[0] ? ", " : "", word, (double)run, (double)err, value));
    else PetscCall(PetscSNPrintf(item, sizeof(item), "%s%s not measured (the seed's %s)", differs[0] ? ", " : "", word, value));
    PetscCall(PetscStrlcat(differs, item, len));
  }
  PetscCall(PetscFree(words));
  PetscFunctionReturn(0);
}

/* The seed's and the continuum's values of the figure name, with where each comes from. */
PetscErrorCode SpamFigureReferences(SpamSim sim, const char name[], SpamFigureRefs *refs)
{
  PetscObject obj = (PetscObject)sim;
  char        base[SPAM_NAME_LEN], opt[SPAM_NAME_LEN + 32];
  PetscBool   set, flg;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(refs, sizeof(*refs)));
  PetscCall(FigureBase(name, base, sizeof(base)));
  PetscCall(FigureOption(sim, "ref", name, base, &refs->seed, &refs->has_seed, &set));
  if (refs->has_seed) {
    PetscCall(PetscSNPrintf(opt, sizeof(opt), "-spam_ref_%s_at", base));
    PetscCall(PetscOptionsGetString(obj->options, obj->prefix, opt, refs->seed_at, sizeof(refs->seed_at), &flg));
    if (flg) PetscCall(CompareParameters(sim, opt, refs->seed_at, refs->seed_differs, sizeof(refs->seed_differs)));
    PetscCall(PetscSNPrintf(opt, sizeof(opt), "-spam_ref_%s_state", base));
    PetscCall(PetscOptionsGetString(obj->options, obj->prefix, opt, refs->seed_state, sizeof(refs->seed_state), &flg));
    if (flg) PetscCall(CompareState(sim, opt, refs->seed_state, (PetscBool)(strcmp(name, base) != 0), refs->seed_differs, sizeof(refs->seed_differs)));
    refs->seed_other = (PetscBool)(refs->seed_differs[0] != 0);
  }
  /* the theory: given (-spam_theory_<figure> REAL, labelled so), none, or computed */
  PetscCall(FigureOption(sim, "theory", name, base, &refs->theory, &refs->has_theory, &set));
  if (refs->has_theory) {
    refs->theory_given = PETSC_TRUE;
    PetscCall(PetscStrncpy(refs->theory_formula, "given (-spam_theory_", sizeof(refs->theory_formula)));
    PetscCall(PetscStrlcat(refs->theory_formula, base, sizeof(refs->theory_formula)));
    PetscCall(PetscStrlcat(refs->theory_formula, ")", sizeof(refs->theory_formula)));
  } else if (!set) PetscCall(SpamTheoryCompute(sim, base, &refs->theory, refs->theory_formula, sizeof(refs->theory_formula), &refs->has_theory));
  PetscFunctionReturn(0);
}

/* Every -spam_ref_<figure>_at and _state of the database parsed, before the run: a malformed one is an error naming it. */
PetscErrorCode SpamFigureReferencesCheck(SpamSim sim)
{
  PetscObject obj = (PetscObject)sim;
  char       *all, *save = NULL, *word;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetAll(obj->options, &all));
  for (word = strtok_r(all, " ", &save); word; word = strtok_r(NULL, " ", &save)) {
    size_t    n = strlen(word);
    char      at[1024], differs[1024];
    PetscBool set;
    if (strncmp(word, "-spam_ref_", 10)) continue;
    if (n > 13 && !strcmp(word + n - 3, "_at")) {
      PetscCall(PetscOptionsGetString(obj->options, NULL, word, at, sizeof(at), &set));
      if (set) PetscCall(CompareParameters(sim, word, at, differs, sizeof(differs)));
    } else if (n > 16 && !strcmp(word + n - 6, "_state")) {
      differs[0] = 0;
      PetscCall(PetscOptionsGetString(obj->options, NULL, word, at, sizeof(at), &set));
      if (set) PetscCall(CompareState(sim, word, at, PETSC_FALSE, differs, sizeof(differs)));
    }
  }
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}
