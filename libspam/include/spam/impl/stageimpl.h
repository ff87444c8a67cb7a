/* The two objects of an RHS evaluation, apart from the particles and the run (SpamSim):
     SpamModel  the physics, built at set-up and read-only afterwards: dimension, weight function, EOS, pair
                potentials by type pair, masses by type, the pair-rule table, the interaction range, the terms
                that act and the fields they register;
     SpamStage  one evaluation's working state: the records of owned particles and ghosts, the fields of pass 1
                (density, P/rho^2, P, kT, registered fields), the stresses and heat fluxes, the gradients, the
                pair table and the stage's figures (largest c^2, smallest rho, states the EOS cannot hold).
   The RHS evaluates on the simulation's stage; observers evaluate on stages of their own, so observing never
   touches what the RHS built. The pass functions and the pair kinds (pairs/kinds.h) read a model and a stage,
   never the simulation. */
#ifndef SPAM_STAGEIMPL_H
#define SPAM_STAGEIMPL_H

#include <petscsys.h>
#include <spam.h>
#include <spam/impl/kernelimpl.h>
#include <spam/impl/layoutimpl.h>
#include <spam/impl/eosimpl.h>
#include <spam/impl/potentialimpl.h>
#include <spam/impl/pairsimpl.h>
#include "../../../src/interact/tensor.h"

#ifndef SPAM_NAME_LEN
#define SPAM_NAME_LEN 64
#endif

#define SPAM_NTYPES     3 /* the built-in SpamParticleType: fluid, atom, wall */
#define SPAM_MAX_TYPES  8 /* with the user-named ones (-spam_types) */
#define SPAM_TYPE_NAMES 32
/* The records that carry the global state slots (quantities of no particle: a thermostat's friction): last in
   rank 0's state, migrated to rank 0, in no pair, ghost or observation; nstate slots each. */
#define SPAM_TYPE_CARRIER SPAM_MAX_TYPES /* past every particle type */

typedef enum {
  SPAM_PASS_DENSITY = 0,
  SPAM_PASS_GRADIENTS,
  SPAM_PASS_RATES,
  SPAM_NPASS
} SpamPass;

/* Built-in pair kinds: each one an inlined branch of the pass loops. */
typedef enum {
  SPAM_PAIR_NONE = 0,
  SPAM_PAIR_DENSITY,   /* rho_i += m w_ij */
  SPAM_PAIR_GRADIENT,  /* velocity and temperature gradients */
  SPAM_PAIR_CONTINUUM, /* rates of the continuum: Euler, or viscous and conducting */
  SPAM_PAIR_MD,        /* Newtonian pair force of the potential */
  SPAM_NPAIRKIND
} SpamPairKind;

PETSC_EXTERN const char *const SpamPassNames[];
PETSC_EXTERN const char *const SpamPairKindNames[];
PETSC_EXTERN const char *const SpamParticleTypeNames[];

typedef struct {
  PetscInt      ntypes;                                /* the types of -spam_types, built-in first */
  char          name[SPAM_MAX_TYPES][SPAM_TYPE_NAMES]; /* their names */
  PetscInt      cls[SPAM_MAX_TYPES + 1];               /* their behaviour classes (SpamParticleType; -1 for a carrier) */
  unsigned char kind[SPAM_NPASS][SPAM_MAX_TYPES][SPAM_MAX_TYPES];
  /* over the types present in the run: the one kind every pair of a pass gets, or -1 where they differ */
  PetscInt      uniform[SPAM_NPASS];
} SpamRuleTable;

/* Per-particle derived quantities of pass 1, refreshed on ghosts before pass 2: density and the EOS's P/rho^2, P
   and kT, SPAM_NAUX a particle (a constant stride, for the pair loops); the fields that terms register
   (SpamSimRegisterGhostField, e.g. the sound speed of the artificial viscosity) in xaux, nxaux a particle. */
enum {
  SPAM_AUX_RHO = 0,
  SPAM_AUX_PRHO2,
  SPAM_AUX_P,
  SPAM_AUX_T,
  SPAM_NAUX
};
#define SPAM_MAX_AUX 16

/* The parameters of the terms whose pair parts the pair loops evaluate: each is its term's own data
   (terms/transport.c, artvisc.c, gravity.c read their options into it), which the model points to. */
typedef struct {
  PetscReal eta, eta_v, kappa; /* shear and bulk viscosity, heat conductivity */
  PetscInt  rho_mean;          /* 0: geometric, 1: arithmetic mean density of a pair in the gradients */
  PetscBool always;            /* run the gradient pass even with eta = eta_V = kappa = 0 (tests the reduction) */
} SpamTransportParams;

typedef struct {
  PetscReal alpha, beta; /* Monaghan's artificial viscosity (-spam_artvisc_alpha, _beta) */
  PetscBool on;          /* alpha > 0 or beta > 0 */
} SpamArtViscParams;

typedef struct {
  PetscReal g[SPAM_MAX_DIM]; /* body force per unit mass on smoothed particles and atoms (-spam_gravity) */
  PetscInt  ng;              /* components given, checked against dim */
  PetscBool on;              /* a component is not zero */
} SpamGravityParams;

struct _n_SpamModel {
  PetscInt                   dim;
  char                       kernel_type[SPAM_NAME_LEN], eos_type[SPAM_NAME_LEN], potential_type[SPAM_NAME_LEN];
  PetscReal                  h, mass;
  PetscReal                  type_mass[SPAM_MAX_TYPES];       /* each type's mass (model/masses.c), set before the scene is built */
  PetscReal                  type_mass_given[SPAM_MAX_TYPES]; /* -spam_mass_fluid, _atom, _wall, _NAME (0: -spam_mass) */
  PetscBool                  mass_typed, mass_typed_always;   /* the pair loops take each member's mass (unequal masses) */
  PetscInt                   default_type;                    /* SpamParticleType of the scene's particles (-spam_model) */
  SpamKernel                 kernel;
  SpamEOS                    eos;
  SpamPotential              potential;
  SpamPotential              pair_potential[SPAM_MAX_TYPES][SPAM_MAX_TYPES];     /* by type pair: borrowed, potential or one of pot_own */
  SpamPotential              pot_own[SPAM_MAX_TYPES * (SPAM_MAX_TYPES + 1) / 2]; /* the -spam_potential_A:B instances */
  PetscInt                   pot_own_a[SPAM_MAX_TYPES * (SPAM_MAX_TYPES + 1) / 2], pot_own_b[SPAM_MAX_TYPES * (SPAM_MAX_TYPES + 1) / 2], npot_own;
  char                       types_spec[512];      /* -spam_types as given */
  PetscBool                  has_fluid, has_atoms; /* over all ranks */
  PetscReal                  rcut;                 /* max interaction range of the passes */
  PetscReal                  rwide;                /* the widest range a term declares (SpamTerm.range; 0: none) */
  const SpamTransportParams *transport_params;     /* the terms' own parameters (set when the terms are created) */
  const SpamArtViscParams   *artvisc_params;
  const SpamGravityParams   *gravity_params;
  SpamTerm                   terms[16];     /* the terms that act in this run, in registration order (after SetUp) */
  SpamTerm                   all_terms[16]; /* every registered term, created in SetFromOptions */
  PetscInt                   nterms, nall_terms;
  SpamRuleTable              rules;
  char                       rule_spec[SPAM_NPASS][1024];  /* -spam_rule_<pass> as given */
  PetscBool                  type_present[SPAM_MAX_TYPES]; /* over all ranks */
  PetscBool                  transport;                    /* run the gradient pass and the tensor rates */
  PetscInt                   nsig, nflux;                  /* symmetric stress components; sigma/rho^2 and Q/rho^2 per particle */
  PetscBool                  has_walls;                    /* the scene has wall particles: the state carries ledgers */
  PetscInt                   nledger;
  PetscInt                   aux_c; /* the sound speed's slot in xaux, -1 unless a term registered it */
  PetscInt                   nxaux; /* the registered ghost fields per particle */
  char                       xaux_names[SPAM_MAX_AUX][32];
};

struct _n_SpamStage {
  PetscInt             nown, nghost, nstate; /* owned records, ghosts after them; the stride of the states it reads and the rates it writes */
  const SpamNeighbors *nbr;                  /* the Verlet lists its records are paired by */
  const SpamNeighbors *nbr_wide;
  PetscInt             ncarrier;                                           /* this rank's records of the global slots, after the owned ones */
  const PetscReal     *gslot;                                              /* the global state slots at the stage (every rank) */
  PetscErrorCode (*sum)(void *, const PetscReal[], PetscReal[], PetscInt); /* the sequencer's sum over the ranks, for terms
                                                                             whose per-particle part needs one */
  void         *sumctx;                                                    /* ... and those of the widest term's range (NULL: no term reaches further) */
  PetscReal    *rec, *aux, *xaux;                                          /* owned then ghosts: records (stride 2 dim + 1), fields of pass 1, registered fields */
  PetscInt     *ptype, *pgroup;                                            /* owned then ghosts: type and group */
  PetscReal    *flux, *grad;                                               /* owned+ghost sigma/rho^2 and Q/rho^2; owned velocity and temperature gradients */
  SpamPairTable pairs;
  PetscReal     time;                           /* of the RHS being evaluated */
  PetscReal     c2max, rhomin;                  /* this rank's largest sound speed squared and smallest density at pass 1 */
  PetscInt      eos_invalid, eos_invalid_index; /* states outside the EOS's range at pass 1, and the first one */
  PetscReal     eos_invalid_rho, eos_invalid_e; /* ... and its state */
};

/* The linearised stage of the exact Jacobian-vector product for K tangent vectors (the Lyapunov module's, which
   sizes it): owned particles and ghosts' K tangent records (2 dim + 1 each), K (d rho, d(P/rho^2), d kT), K
   linearised sigma/rho^2 and Q/rho^2 (nflux), and the owned particles' K linearised gradients. */
typedef struct {
  PetscInt   K;
  PetscReal *tan, *dd, *dgrad, *dflux;
} SpamLinearStage;

/* The behaviour class of a particle type (SPAM_TYPE_FLUID, _ATOM, _WALL; the built-in types are their own). */
static inline PetscInt SpamModelTypeClass(const SpamModel *model, PetscInt t)
{
  return model->rules.cls[t];
}

/* Is a type of this class in the run (over all ranks, after set-up)? */
static inline PetscBool SpamModelTypeClassPresent(const SpamModel *model, PetscInt cls)
{
  for (PetscInt t = 0; t < model->rules.ntypes; t++)
    if (model->type_present[t] && model->rules.cls[t] == cls) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* The MD potential of a pair of types. */
/* A global slot's value in a state array of the stage's layout, on the rank that holds the slots' records (false
   elsewhere). */
static inline PetscBool SpamStageGlobalSlot(const SpamStage *st, const PetscReal u[], PetscInt slot, PetscReal *value)
{
  if (!st->ncarrier) return PETSC_FALSE;
  *value = u[st->nown * st->nstate + slot];
  return PETSC_TRUE;
}

static inline SpamPotential SpamModelPairPotential(const SpamModel *model, PetscInt a, PetscInt b)
{
  return model->pair_potential[a][b];
}

PETSC_EXTERN PetscLogEvent SPAM_PassDensity, SPAM_PassGradients, SPAM_PassRates, SPAM_PairTable;

/* pairs/passes.c: the passes (compute only, never communicate) and the observers' sweeps */
PETSC_INTERN PetscErrorCode SpamPairTableFill(const SpamModel *, SpamStage *, PetscBool);
PETSC_INTERN PetscErrorCode SpamPassDensity(const SpamModel *, SpamStage *);
PETSC_INTERN PetscErrorCode SpamPassGradients(const SpamModel *, SpamStage *);
PETSC_INTERN PetscErrorCode SpamPassRates(const SpamModel *, SpamStage *, PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPairsSweepDensity(const SpamModel *, const SpamStage *, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPairsSweepVirial(const SpamModel *, const SpamStage *, const PetscReal[], PetscReal *);
PETSC_INTERN PetscErrorCode SpamPairsSweepPotential(const SpamModel *, const SpamStage *, const PetscReal[], PetscReal *);
PETSC_INTERN PetscErrorCode SpamPairsSweepVirialShares(const SpamModel *, const SpamStage *, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPairsSweepPotentialShares(const SpamModel *, const SpamStage *, const PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPairsSweepPrivate(const SpamModel *, const SpamStage *, const PetscReal[], PetscReal[], PetscReal[], PetscReal[], PetscReal[]);
PETSC_INTERN PetscErrorCode SpamPairsVisitExchange(const SpamModel *, SpamStage *, SpamPairVisit, void *);
/* pairs/linearised.c: the linearised passes of the exact JVP */
PETSC_INTERN PetscErrorCode SpamPassDensityJVP(const SpamModel *, const SpamStage *, SpamLinearStage *);
PETSC_INTERN PetscErrorCode SpamPassGradientsJVP(const SpamModel *, const SpamStage *, SpamLinearStage *);
PETSC_INTERN PetscErrorCode SpamPairsSweepTrace(const SpamModel *, const SpamStage *, const PetscReal[], PetscReal[], PetscReal *);
PETSC_INTERN PetscErrorCode SpamPassRatesJVP(const SpamModel *, const SpamStage *, const SpamLinearStage *, PetscReal[]);
/* pairs/points.c: sweeps whose destinations are points (grid nodes) */
PETSC_INTERN PetscErrorCode SpamPairsSweepPoints(const SpamModel *, const SpamStage *, PetscInt, const PetscReal[], PetscReal[], PetscReal[]);

#endif
