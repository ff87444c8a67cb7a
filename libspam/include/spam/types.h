/* spam's handle types and the function types a new kernel, equation of state or pair potential provides:
   what the registries of spam.h (SpamKernelRegister, SpamEOSRegister, SpamPotentialRegister) need. */
#ifndef SPAM_TYPES_H
#define SPAM_TYPES_H

#include <petscsys.h>

typedef struct _p_SpamSim       *SpamSim;
typedef struct _p_SpamKernel    *SpamKernel;
typedef struct _p_SpamEOS       *SpamEOS;
typedef struct _p_SpamPotential *SpamPotential;
typedef struct _p_SpamTerm      *SpamTerm;
typedef struct _n_SpamModel      SpamModel; /* private: the physics of a run (spam/impl/stageimpl.h) */
typedef struct _n_SpamStage      SpamStage; /* private: one evaluation's working state */
typedef struct _n_SpamLists      SpamLists; /* private: the Verlet lists and their skin (spam/impl/pairsimpl.h) */

/* A weight function's shape f(q) and df/dq on 0 <= q < 1 for unit range, zero beyond. */
typedef void (*SpamKernelShapeFn)(PetscReal q, PetscReal *f, PetscReal *dfdq);

/* An EOS: P / rho^2 (what the motion equations use), P and kT from rho and e, false where the state lies
   outside the type's range; dP/drho at constant e, dP/de at constant rho, and the same of kT; e from rho and
   T (what a wall of prescribed temperature is given); optionally a closed form of the adiabatic c^2. */
typedef PetscBool (*SpamEOSStateFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T);
typedef void (*SpamEOSDerivativesFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde);
typedef PetscReal (*SpamEOSSoundFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e);
typedef PetscErrorCode (*SpamEOSEnergyFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal T, PetscReal *e);
/* The exact partial derivatives of the P / rho^2 the state function returns, d/drho at constant e and d/de at
   constant rho: the linearised EOS of the tangent dynamics (Lyapunov), optional. */
typedef void (*SpamEOSLinearFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e, PetscReal *dPrho2_drho, PetscReal *dPrho2_de);

/* A pair potential: phi(r) and dphi/dr. */
typedef void (*SpamPotentialFn)(const struct _p_SpamPotential *, PetscReal r, PetscReal *phi, PetscReal *dphi);
/* ... and d^2 phi/dr^2, for the linearised forces of the tangent dynamics (Lyapunov), optional. */
typedef PetscReal (*SpamPotentialSecondFn)(const struct _p_SpamPotential *, PetscReal r);

#endif
