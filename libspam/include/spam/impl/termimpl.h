/* Physics terms and the pair-rule table.

   A term is a registry entry (SpamTermRegister) with an ops table: its options, the per-particle part of its
   rates (after the pair sums), its energy, its view. The pair part of a built-in term is a loop instance of
   pairs/passes.c (SpamPairKind): the loops are chosen once per pass, never by an indirect call per pair.

   The rule table says, for each pass and each pair of particle types, which pair kind the pair gets:
     density:   density | none       (default: density for every pair: private densities, section 10)
     gradients: gradient | none      (default: none for pairs with an atom)
     rates:     continuum | md | none (default: md for pairs with an atom; continuum is the Euler or the
                                      viscous-conducting form, whichever the scene's transport coefficients ask)
   Options -spam_rule_density, -spam_rule_gradients, -spam_rule_rates take comma lists of TYPE:TYPE=KIND
   (the names of -spam_types, or * for any), applied in order over the defaults; pairs are symmetric.

   The types are data too. -spam_types fluid,atom,wall,NAME,... (default fluid,atom,wall: the built-in three,
   always first, in that order) adds user-named types, each with its behaviour class, -spam_type_NAME_class
   fluid|atom|wall: a type behaves in every per-particle term (EOS, walls, gravity, thermostat, energies) as its
   class, and its default pair rules are its class's (a pair with a member of class atom is md and takes no part
   in the gradients). Each type has its mass (-spam_mass_NAME, default -spam_mass) and each pair of types may have
   its own MD potential, an instance of the registry with its own options:
     -spam_potential_A:B TYPE  -spam_potential_A:B_eps E  -spam_potential_A:B_sigma S ...
   (A:B and B:A are one pair; pairs without one use -spam_potential). Names are letters and digits. */
#ifndef SPAM_TERMIMPL_H
#define SPAM_TERMIMPL_H

#include <petscsys.h>
#include <petscviewer.h>
#include <spam/types.h>
#include <spam/impl/stageimpl.h>
#include <string.h>

/* Inline: the terms (below model/, which owns the table) name types in their options too. */
/* "fluid, atom, wall, argon": the names of the types, for the errors. */
static inline PetscErrorCode SpamRuleTableTypeList(const SpamRuleTable *rt, char list[], size_t len)
{
  PetscFunctionBegin;
  list[0] = 0;
  for (PetscInt t = 0; t < rt->ntypes; t++) {
    PetscCall(PetscStrlcat(list, t ? ", " : "", len));
    PetscCall(PetscStrlcat(list, rt->name[t], len));
  }
  PetscFunctionReturn(0);
}

/* The index of the type named word; option names the option for the error, which lists the types. */
static inline PetscErrorCode SpamRuleTableFindType(const SpamRuleTable *rt, const char option[], const char word[], PetscInt *t)
{
  char list[SPAM_MAX_TYPES * (SPAM_TYPE_NAMES + 2)];

  PetscFunctionBegin;
  for (PetscInt k = 0; k < rt->ntypes; k++)
    if (!strncmp(rt->name[k], word, SPAM_TYPE_NAMES)) {
      *t = k;
      PetscFunctionReturn(0);
    }
  PetscCall(SpamRuleTableTypeList(rt, list, sizeof(list)));
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "%s: unknown particle type '%s' (the types of -spam_types are %s)", option, word, list);
}

PETSC_INTERN PetscErrorCode SpamRuleTableSetTypes(SpamRuleTable *, const char[], PetscBool *);
PETSC_INTERN PetscErrorCode SpamRuleTableSetDefaults(SpamRuleTable *);
PETSC_INTERN PetscErrorCode SpamRuleTableParse(SpamRuleTable *, SpamPass, const char[]);
PETSC_INTERN PetscErrorCode SpamRuleTableSetUp(SpamRuleTable *, const PetscBool[]);
PETSC_INTERN PetscErrorCode SpamRuleTableView(const SpamRuleTable *, const PetscBool[], PetscViewer);

/* Terms */

/* What the terms' time-step estimates share, over all ranks: the largest adiabatic c^2 at the last pass 1, the
   largest speed squared (walls excluded), the smallest density of a smoothed particle; h and m. */
typedef struct {
  PetscReal c2max, v2max, rhomin, h, mass;
} SpamStepScales;

#define SPAM_MAX_STEP_ESTIMATES 4

typedef struct {
  PetscErrorCode (*setfromoptions)(SpamTerm, SpamSim, PetscOptionItems *);
  PetscErrorCode (*setup)(SpamTerm, SpamSim, PetscBool *);                                                  /* says whether the term acts in this run */
  PetscErrorCode (*density)(SpamTerm, const SpamModel *, SpamStage *);                                      /* per-particle fields after pass 1, before the ghost refresh */
  PetscErrorCode (*particle)(SpamTerm, const SpamModel *, const SpamStage *, PetscReal[]);                  /* per-particle rates, after the pairs */
  PetscErrorCode (*global)(SpamTerm, const SpamModel *, const SpamStage *, PetscReal[]);                    /* rates of its global slots from the stage's gslot, on every rank; collective */
  PetscErrorCode (*energy)(SpamTerm, const SpamModel *, const SpamStage *, const PetscReal[], PetscReal *); /* this rank's share of its energy at the state, on the observers' stage */
  PetscErrorCode (*view)(SpamTerm, SpamSim, PetscViewer);
  /* up to SPAM_MAX_STEP_ESTIMATES named limits of the step (sound, viscous, ...; PETSC_MAX_REAL: none) */
  PetscErrorCode (*timestep)(SpamTerm, const SpamModel *, const SpamStepScales *, PetscInt *, const char *[], PetscReal[]);
  PetscErrorCode (*virial)(SpamTerm, const SpamModel *, const SpamStage *, const PetscReal[], PetscReal *); /* this rank's pair virial sum r.F (MD pressure), on the observers' stage as the sequencer loaded it */
  /* its linearisation (the exact tangent dynamics): the per-particle part of J delta for K directions, given the
     tangent records dtan[(p K + k) nvar + c] (owned, then ghosts) into drate (same layout, owned), after the
     linearised pair sums of the term's pair kind; a term without one is refused with -spam_lyapunov_jvp exact */
  PetscErrorCode (*jvp)(SpamTerm, const SpamModel *, const SpamStage *, PetscInt, const PetscReal[], PetscReal[]);
  PetscErrorCode (*destroy)(SpamTerm);
} SpamTermOps;

struct _p_SpamTerm {
  char         name[64];
  PetscBool    active;
  SpamPairKind pair;  /* the term's pair kind, SPAM_PAIR_NONE for per-particle terms */
  PetscReal    range; /* set by its setup where its own pair sums reach beyond the passes' range (e.g. 2 h): they
                         then run over the stage's nbr_wide, and the ghosts reach as far */
  SpamTermOps  ops;
  void        *data;
};

/* The CFL limit of sound, 0.25 h / (c + |v|): what every continuum term reports. */
static inline PetscReal SpamSoundStep(const SpamStepScales *s)
{
  PetscReal c = PetscSqrtReal(s->c2max) + PetscSqrtReal(s->v2max);

  return c > 0.0 ? 0.25 * s->h / c : PETSC_MAX_REAL;
}

PETSC_EXTERN PetscFunctionList SpamTermList;
PETSC_EXTERN PetscErrorCode    SpamTermRegister(const char[], PetscErrorCode (*)(SpamTerm));
PETSC_INTERN PetscErrorCode    SpamTermRegisterAll(void);
PETSC_INTERN PetscErrorCode    SpamTermCreate(const char[], SpamTerm *);
PETSC_INTERN PetscErrorCode    SpamTermDestroy(SpamTerm *);
PETSC_INTERN PetscErrorCode    SpamTermFinalizePackage(void);
PETSC_INTERN PetscErrorCode    SpamTermJVPInPairs(SpamTerm, const SpamModel *, const SpamStage *, PetscInt, const PetscReal[], PetscReal[]);

/* what a term's ops see of the simulation (terms/term.c) */
PETSC_INTERN SpamModel     *SpamTermModel(SpamSim);
PETSC_INTERN PetscErrorCode SpamTermsClearGlobalSlots(SpamSim);

/* what a term's setup may ask for: a field of pass 1 on ghosts, a global state slot */
PETSC_EXTERN PetscErrorCode SpamSimRegisterGhostField(SpamSim, const char[], PetscInt *);
PETSC_EXTERN PetscErrorCode SpamSimRegisterGlobalSlot(SpamSim, const char[], PetscInt *);

PETSC_INTERN PetscErrorCode SpamTermCreate_Euler(SpamTerm);
PETSC_INTERN PetscErrorCode SpamTermCreate_Transport(SpamTerm);
PETSC_INTERN PetscErrorCode SpamTermCreate_ArtVisc(SpamTerm);
PETSC_INTERN PetscErrorCode SpamTermCreate_MD(SpamTerm);
PETSC_INTERN PetscErrorCode SpamTermCreate_Walls(SpamTerm);
PETSC_INTERN PetscErrorCode SpamTermCreate_Gravity(SpamTerm);
PETSC_INTERN PetscErrorCode SpamTermCreate_Thermostat(SpamTerm);

#endif
