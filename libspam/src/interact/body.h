/* Pure functions of a uniform body force (gravity): the acceleration it adds and the potential energy it
   stores. Walls move as prescribed and feel neither. */
#ifndef SPAM_INTERACT_BODY_H
#define SPAM_INTERACT_BODY_H

#include <petscsys.h>

/* dv/dt += g. */
static inline void SpamIactBodyAcceleration(PetscInt dim, const PetscReal g[], PetscReal dvdt[])
{
  for (PetscInt d = 0; d < dim; d++) dvdt[d] += g[d];
}

/* -m g . x, of the unwrapped position: with it, E = K + U + Phi is conserved in periodic directions too. */
static inline PetscReal SpamIactBodyPotential(PetscInt dim, PetscReal m, const PetscReal g[], const PetscReal x[])
{
  PetscReal gx = 0.0;

  for (PetscInt d = 0; d < dim; d++) gx += g[d] * x[d];
  return -m * gx;
}

#endif
