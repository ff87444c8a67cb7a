/* Pure pair functions of the smoothed-particle equations (seed sections 3 and 6.2; DESIGN.md for the
   tensor form). Inputs are one pair's geometry and the two members' data; outputs are the pair's
   contributions. They know nothing of lists, DM, TS or MPI. */
#ifndef SPAM_INTERACT_CONTINUUM_H
#define SPAM_INTERACT_CONTINUUM_H

#include <petscsys.h>

/* Masses. Every pair function here takes the mass m of the member's partner: with masses by type
   (-spam_mass_atom, ...) the loops (pairs/passes.c) call a function once for i with m = m_j and once for j
   with m = m_i, and with one mass once for both. So
     rho_i   = sum_j m_j w_ij,
     dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) grad_i w_ij,
     de_i/dt =  (1/2) sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) v_ij . grad_i w_ij,
   and likewise the gradients, the viscous and conducting rates (transport.h) and the artificial viscosity
   (artvisc.h); the pair then exchanges momentum m_i m_j (...) both ways, and m_i de_i + m_j de_j balances the
   kinetic energy. MD (md.h) divides the pair force F_ij = -grad_i phi by the member's own mass: a_i = F_ij / m_i.

   Density: each member of a pair receives m w(r_ij), m the partner's mass. */
static inline PetscReal SpamIactDensity(PetscReal m, PetscReal w)
{
  return m * w;
}

/* Its linearisation (the tangent dynamics, Lyapunov): with ddx = delta x_i - delta x_j, d rho_i = m w'(r) r_ij . ddx / r. */
static inline PetscReal SpamIactDensityJVP(PetscInt dim, PetscReal m, const PetscReal dx[], PetscReal dwr, const PetscReal ddx[])
{
  PetscReal s = 0.0;

  for (PetscInt d = 0; d < dim; d++) s += dx[d] * ddx[d];
  return m * dwr * s;
}

/* Inviscid motion and energy: with sigma = -P I,
     dv_i/dt += f,  dv_j/dt -= f,  f = -m (P_i/rho_i^2 + P_j/rho_j^2) w'(r) r_ij / r
     de_i/dt = de_j/dt += (m/2) (P_i/rho_i^2 + P_j/rho_j^2) w'(r) v_ij . r_ij / r
   with dwr = w'(r)/r. The coefficient is formed in the same order as the MD force so that the isentropic fluid and MD
   with phi = w agree bit for bit at unit mass. */
static inline void SpamIactEulerRates(PetscInt dim, PetscReal m, const PetscReal dx[], PetscReal dwr, const PetscReal vi[], const PetscReal vj[], PetscReal ai, PetscReal aj, PetscReal f[], PetscReal *de)
{
  PetscReal coef = -m * (ai + aj) * dwr, vdx = 0.0;

  for (PetscInt d = 0; d < dim; d++) {
    f[d] = coef * dx[d];
    vdx += (vi[d] - vj[d]) * dx[d];
  }
  *de = -0.5 * coef * vdx;
}

/* The linearisation of SpamIactEulerRates in the direction (ddx, ddv, dai, daj): ddx = delta x_i - delta x_j,
   ddv = delta v_i - delta v_j, dai = delta (P_i/rho_i^2) (likewise daj), d2wr = (d(w'/r)/dr) / r, so that
   delta (w'/r) = d2wr r_ij . ddx. Gives delta f (j gets -delta f) and delta de (the same for both members). */
static inline void SpamIactEulerRatesJVP(PetscInt dim, PetscReal m, const PetscReal dx[], PetscReal dwr, PetscReal d2wr, const PetscReal vi[], const PetscReal vj[], PetscReal ai, PetscReal aj, const PetscReal ddx[], const PetscReal ddv[], PetscReal dai, PetscReal daj, PetscReal df[], PetscReal *dde)
{
  PetscReal coef = -m * (ai + aj) * dwr, s = 0.0, vdx = 0.0, dvdx = 0.0, dcoef;

  for (PetscInt d = 0; d < dim; d++) {
    s += dx[d] * ddx[d];
    vdx += (vi[d] - vj[d]) * dx[d];
    dvdx += ddv[d] * dx[d] + (vi[d] - vj[d]) * ddx[d];
  }
  dcoef = -m * ((dai + daj) * dwr + (ai + aj) * d2wr * s);
  for (PetscInt d = 0; d < dim; d++) df[d] = dcoef * dx[d] + coef * ddx[d];
  *dde = -0.5 * (dcoef * vdx + coef * dvdx);
}

/* The pair's share of the diagonal d(de_i/dt)/de_i of the rates above, through P_i(rho_i, e_i) alone (rho is a
   function of the positions): (1/2) (dP_i/de_i / rho_i^2) m w'(r) v_ij . r_ij / r. The caller multiplies by
   (dP_i/de_i) / (2 rho_i^2); this returns m dwr v_ij . r_ij, the same for both members of the pair. The viscous
   form's mechanical term (transport.h) has the same derivative, its pressure entering S_i as -P_i/rho_i^2. */
static inline PetscReal SpamIactEulerTraceE(PetscInt dim, PetscReal m, const PetscReal dx[], PetscReal dwr, const PetscReal vi[], const PetscReal vj[])
{
  PetscReal vdx = 0.0;

  for (PetscInt d = 0; d < dim; d++) vdx += (vi[d] - vj[d]) * dx[d];
  return m * dwr * vdx;
}

#endif
