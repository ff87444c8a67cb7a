/* Pure pair functions of viscous, heat-conducting smoothed particles (seed section 6.2; DESIGN.md for the
   tensor form). Symmetric tensors are stored as dim(dim+1)/2 components (SpamSymIndex). */
#ifndef SPAM_INTERACT_TRANSPORT_H
#define SPAM_INTERACT_TRANSPORT_H

#include "tensor.h"

/* Mean density of a pair in the gradient sums: geometric (the seed's choice) or arithmetic. */
static inline PetscReal SpamIactPairDensity(PetscInt mean, PetscReal rhoi, PetscReal rhoj)
{
  return mean ? 0.5 * (rhoi + rhoj) : PetscSqrtReal(rhoi * rhoj);
}

/* Gradient pass: <grad v>_ab = -m sum_j (dx_a / r) w' (v_i - v_j)_b / rho_ij and
   <grad T>_a = -m sum_j (T_i - T_j) (dx_a / r) w' / rho_ij. The pair adds the same amounts to i and j
   (both the separation and the differences change sign). g[] holds dim*dim velocity-gradient terms, then dim
   temperature-gradient terms. */
static inline void SpamIactGradients(PetscInt dim, PetscReal m, const PetscReal dx[], PetscReal dwr, const PetscReal vi[], const PetscReal vj[], PetscReal Ti, PetscReal Tj, PetscReal rhoij, PetscReal g[])
{
  PetscReal c = -m * dwr / rhoij;

  for (PetscInt a = 0; a < dim; a++) {
    for (PetscInt b = 0; b < dim; b++) g[a * dim + b] = c * dx[a] * (vi[b] - vj[b]);
    g[dim * dim + a] = c * dx[a] * (Ti - Tj);
  }
}

/* Constitutive closure of one particle: sigma = (-P + eta_V tr D) I + eta (2D - (2/dim) tr D I) with D the
   symmetric part of grad v, and Q = -kappa grad T; returned divided by rho^2. */
static inline void SpamIactStress(PetscInt dim, PetscReal eta, PetscReal eta_v, PetscReal kappa, PetscReal rho, PetscReal P, const PetscReal g[], PetscReal S[], PetscReal q[])
{
  PetscReal tr = 0.0, irho2 = 1.0 / (rho * rho);

  for (PetscInt a = 0; a < dim; a++) tr += g[a * dim + a];
  for (PetscInt a = 0; a < dim; a++)
    for (PetscInt b = a; b < dim; b++) {
      PetscReal Dab = 0.5 * (g[a * dim + b] + g[b * dim + a]), sig = 2.0 * eta * Dab;
      if (a == b) sig += -P + eta_v * tr - 2.0 * eta * tr / dim;
      S[SpamSymIndex(dim, a, b)] = sig * irho2;
    }
  for (PetscInt a = 0; a < dim; a++) q[a] = -kappa * g[dim * dim + a] * irho2;
}

/* Rates of a pair with S = sigma_i/rho_i^2 + sigma_j/rho_j^2 and q = Q_i/rho_i^2 + Q_j/rho_j^2:
     dv_i/dt += f = m S . grad_i w,  dv_j/dt -= f
     de_i/dt and de_j/dt += de_mech = -(m/2) S : (v_ij grad_i w)
     de_i/dt += de_heat = -m q . grad_i w,  de_j/dt -= de_heat */
static inline void SpamIactTransportRates(PetscInt dim, PetscReal m, const PetscReal dx[], PetscReal dwr, const PetscReal vi[], const PetscReal vj[], const PetscReal Si[], const PetscReal Sj[], const PetscReal qi[], const PetscReal qj[], PetscReal f[], PetscReal *de_mech, PetscReal *de_heat)
{
  PetscReal gw[SPAM_MAX_DIM], c = dwr, mech = 0.0, heat = 0.0;

  for (PetscInt a = 0; a < dim; a++) gw[a] = c * dx[a];
  for (PetscInt a = 0; a < dim; a++) {
    PetscReal fa = 0.0;
    for (PetscInt b = 0; b < dim; b++) {
      PetscInt  k   = SpamSymIndex(dim, a, b);
      PetscReal Sab = Si[k] + Sj[k];
      fa += Sab * gw[b];
      mech += Sab * (vi[a] - vj[a]) * gw[b];
    }
    f[a] = m * fa;
    heat += (qi[a] + qj[a]) * gw[a];
  }
  *de_mech = -0.5 * m * mech;
  *de_heat = -m * heat;
}

/* The linearisations of the four above for the tangent dynamics (Lyapunov), in the direction ddx = delta x_i -
   delta x_j, ddv = delta v_i - delta v_j, with d2wr = (d(w'/r)/dr) / r (delta (w'/r) = d2wr r_ij . ddx) and the
   members' delta rho, delta T, delta P. */
static inline PetscReal SpamIactPairDensityJVP(PetscInt mean, PetscReal rhoi, PetscReal rhoj, PetscReal drhoi, PetscReal drhoj)
{
  return mean ? 0.5 * (drhoi + drhoj) : 0.5 * PetscSqrtReal(rhoi * rhoj) * (drhoi / rhoi + drhoj / rhoj);
}

static inline void SpamIactGradientsJVP(PetscInt dim, PetscReal m, const PetscReal dx[], PetscReal dwr, PetscReal d2wr, const PetscReal vi[], const PetscReal vj[], PetscReal Ti, PetscReal Tj, PetscReal rhoij, const PetscReal ddx[], const PetscReal ddv[], PetscReal dTi, PetscReal dTj, PetscReal drhoij, PetscReal dg[])
{
  PetscReal c = -m * dwr / rhoij, s = 0.0, dc;

  for (PetscInt a = 0; a < dim; a++) s += dx[a] * ddx[a];
  dc = -m * (d2wr * s / rhoij - dwr * drhoij / (rhoij * rhoij));
  for (PetscInt a = 0; a < dim; a++) {
    for (PetscInt b = 0; b < dim; b++) dg[a * dim + b] = dc * dx[a] * (vi[b] - vj[b]) + c * (ddx[a] * (vi[b] - vj[b]) + dx[a] * ddv[b]);
    dg[dim * dim + a] = dc * dx[a] * (Ti - Tj) + c * (ddx[a] * (Ti - Tj) + dx[a] * (dTi - dTj));
  }
}

/* delta (sigma / rho^2) = delta sigma / rho^2 - 2 sigma delta rho / rho^3, and the same of Q. */
static inline void SpamIactStressJVP(PetscInt dim, PetscReal eta, PetscReal eta_v, PetscReal kappa, PetscReal rho, PetscReal P, const PetscReal g[], const PetscReal dg[], PetscReal drho, PetscReal dP, PetscReal dS[], PetscReal dq[])
{
  PetscReal tr = 0.0, dtr = 0.0, irho2 = 1.0 / (rho * rho), c = 2.0 * drho / rho;

  for (PetscInt a = 0; a < dim; a++) {
    tr += g[a * dim + a];
    dtr += dg[a * dim + a];
  }
  for (PetscInt a = 0; a < dim; a++)
    for (PetscInt b = a; b < dim; b++) {
      PetscReal sig = eta * (g[a * dim + b] + g[b * dim + a]), dsig = eta * (dg[a * dim + b] + dg[b * dim + a]);
      if (a == b) {
        sig += -P + eta_v * tr - 2.0 * eta * tr / dim;
        dsig += -dP + eta_v * dtr - 2.0 * eta * dtr / dim;
      }
      dS[SpamSymIndex(dim, a, b)] = (dsig - c * sig) * irho2;
    }
  for (PetscInt a = 0; a < dim; a++) dq[a] = -kappa * (dg[dim * dim + a] - c * g[dim * dim + a]) * irho2;
}

static inline void SpamIactTransportRatesJVP(PetscInt dim, PetscReal m, const PetscReal dx[], PetscReal dwr, PetscReal d2wr, const PetscReal vi[], const PetscReal vj[], const PetscReal Si[], const PetscReal Sj[], const PetscReal qi[], const PetscReal qj[], const PetscReal ddx[], const PetscReal ddv[], const PetscReal dSi[], const PetscReal dSj[], const PetscReal dqi[], const PetscReal dqj[], PetscReal df[], PetscReal *dde_mech, PetscReal *dde_heat)
{
  PetscReal gw[SPAM_MAX_DIM], dgw[SPAM_MAX_DIM], s = 0.0, mech = 0.0, heat = 0.0;

  for (PetscInt a = 0; a < dim; a++) s += dx[a] * ddx[a];
  for (PetscInt a = 0; a < dim; a++) {
    gw[a]  = dwr * dx[a];
    dgw[a] = d2wr * s * dx[a] + dwr * ddx[a];
  }
  for (PetscInt a = 0; a < dim; a++) {
    PetscReal fa = 0.0;
    for (PetscInt b = 0; b < dim; b++) {
      PetscInt  k = SpamSymIndex(dim, a, b);
      PetscReal S = Si[k] + Sj[k], dS = dSi[k] + dSj[k];
      fa += dS * gw[b] + S * dgw[b];
      mech += dS * (vi[a] - vj[a]) * gw[b] + S * (ddv[a] * gw[b] + (vi[a] - vj[a]) * dgw[b]);
    }
    df[a] = m * fa;
    heat += (dqi[a] + dqj[a]) * gw[a] + (qi[a] + qj[a]) * dgw[a];
  }
  *dde_mech = -0.5 * m * mech;
  *dde_heat = -m * heat;
}

/* Diagonal of the Jacobian of the viscous and conducting rates (for the phase-space compression tr J).
   dg_i/dv_i and dg_i/dT_i (g the gradients above) are the same vector A_i = sum_j -m_j w'_ij/r_ij r_ij / rho_ij
   for every component: d<grad v>_ab/dv_i,c = delta_bc A_a. A neighbour j's gradient depends on v_i and T_i through
   the pair alone, with -m_i w'_ij/r_ij r_ij / rho_ij. Through sigma = 2 eta D + (eta_V - 2 eta/dim) tr D I - P I,
     sum_a d(dv_i,a/dt)/dv_i,a = C_v Sigma_i,  d(de_i/dt)/de_i (heat) = kappa dT_i/de_i Sigma_i,
     Sigma_i = A_i . G_i / rho_i^2 + sum_j (-m_i w'_ij/r_ij / rho_ij) m_j w'_ij r_ij / rho_j^2,
   with G_i = sum_j m_j w'_ij/r_ij r_ij (the rates' kernel gradient sum) and C_v = eta (dim + 1 - 2/dim) + eta_V. */
static inline PetscReal SpamIactTransportTraceCoefficient(PetscInt dim, PetscReal eta, PetscReal eta_v)
{
  return eta * (dim + 1.0 - 2.0 / dim) + eta_v;
}

/* One pair's share of A_i (the partner's mass m_j) and of G_i, and its neighbour term of Sigma_i (m_i, m_j,
   the partner's rho_j). Both members of a pair take the same neighbour form with i and j exchanged; A and G
   change sign with r_ij. */
static inline PetscReal SpamIactTransportTracePair(PetscInt dim, PetscReal mi, PetscReal mj, const PetscReal dx[], PetscReal dwr, PetscReal rhoij, PetscReal rhoj, PetscReal A[], PetscReal G[])
{
  PetscReal r2 = 0.0;

  for (PetscInt a = 0; a < dim; a++) {
    A[a] += -mj * dwr / rhoij * dx[a];
    G[a] += mj * dwr * dx[a];
    r2 += dx[a] * dx[a];
  }
  return (-mi * dwr / rhoij) * (mj * dwr * r2) / (rhoj * rhoj);
}

#endif
