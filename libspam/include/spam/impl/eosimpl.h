/* Equations of state: pressure and temperature from density and specific internal energy.
   An EOS knows nothing of particles, DM, TS or MPI. */
#ifndef SPAM_EOSIMPL_H
#define SPAM_EOSIMPL_H

#include <petscsys.h>
#include <petscviewer.h>

typedef struct _p_SpamEOS *SpamEOS;

/* P / rho^2 (what the motion equations use), P and kT from rho and e. */
typedef void (*SpamEOSStateFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T);
/* Adiabatic sound speed squared, dP/drho at constant entropy (= dP/drho + (P/rho^2) dP/de): time-step estimates. */
typedef PetscReal (*SpamEOSSoundFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e);
/* e from rho and T: what a wall of prescribed temperature is given. */
typedef PetscErrorCode (*SpamEOSEnergyFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal T, PetscReal *e);

struct _p_SpamEOS {
  char            type[64];
  PetscReal       mass;             /* particle mass, for the isentropic constant 1/(2 m^2) */
  PetscBool       energy_dependent; /* does P depend on e? (integrators that need position-only forces ask) */
  SpamEOSStateFn  state;
  SpamEOSEnergyFn energy;
  SpamEOSSoundFn  sound2;
  PetscReal       param[8];
};

PETSC_EXTERN PetscFunctionList SpamEOSList;
PETSC_EXTERN PetscErrorCode    SpamEOSRegister(const char[], PetscErrorCode (*)(SpamEOS));
PETSC_EXTERN PetscErrorCode    SpamEOSRegisterAll(void);
PETSC_EXTERN PetscErrorCode    SpamEOSCreate(const char[], PetscReal, SpamEOS *);
PETSC_EXTERN PetscErrorCode    SpamEOSDestroy(SpamEOS *);
PETSC_EXTERN PetscErrorCode    SpamEOSView(SpamEOS, PetscViewer);

PETSC_EXTERN PetscErrorCode SpamEOSCreate_Ideal(SpamEOS);
PETSC_EXTERN PetscErrorCode SpamEOSCreate_Isentropic(SpamEOS);
PETSC_EXTERN PetscErrorCode SpamEOSCreate_Rho2m1(SpamEOS);

#endif
