/* Pure pair functions of molecular dynamics: Newtonian pair forces and the potential-energy split. */
#ifndef SPAM_INTERACT_MD_H
#define SPAM_INTERACT_MD_H

#include <petscsys.h>

/* dv_i/dt += f with f = -(1/m_i) phi'(r) r_ij / r (invm = 1/m_i, the member's own mass: a = F/m); j gets -f
   with invm = 1/m_j (one call for both with one mass); dphir = phi'(r)/r. */
static inline void SpamIactPairForce(PetscInt dim, PetscReal invm, const PetscReal dx[], PetscReal dphir, PetscReal f[])
{
  PetscReal coef = -invm * dphir;

  for (PetscInt d = 0; d < dim; d++) f[d] = coef * dx[d];
}

/* Its linearisation (the tangent dynamics, Lyapunov) in the direction ddx = delta x_i - delta x_j, with
   d2phir = (d(phi'/r)/dr) / r = (phi'' - phi'/r) / r^2: delta f = -(1/m_i) (d2phir (r_ij . ddx) r_ij + (phi'/r) ddx). */
static inline void SpamIactPairForceJVP(PetscInt dim, PetscReal invm, const PetscReal dx[], PetscReal dphir, PetscReal d2phir, const PetscReal ddx[], PetscReal df[])
{
  PetscReal s = 0.0;

  for (PetscInt d = 0; d < dim; d++) s += dx[d] * ddx[d];
  for (PetscInt d = 0; d < dim; d++) df[d] = -invm * (d2phir * s * dx[d] + dphir * ddx[d]);
}

/* A pair's virial r_ij . F_ij = -phi'(r) r (F_ij = -phi'(r) r_ij / r, the force on i). */
static inline PetscReal SpamIactPairVirial(PetscReal dphi, PetscReal r)
{
  return -dphi * r;
}

/* Each member of a pair is given half the pair energy. */
static inline PetscReal SpamIactPotentialShare(PetscReal phi)
{
  return 0.5 * phi;
}

#endif
