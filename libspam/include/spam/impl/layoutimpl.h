/* The particle-state layout: which slots of a particle's state are positions, velocities, first-order
   quantities, ledgers, integrator history and module slots. spam's TS types read this, never SpamSim: they
   get it from the TS (SpamTSGetLayout), where the simulation composes it. */
#ifndef SPAM_LAYOUTIMPL_H
#define SPAM_LAYOUTIMPL_H

#include <petscts.h>

/* Layout of one particle's dynamical record: positions, velocities, specific internal energy.
   The TS state holds one of these per particle, then ledgers, history and the tangent vectors. */
#define SPAM_X(dim) 0
#define SPAM_V(dim) (dim)
#define SPAM_E(dim) (2 * (dim))

typedef struct {
  PetscInt   dim;
  PetscInt   nstate;                   /* slots per particle */
  PetscInt   x, v, e;                  /* offsets: positions (dim, second order in time), velocities (dim), e */
  PetscInt   nrec;                     /* the dynamical record x, v, e: 2 dim + 1 */
  PetscInt   ledger, nledger;          /* integrals booked by the RHS (walls' heat and impulse, sigma_xy) */
  PetscInt   history, nhistory;        /* the integrator's own slots (multistep history) */
  PetscInt   tangent, ntangent;        /* the Lyapunov module's tangent vectors: ntangent records of nrec reals, last */
  PetscInt   nlocal;                   /* particles on this rank */
  PetscInt   nglobal_slots;            /* slots of no particle, in records after rank 0's particles (integrated by RK only) */
  PetscInt   ncarrier_local;           /* ... the number of those records on this rank */
  PetscInt64 generation;               /* counts re-neighbourings: particles may have moved between ranks or been reordered */
  PetscBool  velocity_rates;           /* some first-order rate depends on the velocities (smoothed particles, ledgers) */
  char       position_forces_why[512]; /* empty when the accelerations depend on positions alone; else why not */
} SpamLayout;

/* The layout of the simulation whose state the TS advances. */
PETSC_INTERN PetscErrorCode SpamTSGetLayout(TS, SpamLayout **);
PETSC_INTERN PetscErrorCode SpamTSSetLayout(TS, SpamLayout *);

/* ts/: spam's own TS types (-ts_type leapfrog, stoermer4), for forces that depend on positions only. A type
   that keeps per-particle history in the state composes "SpamTSGetStateSlots_C" (TS, const SpamLayout *,
   PetscInt *): SpamSimSetUp asks it for the slot count before it lays out the swarm's state field. A type with
   state of its own beyond the slots (step counters) composes "SpamTSCheckpointGet_C" (TS, PetscInt *n,
   PetscReal a[SPAM_TS_CHECKPOINT_MAX]) and "SpamTSCheckpointSet_C" (TS, PetscInt n, const PetscReal a[]): a
   checkpoint saves those values, a restart sets them after its re-neighbouring. */
#define SPAM_TS_CHECKPOINT_MAX 8
PETSC_INTERN PetscErrorCode SpamTSCreate_Leapfrog(TS);
PETSC_INTERN PetscErrorCode SpamTSCreate_Stoermer4(TS);
PETSC_INTERN PetscErrorCode SpamTSCheckPositionForces(TS, const SpamLayout *, const char[]);
PETSC_INTERN PetscErrorCode SpamTSCheckFixedStep(TS);
PETSC_INTERN PetscErrorCode SpamTSCheckParticleSlots(TS, const SpamLayout *);

/* The ledger: per-particle integrals carried in the TS state after the record, so that the integrator's
   own quadrature accumulates them and balance identities hold to rounding. For wall particles: the internal
   energy and momentum they would receive (heat, impulse); for smoothed particles: the integral of sigma_xy. */
#define SPAM_LEDGER_HEAT(dim)    0
#define SPAM_LEDGER_IMPULSE(dim) 1
#define SPAM_LEDGER_SXY(dim)     (1 + (dim))
#define SPAM_NLEDGER(dim)        (2 + (dim))

#endif
