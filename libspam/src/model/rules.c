/* The pair-rule table: which pair kind each pass gives each pair of particle types (syntax in termimpl.h). */
#include <spam/impl/termimpl.h>
#include <string.h>

const char *const SpamPassNames[]         = {"density", "gradients", "rates"};
const char *const SpamPairKindNames[]     = {"none", "density", "gradient", "continuum", "md"};
const char *const SpamParticleTypeNames[] = {"fluid", "atom", "wall"};

/* The kinds each pass may use. */
static PetscBool KindAllowed(SpamPass pass, SpamPairKind kind)
{
  switch (pass) {
  case SPAM_PASS_DENSITY: return (PetscBool)(kind == SPAM_PAIR_NONE || kind == SPAM_PAIR_DENSITY);
  case SPAM_PASS_GRADIENTS: return (PetscBool)(kind == SPAM_PAIR_NONE || kind == SPAM_PAIR_GRADIENT);
  case SPAM_PASS_RATES: return (PetscBool)(kind == SPAM_PAIR_NONE || kind == SPAM_PAIR_CONTINUUM || kind == SPAM_PAIR_MD);
  default: return PETSC_FALSE;
  }
}

/* Today's rules: every pair sums densities; a pair with an atom interacts by the potential and takes no part
   in the gradients; pairs of smoothed particles (fluid or wall) by the continuum equations. */
PetscErrorCode SpamRuleTableSetDefaults(SpamRuleTable *rt)
{
  PetscFunctionBegin;
  for (PetscInt a = 0; a < SPAM_NTYPES; a++)
    for (PetscInt b = 0; b < SPAM_NTYPES; b++) {
      PetscBool atom                      = (PetscBool)(a == 1 || b == 1);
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
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "%s: unknown %s '%s' (entries are TYPE:TYPE=KIND, types fluid, atom, wall or *)", option, what, word);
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
    if (strcmp(entry, "*")) PetscCall(FindName(SpamParticleTypeNames, SPAM_NTYPES, entry, "particle type", option, &ta));
    if (strcmp(colon + 1, "*")) PetscCall(FindName(SpamParticleTypeNames, SPAM_NTYPES, colon + 1, "particle type", option, &tb));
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
    for (PetscInt a = 0; a < SPAM_NTYPES; a++)
      for (PetscInt b = 0; b < SPAM_NTYPES; b++)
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
    for (PetscInt a = 0; a < SPAM_NTYPES; a++)
      for (PetscInt b = 0; b < SPAM_NTYPES; b++) {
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
    for (PetscInt a = 0; a < SPAM_NTYPES; a++)
      for (PetscInt b = a; b < SPAM_NTYPES; b++) {
        char entry[64];
        if (!present[a] || !present[b]) continue;
        PetscCall(PetscSNPrintf(entry, sizeof(entry), "%s%s:%s=%s", line[0] ? "," : "", SpamParticleTypeNames[a], SpamParticleTypeNames[b], SpamPairKindNames[rt->kind[p][a][b]]));
        PetscCall(PetscStrlcat(line, entry, sizeof(line)));
      }
    PetscCall(PetscViewerASCIIPrintf(viewer, "pair rules, %s pass: %s\n", SpamPassNames[p], line));
  }
  PetscFunctionReturn(0);
}
