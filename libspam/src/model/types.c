#define _POSIX_C_SOURCE 200809L /* strtok_r */
/* The model's options and the particle types as data.

   SpamModelSetFromOptions reads the physics a run is built from (SpamSimSetFromOptions calls it at its place in the
   options, so -help lists them as before): dimension, weight function and range, equation of state, the scene's
   particle model, pair potential, mass; the EOS, the potential, the types and the masses read their own
   parameters; SpamModelSetFromOptionsTerms reads the pair rules and creates every registered term, each reading
   its own options.

   Particle types (termimpl.h states the syntax): -spam_types adds user-named types after the built-in fluid,
   atom, wall, each with its behaviour class (-spam_type_NAME_class), its mass (model/masses.c) and, for any pair
   of types, its own MD potential (-spam_potential_A:B TYPE with the options of that instance under the prefix
   spam_potential_A:B_). With the default list and no pair potentials every pair uses -spam_potential, as before. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include "../pairs/kinds.h"
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/utilimpl.h>
#include <string.h>

static const char *const SpamModels[] = {"spam", "md", "SpamModel", "SPAM_MODEL_", NULL};

/* md: the -spam_model choice (0 smoothed particles, 1 MD atoms); eos_known, pot_known: -spam_eos and
   -spam_potential name registered types (SpamSimSetFromOptions reports the unknown ones after its other checks). */
PetscErrorCode SpamModelSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject, PetscInt *md, PetscBool *eos_known, PetscBool *pot_known)
{
  SpamModel *model                      = SpamSimModel(sim);
  PetscErrorCode (*eos_create)(SpamEOS) = NULL, (*pot_create)(SpamPotential) = NULL;

  PetscFunctionBegin;
  PetscCall(PetscOptionsInt("-spam_dim", "Space dimension (1, 2 or 3)", "SpamSimSetFromOptions", model->dim, &model->dim, NULL));
  PetscCall(PetscOptionsFList("-spam_kernel", "Weight function", "SpamKernelRegister", SpamKernelList, model->kernel_type, model->kernel_type, SPAM_NAME_LEN, NULL));
  PetscCall(PetscOptionsReal("-spam_h", "Range h of the weight function", "SpamSimSetFromOptions", model->h, &model->h, NULL));
  PetscCall(PetscOptionsFList("-spam_eos", "Equation of state", "SpamEOSRegister", SpamEOSList, model->eos_type, model->eos_type, SPAM_NAME_LEN, NULL));
  PetscCall(PetscOptionsEList("-spam_model", "Particles of the scene: smoothed particles or MD atoms", "SpamSimSetFromOptions", SpamModels, 2, SpamModels[*md], md, NULL));
  PetscCall(PetscOptionsFList("-spam_potential", "MD pair potential", "SpamPotentialRegister", SpamPotentialList, model->potential_type, model->potential_type, SPAM_NAME_LEN, NULL));
  PetscCall(PetscOptionsReal("-spam_mass", "Particle mass", "SpamSimSetFromOptions", model->mass, &model->mass, NULL));
  /* the EOS and the potential read their own parameters, each under its prefix */
  PetscCall(SpamEOSDestroy(&model->eos));
  PetscCall(PetscFunctionListFind(SpamEOSList, model->eos_type, &eos_create));
  if (eos_create && model->mass > 0.0) {
    PetscCall(SpamEOSCreate(model->eos_type, "spam_eos_", model->mass, &model->eos));
    PetscCall(SpamEOSSetFromOptions(model->eos, PetscOptionsObject));
  }
  PetscCall(SpamPotentialDestroy(&model->potential));
  PetscCall(SpamTypesDestroy(sim));
  PetscCall(PetscFunctionListFind(SpamPotentialList, model->potential_type, &pot_create));
  if (pot_create) {
    PetscCall(SpamPotentialCreate(model->potential_type, "spam_potential_", &model->potential));
    PetscCall(SpamPotentialSetFromOptions(model->potential, PetscOptionsObject));
  }
  PetscCall(SpamTypesSetFromOptions(sim, PetscOptionsObject));
  PetscCall(SpamMassesSetFromOptions(sim, PetscOptionsObject));
  *eos_known = (PetscBool) !!eos_create;
  *pot_known = (PetscBool) !!pot_create;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamModelSetFromOptionsTerms(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamModel *model = SpamSimModel(sim);
  MPI_Comm   comm  = PetscObjectComm((PetscObject)sim);

  PetscFunctionBegin;
  for (PetscInt p = 0; p < SPAM_NPASS; p++) {
    char opt[64], help[512];
    PetscCall(PetscSNPrintf(opt, sizeof(opt), "-spam_rule_%s", SpamPassNames[p]));
    PetscCall(PetscSNPrintf(help, sizeof(help), "Pair rules of the %s pass: TYPE:TYPE=KIND,... (the types of -spam_types or *; kinds %s), applied over the defaults", SpamPassNames[p], p == SPAM_PASS_DENSITY ? "density, none" : (p == SPAM_PASS_GRADIENTS ? "gradient, none" : "continuum, md, none")));
    PetscCall(PetscOptionsString(opt, help, "SpamRuleTableParse", model->rule_spec[p], model->rule_spec[p], sizeof(model->rule_spec[p]), NULL));
  }
  /* every registered term, each reading its own options */
  for (PetscInt t = 0; t < model->nall_terms; t++) PetscCall(SpamTermDestroy(&model->all_terms[t]));
  model->nall_terms = 0;
  {
    const char **names;
    int          nnames;
    PetscCall(SpamTermRegisterAll());
    PetscCall(PetscFunctionListGet(SpamTermList, &names, &nnames));
    for (int k = 0; k < nnames; k++) {
      if (!names[k] || !names[k][0]) continue;
      PetscCheck(model->nall_terms < (PetscInt)(sizeof(model->all_terms) / sizeof(model->all_terms[0])), comm, PETSC_ERR_SUP, "Too many registered terms");
      PetscCall(SpamTermCreate(names[k], &model->all_terms[model->nall_terms]));
      if (model->all_terms[model->nall_terms]->ops.setfromoptions) PetscCall((*model->all_terms[model->nall_terms]->ops.setfromoptions)(model->all_terms[model->nall_terms], sim, PetscOptionsObject));
      model->nall_terms++;
    }
    PetscCall(PetscFree(names));
  }
  PetscFunctionReturn(0);
}

static const char *const ClassOptions = "fluid, atom or wall";

/* Options naming a type that -spam_types does not have would be ignored in silence: they are errors. */
static PetscErrorCode CheckOptionNames(SpamSim sim)
{
  SpamModel *model = SpamSimModel(sim);
  char      *all, *save = NULL;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetAll(((PetscObject)sim)->options, &all));
  for (char *tok = strtok_r(all, " ", &save); tok; tok = strtok_r(NULL, " ", &save)) {
    char     word[128], *p, *end;
    PetscInt t;
    if (tok[0] != '-') continue;
    if (!strncmp(tok, "-spam_potential_", 16) && strchr(tok + 16, ':')) { /* -spam_potential_A:B[_option] */
      PetscCall(PetscStrncpy(word, tok + 16, sizeof(word)));
      p  = strchr(word, ':');
      *p = 0;
      PetscCall(SpamRuleTableFindType(&model->rules, tok, word, &t));
      end = strchr(p + 1, '_');
      if (end) *end = 0;
      PetscCall(SpamRuleTableFindType(&model->rules, tok, p + 1, &t));
    } else if (!strncmp(tok, "-spam_type_", 11) && (end = strstr(tok + 11, "_class")) && !end[6]) { /* -spam_type_NAME_class */
      PetscCall(PetscStrncpy(word, tok + 11, PetscMin(sizeof(word), (size_t)(end - tok - 11) + 1)));
      PetscCall(SpamRuleTableFindType(&model->rules, tok, word, &t));
      PetscCheck(t >= SPAM_NTYPES, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: the built-in type %s is its own class; only the user-named types of -spam_types take a class", tok, word);
    }
  }
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

/* Inside the simulation's options block, after -spam_potential: the types, their classes, the pair potentials. */
PetscErrorCode SpamTypesSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamModel *model = SpamSimModel(sim);
  MPI_Comm   comm  = PetscObjectComm((PetscObject)sim);
  PetscBool  extra, flg;
  char       list[SPAM_MAX_TYPES * (SPAM_TYPE_NAMES + 2)];

  PetscFunctionBegin;
  PetscCall(PetscOptionsString("-spam_types", "Particle types, comma-separated: fluid,atom,wall then user-named ones (each with -spam_type_NAME_class fluid|atom|wall)", "SpamSimSetFromOptions", model->types_spec, model->types_spec, sizeof(model->types_spec), NULL));
  PetscCall(SpamRuleTableSetTypes(&model->rules, model->types_spec, &extra));
  for (PetscInt t = SPAM_NTYPES; t < model->rules.ntypes; t++) {
    char opt[64], help[128], cls[32] = "";
    PetscCall(PetscSNPrintf(opt, sizeof(opt), "-spam_type_%s_class", model->rules.name[t]));
    PetscCall(PetscSNPrintf(help, sizeof(help), "Behaviour class of the particles of type %s: %s", model->rules.name[t], ClassOptions));
    PetscCall(PetscOptionsString(opt, help, "SpamSimSetFromOptions", cls, cls, sizeof(cls), &flg));
    PetscCheck(flg, comm, PETSC_ERR_ARG_WRONG, "%s: the type %s of -spam_types needs its behaviour class, %s", opt, model->rules.name[t], ClassOptions);
    for (PetscInt c = 0; c < SPAM_NTYPES; c++)
      if (!strcmp(cls, SpamParticleTypeNames[c])) model->rules.cls[t] = c;
    PetscCheck(model->rules.cls[t] >= 0, comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "%s: unknown class '%s' (the classes are %s)", opt, cls, ClassOptions);
  }
  PetscCall(CheckOptionNames(sim));
  /* the pair potentials, one instance each, under the prefix of the pair as first named */
  for (PetscInt k = 0; k < model->npot_own; k++) PetscCall(SpamPotentialDestroy(&model->pot_own[k]));
  model->npot_own = 0;
  PetscCall(SpamRuleTableTypeList(&model->rules, list, sizeof(list)));
  for (PetscInt a = 0; a < model->rules.ntypes; a++)
    for (PetscInt b = a; b < model->rules.ntypes; b++) {
      char      opt[2][96], type[SPAM_NAME_LEN] = "", prefix[96], help[160];
      PetscBool given[2]                      = {PETSC_FALSE, PETSC_FALSE};
      PetscErrorCode (*create)(SpamPotential) = NULL;
      PetscInt g;
      PetscCall(PetscSNPrintf(opt[0], sizeof(opt[0]), "-spam_potential_%s:%s", model->rules.name[a], model->rules.name[b]));
      PetscCall(PetscSNPrintf(opt[1], sizeof(opt[1]), "-spam_potential_%s:%s", model->rules.name[b], model->rules.name[a]));
      PetscCall(PetscSNPrintf(help, sizeof(help), "MD pair potential of the %s:%s pairs (default -spam_potential)", model->rules.name[a], model->rules.name[b]));
      PetscCall(PetscOptionsFList(opt[0], help, "SpamPotentialRegister", SpamPotentialList, type, type, sizeof(type), &given[0]));
      if (a != b) PetscCall(PetscOptionsFList(opt[1], help, "SpamPotentialRegister", SpamPotentialList, type, type, sizeof(type), &given[1]));
      if (!given[0] && !given[1]) continue;
      PetscCheck(!(given[0] && given[1]), comm, PETSC_ERR_ARG_WRONG, "%s and %s name one pair: give one of them", opt[0], opt[1]);
      g = given[0] ? 0 : 1;
      PetscCall(PetscFunctionListFind(SpamPotentialList, type, &create));
      if (!create) {
        char names[512];
        PetscCall(SpamRegistryNames(SpamPotentialList, "or", names, sizeof(names)));
        SETERRQ(comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown pair potential %s %s: use %s", opt[g], type, names);
      }
      PetscCall(PetscSNPrintf(prefix, sizeof(prefix), "%s_", opt[g] + 1));
      PetscCall(SpamPotentialCreate(type, prefix, &model->pot_own[model->npot_own]));
      PetscCall(SpamPotentialSetFromOptions(model->pot_own[model->npot_own], PetscOptionsObject));
      model->pot_own_a[model->npot_own] = a;
      model->pot_own_b[model->npot_own] = b;
      model->npot_own++;
    }
  PetscFunctionReturn(0);
}

/* Once the kernel is known: every pair's potential (the default one where no pair has its own), set up. */
PetscErrorCode SpamTypesSetUp(SpamSim sim)
{
  SpamModel *model = SpamSimModel(sim);

  PetscFunctionBegin;
  for (PetscInt a = 0; a < SPAM_MAX_TYPES; a++)
    for (PetscInt b = 0; b < SPAM_MAX_TYPES; b++) model->pair_potential[a][b] = model->potential;
  for (PetscInt k = 0; k < model->npot_own; k++) {
    PetscCall(SpamPotentialSetUp(model->pot_own[k], model->kernel));
    model->pair_potential[model->pot_own_a[k]][model->pot_own_b[k]] = model->pair_potential[model->pot_own_b[k]][model->pot_own_a[k]] = model->pot_own[k];
  }
  PetscFunctionReturn(0);
}

/* The longest range of the potentials of the md pairs present (0: none). */
PetscReal SpamTypesMDRange(SpamSim sim)
{
  SpamModel *model = SpamSimModel(sim);
  PetscReal  range = 0.0;

  for (PetscInt a = 0; a < model->rules.ntypes; a++)
    for (PetscInt b = 0; b < model->rules.ntypes; b++)
      if (model->type_present[a] && model->type_present[b] && SpamPairKindHasPotential(model->rules.kind[SPAM_PASS_RATES][a][b])) range = PetscMax(range, model->pair_potential[a][b]->range);
  return range;
}

/* Does some pair of the types present interact by the continuum equations? */
PetscBool SpamTypesContinuumPresent(SpamSim sim)
{
  SpamModel *model = SpamSimModel(sim);

  for (PetscInt a = 0; a < model->rules.ntypes; a++)
    for (PetscInt b = 0; b < model->rules.ntypes; b++)
      if (model->type_present[a] && model->type_present[b] && SpamPairKindIsContinuum(model->rules.kind[SPAM_PASS_RATES][a][b])) return PETSC_TRUE;
  return PETSC_FALSE;
}

PetscErrorCode SpamTypesView(SpamSim sim, PetscViewer viewer)
{
  SpamModel *model = SpamSimModel(sim);

  PetscFunctionBegin;
  if (model->rules.ntypes > SPAM_NTYPES) {
    for (PetscInt t = SPAM_NTYPES; t < model->rules.ntypes; t++)
      PetscCall(PetscViewerASCIIPrintf(viewer, "particle type %s: class %s, mass %g%s\n", model->rules.name[t], SpamParticleTypeNames[model->rules.cls[t]], (double)model->type_mass[t], model->type_present[t] ? "" : " (none in the scene)"));
  }
  for (PetscInt k = 0; k < model->npot_own; k++) {
    PetscCall(PetscViewerASCIIPrintf(viewer, "%s:%s pairs: ", model->rules.name[model->pot_own_a[k]], model->rules.name[model->pot_own_b[k]]));
    PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_FALSE));
    PetscCall(SpamPotentialView(model->pot_own[k], viewer));
    PetscCall(PetscViewerASCIIUseTabs(viewer, PETSC_TRUE));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTypesDestroy(SpamSim sim)
{
  SpamModel *model = SpamSimModel(sim);

  PetscFunctionBegin;
  for (PetscInt k = 0; k < model->npot_own; k++) PetscCall(SpamPotentialDestroy(&model->pot_own[k]));
  model->npot_own = 0;
  PetscFunctionReturn(0);
}
