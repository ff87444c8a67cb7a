/* The type and pair-rule table: the particle types by name and class, and which pair kind each pass gives each
   pair of them (syntax in termimpl.h). */
#include <spam/impl/termimpl.h>
#include "../pairs/kinds.h"
#include <string.h>
#include <ctype.h>

const char *const SpamPassNames[]         = {"density", "gradients", "rates"};
const char *const SpamPairKindNames[]     = {"none", "density", "gradient", "continuum", "md"};
const char *const SpamParticleTypeNames[] = {"fluid", "atom", "wall"};

/* The kinds each pass may use. */
static PetscBool KindAllowed(SpamPass pass, SpamPairKind kind)
{
  return (PetscBool)(kind >= 0 && kind < SPAM_NPAIRKIND && (SpamPairKindTable[kind].pass < 0 || SpamPairKindTable[kind].pass == (PetscInt)pass));
}

/* The list of -spam_types (NULL or empty: the built-in three). The built-in types come first, in their order, so
   that their indices (SpamParticleType) and every existing run stay as they were; *extra says whether there are
   user-named types, whose classes the caller sets (the built-in types are their own class). */
PetscErrorCode SpamRuleTableSetTypes(SpamRuleTable *rt, const char spec[], PetscBool *extra)
{
  const char *const *builtin = SpamParticleTypeNames;
  char               buf[512], *entry, *next;

  PetscFunctionBegin;
  rt->ntypes = SPAM_NTYPES;
  for (PetscInt t = 0; t < SPAM_NTYPES; t++) {
    PetscCall(PetscStrncpy(rt->name[t], builtin[t], SPAM_TYPE_NAMES));
    rt->cls[t] = t;
  }
  rt->cls[SPAM_MAX_TYPES] = -1; /* the carriers of the global slots */
  *extra                  = PETSC_FALSE;
  if (!spec || !spec[0]) PetscFunctionReturn(0);
  PetscCall(PetscStrncpy(buf, spec, sizeof(buf)));
  rt->ntypes = 0;
  for (entry = buf; entry; entry = next) {
    next = strchr(entry, ',');
    if (next) *next++ = 0;
    if (rt->ntypes < SPAM_NTYPES) {
      PetscCheck(!strcmp(entry, builtin[rt->ntypes]), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-spam_types %s: the list starts with the built-in types fluid,atom,wall (in that order), then adds its own names; got '%s' where %s belongs", spec, entry, builtin[rt->ntypes]);
      rt->ntypes++;
      continue;
    }
    PetscCheck(rt->ntypes < SPAM_MAX_TYPES, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-spam_types %s: at most %d types", spec, SPAM_MAX_TYPES);
    PetscCheck(entry[0] && strlen(entry) < SPAM_TYPE_NAMES, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-spam_types %s: a type name has 1 to %d letters or digits, got '%s'", spec, SPAM_TYPE_NAMES - 1, entry);
    for (const char *c = entry; *c; c++)
      PetscCheck(isalnum((unsigned char)*c), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-spam_types %s: the type name '%s' has a '%c': names are letters and digits (they make option names, -spam_mass_NAME)", spec, entry, *c);
    for (PetscInt t = 0; t < rt->ntypes; t++) PetscCheck(strcmp(rt->name[t], entry), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-spam_types %s: the type %s is named twice", spec, entry);
    PetscCall(PetscStrncpy(rt->name[rt->ntypes], entry, SPAM_TYPE_NAMES));
    rt->cls[rt->ntypes++] = -1;
    *extra                = PETSC_TRUE;
  }
  PetscCheck(rt->ntypes >= SPAM_NTYPES, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-spam_types %s: the list starts with the built-in types fluid,atom,wall (in that order)", spec);
  PetscFunctionReturn(0);
}

/* Today's rules, by class: every pair sums densities; a pair with an atom interacts by the potential and takes
   no part in the gradients; pairs of smoothed particles (fluid or wall) by the continuum equations. */
PetscErrorCode SpamRuleTableSetDefaults(SpamRuleTable *rt)
{
  PetscFunctionBegin;
  for (PetscInt a = 0; a < SPAM_MAX_TYPES; a++)
    for (PetscInt b = 0; b < SPAM_MAX_TYPES; b++) {
      PetscBool atom                      = (PetscBool)((a < rt->ntypes && rt->cls[a] == 1) || (b < rt->ntypes && rt->cls[b] == 1)) /* class atom */;
      rt->kind[SPAM_PASS_DENSITY][a][b]   = SPAM_PAIR_DENSITY;
      rt->kind[SPAM_PASS_GRADIENTS][a][b] = atom ? SPAM_PAIR_NONE : SPAM_PAIR_GRADIENT;
      rt->kind[SPAM_PASS_RATES][a][b]     = atom ? SPAM_PAIR_MD : SPAM_PAIR_CONTINUUM;
    }
  for (PetscInt p = 0; p < SPAM_NPASS; p++) rt->uniform[p] = -1;
  PetscFunctionReturn(0);
}

static PetscErrorCode FindName(const char *const names[], PetscInt n, const char word[], const char what[], const char option[], PetscInt *index)
{
  PetscBool same;

  PetscFunctionBegin;
  for (PetscInt k = 0; k < n; k++) {
    PetscCall(PetscStrcmp(names[k], word, &same));
    if (same) {
      *index = k;
      PetscFunctionReturn(0);
    }
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "%s: unknown %s '%s' (entries are TYPE:TYPE=KIND)", option, what, word);
}

/* Applies a comma list of TYPE:TYPE=KIND entries to one pass. */
PetscErrorCode SpamRuleTableParse(SpamRuleTable *rt, SpamPass pass, const char spec[])
{
  char   option[64], buf[1024], *entry, *next;
  size_t len;

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(option, sizeof(option), "-spam_rule_%s", SpamPassNames[pass]));
  PetscCall(PetscStrlen(spec, &len));
  PetscCheck(len < sizeof(buf), PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "%s: the rule list is too long", option);
  PetscCall(PetscStrncpy(buf, spec, sizeof(buf)));
  for (entry = buf; entry; entry = next) {
    char    *colon, *eq;
    PetscInt ta = -1, tb = -1, kind = 0;
    next = strchr(entry, ',');
    if (next) *next++ = 0;
    if (!entry[0]) continue;
    colon = strchr(entry, ':');
    eq    = strchr(entry, '=');
    PetscCheck(colon && eq && colon < eq, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: entry '%s' is not TYPE:TYPE=KIND", option, entry);
    *colon = 0;
    *eq    = 0;
    if (strcmp(entry, "*")) PetscCall(SpamRuleTableFindType(rt, option, entry, &ta));
    if (strcmp(colon + 1, "*")) PetscCall(SpamRuleTableFindType(rt, option, colon + 1, &tb));
    PetscCall(FindName(SpamPairKindNames, SPAM_NPAIRKIND, eq + 1, "pair kind", option, &kind));
    if (!KindAllowed(pass, (SpamPairKind)kind)) {
      char allowed[128] = "";
      for (PetscInt k = 0; k < SPAM_NPAIRKIND; k++)
        if (KindAllowed(pass, (SpamPairKind)k)) {
          PetscCall(PetscStrlcat(allowed, allowed[0] ? ", " : "", sizeof(allowed)));
          PetscCall(PetscStrlcat(allowed, SpamPairKindNames[k], sizeof(allowed)));
        }
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: the %s pass takes the pair kinds %s, not %s", option, SpamPassNames[pass], allowed, eq + 1);
    }
    for (PetscInt a = 0; a < rt->ntypes; a++)
      for (PetscInt b = 0; b < rt->ntypes; b++)
        if ((ta < 0 || ta == a) && (tb < 0 || tb == b)) rt->kind[pass][a][b] = rt->kind[pass][b][a] = (unsigned char)kind;
  }
  PetscFunctionReturn(0);
}

/* Over the types present: is each pass uniform (one kind for every pair)? The loops then skip the lookup. */
PetscErrorCode SpamRuleTableSetUp(SpamRuleTable *rt, const PetscBool present[])
{
  PetscFunctionBegin;
  for (PetscInt p = 0; p < SPAM_NPASS; p++) {
    PetscInt k = -2;
    for (PetscInt a = 0; a < rt->ntypes; a++)
      for (PetscInt b = 0; b < rt->ntypes; b++) {
        if (!present[a] || !present[b]) continue;
        if (k == -2) k = rt->kind[p][a][b];
        else if (k != rt->kind[p][a][b]) k = -1;
      }
    rt->uniform[p] = k == -2 ? SPAM_PAIR_NONE : k;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamRuleTableView(const SpamRuleTable *rt, const PetscBool present[], PetscViewer viewer)
{
  PetscFunctionBegin;
  for (PetscInt p = 0; p < SPAM_NPASS; p++) {
    char line[512] = "";
    for (PetscInt a = 0; a < rt->ntypes; a++)
      for (PetscInt b = a; b < rt->ntypes; b++) {
        char entry[64];
        if (!present[a] || !present[b]) continue;
        PetscCall(PetscSNPrintf(entry, sizeof(entry), "%s%s:%s=%s", line[0] ? "," : "", rt->name[a], rt->name[b], SpamPairKindNames[rt->kind[p][a][b]]));
        PetscCall(PetscStrlcat(line, entry, sizeof(line)));
      }
    PetscCall(PetscViewerASCIIPrintf(viewer, "pair rules, %s pass: %s\n", SpamPassNames[p], line));
  }
  PetscFunctionReturn(0);
}
