/* Equations of state: pressure and temperature from density and specific internal energy, their derivatives,
   and e from rho and T for walls of prescribed temperature. An EOS knows nothing of particles, DM, TS or MPI;
   a type reads its own parameters (SpamEOSOps.setfromoptions) under the instance's prefix. */
#ifndef SPAM_EOSIMPL_H
#define SPAM_EOSIMPL_H

#include <petscsys.h>
#include <petscviewer.h>
#include <spam/types.h>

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
  SpamEOSLinearFn      linear; /* optional: d(P/rho^2)/drho, d(P/rho^2)/de, for the exact tangent dynamics */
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
PETSC_INTERN PetscErrorCode    SpamEOSFinalizePackage(void);
PETSC_INTERN PetscErrorCode    SpamEOSTypeIsLinear(const char[], PetscBool *);
PETSC_INTERN PetscErrorCode    SpamEOSTypeIsEnergyDependent(const char[], PetscBool *);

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
