/* Equations of state: pressure and temperature from density and specific internal energy, their derivatives,
   and e from rho and T for walls of prescribed temperature. An EOS knows nothing of particles, DM, TS or MPI;
   a type reads its own parameters (SpamEOSOps.setfromoptions) under the instance's prefix. */
#ifndef SPAM_EOSIMPL_H
#define SPAM_EOSIMPL_H

#include <petscsys.h>
#include <petscviewer.h>

typedef struct _p_SpamEOS *SpamEOS;

/* P / rho^2 (what the motion equations use), P and kT from rho and e. Returns false where the state lies
   outside the type's range (e.g. P <= 0 or kT <= 0 of an expansion): the caller reports it and does not use it. */
typedef PetscBool (*SpamEOSStateFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e, PetscReal *P_rho2, PetscReal *P, PetscReal *T);
/* dP/drho at constant e, dP/de at constant rho, and the same of kT: sound speeds and linearisations. */
typedef void (*SpamEOSDerivativesFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e, PetscReal *dPdrho, PetscReal *dPde, PetscReal *dTdrho, PetscReal *dTde);
/* Adiabatic sound speed squared, where a type has a closed form (otherwise from the derivatives). */
typedef PetscReal (*SpamEOSSoundFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal e);
/* e from rho and T: what a wall of prescribed temperature is given. */
typedef PetscErrorCode (*SpamEOSEnergyFn)(const struct _p_SpamEOS *, PetscReal rho, PetscReal T, PetscReal *e);

typedef struct {
  PetscErrorCode (*setfromoptions)(SpamEOS, PetscOptionItems *); /* inside the simulation's options block */
  PetscErrorCode (*view)(SpamEOS, PetscViewer);
  PetscErrorCode (*destroy)(SpamEOS);
} SpamEOSOps;

struct _p_SpamEOS {
  char                 type[64];
  char                 prefix[64];       /* option names of this instance: -<prefix><name> */
  PetscReal            mass;             /* particle mass, for kT = m e and the isentropic constant 1/(2 m^2) */
  PetscBool            energy_dependent; /* does P depend on e? (integrators that need position-only forces ask) */
  SpamEOSStateFn       state;
  SpamEOSDerivativesFn derivatives;
  SpamEOSSoundFn       sound2; /* optional */
  SpamEOSEnergyFn      energy;
  SpamEOSOps           ops;
  void                *data; /* the type's parameters */
};

PETSC_EXTERN PetscFunctionList SpamEOSList;
PETSC_EXTERN PetscErrorCode    SpamEOSRegister(const char[], PetscErrorCode (*)(SpamEOS));
PETSC_EXTERN PetscErrorCode    SpamEOSRegisterAll(void);
PETSC_EXTERN PetscErrorCode    SpamEOSCreate(const char[], const char[], PetscReal, SpamEOS *);
PETSC_EXTERN PetscErrorCode    SpamEOSSetFromOptions(SpamEOS, PetscOptionItems *);
PETSC_EXTERN PetscErrorCode    SpamEOSOptionName(SpamEOS, const char[], char[], size_t);
PETSC_EXTERN PetscErrorCode    SpamEOSDestroy(SpamEOS *);
PETSC_EXTERN PetscErrorCode    SpamEOSView(SpamEOS, PetscViewer);

/* Adiabatic sound speed squared, dP/drho at constant entropy = dP/drho|e + (P/rho^2) dP/de|rho. */
static inline PetscReal SpamEOSSound2(const struct _p_SpamEOS *eos, PetscReal rho, PetscReal e)
{
  PetscReal Prho2, P, T, dPdrho, dPde, dTdrho, dTde;

  if (eos->sound2) return eos->sound2(eos, rho, e);
  (void)eos->state(eos, rho, e, &Prho2, &P, &T);
  eos->derivatives(eos, rho, e, &dPdrho, &dPde, &dTdrho, &dTde);
  return dPdrho + Prho2 * dPde;
}

PETSC_EXTERN PetscErrorCode SpamEOSCreate_Ideal(SpamEOS);
PETSC_EXTERN PetscErrorCode SpamEOSCreate_Isentropic(SpamEOS);
PETSC_EXTERN PetscErrorCode SpamEOSCreate_Rho2m1(SpamEOS);
PETSC_EXTERN PetscErrorCode SpamEOSCreate_Dense(SpamEOS);
PETSC_EXTERN PetscErrorCode SpamEOSCreate_Tait(SpamEOS);
PETSC_EXTERN PetscErrorCode SpamEOSCreate_Gamma(SpamEOS);

#endif
