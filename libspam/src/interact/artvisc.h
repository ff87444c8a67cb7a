/* Monaghan's artificial viscosity as a pure pair function (Monaghan and Gingold 1983; Monaghan 1992, eq. 4.1).
   Inputs are one pair's geometry and the two members' data; outputs are the pair's contributions, added to
   those of the inviscid equations (continuum.h). It knows nothing of lists, DM, TS or MPI.

     Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij   if v_ij . r_ij < 0, else 0
     mu_ij = h v_ij . r_ij / (r_ij^2 + eps h^2),  eps = 0.01
     c_ij = (c_i + c_j) / 2,  rho_ij = (rho_i + rho_j) / 2

   Pi_ij enters beside P_i/rho_i^2 + P_j/rho_j^2, so with grad_i w_ij = w'(r) r_ij / r = dwr r_ij:
     dv_i/dt += f,  dv_j/dt -= f,  f = -m Pi_ij dwr r_ij
     de_i/dt = de_j/dt += (m/2) Pi_ij dwr v_ij . r_ij
   The pair conserves momentum (f and -f) and energy: m f . v_i - m f . v_j + 2 m de = 0. Since Pi_ij >= 0
   only for approaching pairs and w' <= 0, de >= 0: the viscosity only heats. */
#ifndef SPAM_INTERACT_ARTVISC_H
#define SPAM_INTERACT_ARTVISC_H

#include <petscsys.h>

#define SPAM_ARTVISC_EPS 0.01

/* Pi_ij of one pair; dx = r_i - r_j, vi, vj the velocities, ci, cj the sound speeds, rhoi, rhoj the densities. */
static inline PetscReal SpamIactArtViscPi(PetscInt dim, PetscReal alpha, PetscReal beta, PetscReal h, const PetscReal dx[], const PetscReal vi[], const PetscReal vj[], PetscReal ci, PetscReal cj, PetscReal rhoi, PetscReal rhoj)
{
  PetscReal vdx = 0.0, r2 = 0.0, mu;

  for (PetscInt d = 0; d < dim; d++) {
    vdx += (vi[d] - vj[d]) * dx[d];
    r2 += dx[d] * dx[d];
  }
  if (vdx >= 0.0) return 0.0;
  mu = h * vdx / (r2 + SPAM_ARTVISC_EPS * h * h);
  return (-alpha * 0.5 * (ci + cj) * mu + beta * mu * mu) / (0.5 * (rhoi + rhoj));
}

/* The pair's artificial-viscosity contributions: f to dv_i/dt (-f to dv_j/dt) and de to both de/dt, with
   dwr = w'(r)/r. Written like SpamIactEulerRates with Pi_ij in place of P_i/rho_i^2 + P_j/rho_j^2. */
static inline void SpamIactArtViscRates(PetscInt dim, PetscReal m, PetscReal alpha, PetscReal beta, PetscReal h, const PetscReal dx[], PetscReal dwr, const PetscReal vi[], const PetscReal vj[], PetscReal ci, PetscReal cj, PetscReal rhoi, PetscReal rhoj, PetscReal f[], PetscReal *de)
{
  PetscReal pi = SpamIactArtViscPi(dim, alpha, beta, h, dx, vi, vj, ci, cj, rhoi, rhoj), coef = -m * pi * dwr, vdx = 0.0;

  for (PetscInt d = 0; d < dim; d++) {
    f[d] = coef * dx[d];
    vdx += (vi[d] - vj[d]) * dx[d];
  }
  *de = -0.5 * coef * vdx;
}

#endif
