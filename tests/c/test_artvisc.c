/* Monaghan's artificial viscosity pair function (libspam/src/interact/artvisc.h), in the manner of SWIFT's
   tests/testSymmetry.c: on random pairs in 1, 2 and 3 dimensions (Lucy's w'(r)/r at random r < h, random
   velocities, sound speeds and densities),
     - swapping i and j gives the opposite force and the same heating, bit for bit (momentum conserved);
     - the pair conserves energy: m f . (v_i - v_j) + 2 m de = 0 to rounding, alone and with the inviscid
       pressure terms of continuum.h;
     - Pi_ij equals a direct evaluation of (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij for approaching pairs,
       is 0 for receding ones, and the viscosity only heats (de >= 0);
   and over random clouds of particles the summed momentum and energy rates vanish to rounding.
   Regenerate nothing: the test draws its own pairs (fixed seed). */
#include <spam/impl/kernelimpl.h>
#include "interact/continuum.h"
#include "interact/artvisc.h"

static const char help[] = "Artificial-viscosity pair symmetry and conservation test.\n";

static unsigned long long state = 0x2545F4914F6CDD1DULL;

static PetscReal Uniform(PetscReal a, PetscReal b) /* xorshift64*, uniform on [a, b) */
{
  state ^= state >> 12;
  state ^= state << 25;
  state ^= state >> 27;
  return a + (b - a) * (PetscReal)((state * 0x2545F4914F6CDD1DULL) >> 11) * (1.0 / 9007199254740992.0);
}

int main(int argc, char **argv)
{
  PetscInt  npairs = 100000, napproach = 0, nclouds = 20;
  PetscReal worst_energy = 0.0, worst_pi = 0.0, worst_cloud_p = 0.0, worst_cloud_e = 0.0;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-pairs", &npairs, NULL));
  for (PetscInt dim = 1; dim <= 3; dim++) {
    SpamKernel k;
    PetscReal  h = 1.7;
    PetscCall(SpamKernelCreate("lucy", dim, h, &k));
    for (PetscInt n = 0; n < npairs; n++) {
      PetscReal dx[3], mdx[3], vi[3], vj[3], r2 = 0.0, r, w, dw, dwr, vdx = 0.0;
      PetscReal m = Uniform(0.1, 2.0), alpha = Uniform(0.0, 2.0), beta = Uniform(0.0, 4.0), ci = Uniform(0.1, 3.0), cj = Uniform(0.1, 3.0), rhoi = Uniform(0.05, 2.0), rhoj = Uniform(0.05, 2.0);
      PetscReal fij[3], fji[3], deij, deji, fe[3], dee, pi, mu, direct, scale, residual;

      do {
        r2 = 0.0;
        for (PetscInt d = 0; d < dim; d++) {
          dx[d] = Uniform(-h, h);
          r2 += dx[d] * dx[d];
        }
      } while (r2 >= h * h || r2 < 1e-6 * h * h);
      for (PetscInt d = 0; d < dim; d++) {
        mdx[d] = -dx[d];
        vi[d]  = Uniform(-2.0, 2.0);
        vj[d]  = Uniform(-2.0, 2.0);
        vdx += (vi[d] - vj[d]) * dx[d];
      }
      r = PetscSqrtReal(r2);
      SpamKernelEvaluate(k, r, &w, &dw);
      dwr = dw / r;

      /* symmetry: (j, i) sees -r_ij and the velocities exchanged */
      SpamIactArtViscRates(dim, m, alpha, beta, h, dx, dwr, vi, vj, ci, cj, rhoi, rhoj, fij, &deij);
      SpamIactArtViscRates(dim, m, alpha, beta, h, mdx, dwr, vj, vi, cj, ci, rhoj, rhoi, fji, &deji);
      for (PetscInt d = 0; d < dim; d++) PetscCheck(fij[d] == -fji[d], PETSC_COMM_SELF, PETSC_ERR_PLIB, "%" PetscInt_FMT "D pair %" PetscInt_FMT ": f_ij = %.17g but f_ji = %.17g", dim, n, (double)fij[d], (double)fji[d]);
      PetscCheck(deij == deji, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%" PetscInt_FMT "D pair %" PetscInt_FMT ": de_i = %.17g but de_j = %.17g", dim, n, (double)deij, (double)deji);

      /* Pi against a direct evaluation; only approaching pairs are viscous, and they are heated */
      pi = SpamIactArtViscPi(dim, alpha, beta, h, dx, vi, vj, ci, cj, rhoi, rhoj);
      if (vdx < 0.0) {
        napproach++;
        mu     = h * vdx / (r2 + 0.01 * h * h);
        direct = (-alpha * (ci + cj) / 2.0 * mu + beta * mu * mu) / ((rhoi + rhoj) / 2.0);
        PetscCheck(pi >= 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Pi_ij = %g < 0 for an approaching pair", (double)pi);
        worst_pi = PetscMax(worst_pi, PetscAbsReal(pi - direct) / PetscMax(direct, PETSC_SMALL));
        PetscCheck(PetscAbsReal(pi - direct) <= 1e-13 * direct, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Pi_ij = %.17g, direct evaluation %.17g", (double)pi, (double)direct);
      } else {
        PetscCheck(pi == 0.0 && deij == 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "a receding pair has Pi_ij = %g, de = %g", (double)pi, (double)deij);
      }
      PetscCheck(deij >= 0.0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "the viscosity cools: de = %g", (double)deij);

      /* energy: m f . v_ij + 2 m de = 0, the viscosity alone and with the pressure terms */
      SpamIactEulerRates(dim, m, dx, dwr, vi, vj, Uniform(0.0, 3.0), Uniform(0.0, 3.0), fe, &dee);
      for (PetscInt pass = 0; pass < 2; pass++) {
        PetscReal work = 0.0, heat = 2.0 * m * (deij + (pass ? dee : 0.0));
        scale = PetscAbsReal(heat); /* relative to the terms' magnitudes: the sum over d may cancel */
        for (PetscInt d = 0; d < dim; d++) {
          PetscReal t = m * (fij[d] + (pass ? fe[d] : 0.0)) * (vi[d] - vj[d]);
          work += t;
          scale += PetscAbsReal(t);
        }
        scale        = PetscMax(scale, PETSC_SMALL);
        residual     = PetscAbsReal(work + heat) / scale;
        worst_energy = PetscMax(worst_energy, residual);
        PetscCheck(residual <= 1e-14, PETSC_COMM_SELF, PETSC_ERR_PLIB, "%" PetscInt_FMT "D pair %" PetscInt_FMT ": work %.17g and heat %.17g do not cancel (relative %g)", dim, n, (double)work, (double)heat, (double)residual);
      }
    }

    /* clouds: the summed rates of all pairs, as the pass driver sums them, conserve momentum and energy */
    for (PetscInt c = 0; c < nclouds; c++) {
      const PetscInt N = 40;
      PetscReal      x[40][3], v[40][3], cs[40], rho[40], a[40][3], de[40], m = Uniform(0.5, 1.5), P[3] = {0, 0, 0}, E = 0.0, Pscale = 0.0, Escale = 0.0;
      for (PetscInt i = 0; i < N; i++) {
        for (PetscInt d = 0; d < dim; d++) {
          x[i][d] = Uniform(0.0, 2.0 * h);
          v[i][d] = Uniform(-1.0, 1.0);
          a[i][d] = 0.0;
        }
        cs[i]  = Uniform(0.5, 2.0);
        rho[i] = Uniform(0.5, 2.0);
        de[i]  = 0.0;
      }
      for (PetscInt i = 0; i < N; i++)
        for (PetscInt j = i + 1; j < N; j++) {
          PetscReal dx[3], r2 = 0.0, w, dw, f[3], dij;
          for (PetscInt d = 0; d < dim; d++) {
            dx[d] = x[i][d] - x[j][d];
            r2 += dx[d] * dx[d];
          }
          if (r2 >= h * h) continue;
          SpamKernelEvaluate(k, PetscSqrtReal(r2), &w, &dw);
          SpamIactArtViscRates(dim, m, 1.0, 2.0, h, dx, dw / PetscSqrtReal(r2), v[i], v[j], cs[i], cs[j], rho[i], rho[j], f, &dij);
          for (PetscInt d = 0; d < dim; d++) {
            a[i][d] += f[d];
            a[j][d] -= f[d];
          }
          de[i] += dij;
          de[j] += dij;
        }
      for (PetscInt i = 0; i < N; i++) {
        for (PetscInt d = 0; d < dim; d++) {
          P[d] += m * a[i][d];
          Pscale += PetscAbsReal(m * a[i][d]);
          E += m * a[i][d] * v[i][d];
          Escale += PetscAbsReal(m * a[i][d] * v[i][d]);
        }
        E += m * de[i];
        Escale += PetscAbsReal(m * de[i]);
      }
      for (PetscInt d = 0; d < dim; d++) worst_cloud_p = PetscMax(worst_cloud_p, PetscAbsReal(P[d]) / PetscMax(Pscale, PETSC_SMALL));
      worst_cloud_e = PetscMax(worst_cloud_e, PetscAbsReal(E) / PetscMax(Escale, PETSC_SMALL));
    }
    PetscCall(SpamKernelDestroy(&k));
  }
  PetscCheck(napproach > npairs, PETSC_COMM_SELF, PETSC_ERR_PLIB, "only %" PetscInt_FMT " approaching pairs drawn", napproach);
  PetscCheck(worst_cloud_p <= 1e-14 && worst_cloud_e <= 1e-14, PETSC_COMM_SELF, PETSC_ERR_PLIB, "clouds: summed momentum rate %g, energy rate %g (relative to the sums of magnitudes)", (double)worst_cloud_p, (double)worst_cloud_e);
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "artificial viscosity: %" PetscInt_FMT " pairs (%" PetscInt_FMT " approaching) in 1-3D symmetric bit for bit; energy residual %.2e, Pi against direct %.2e; clouds: momentum %.2e, energy %.2e\n", 3 * npairs, napproach, (double)worst_energy, (double)worst_pi, (double)worst_cloud_p, (double)worst_cloud_e));
  PetscCall(PetscFinalize());
  return 0;
}
