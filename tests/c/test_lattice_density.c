/* The density of every particle of a perfect periodic lattice equals the lattice sum m sum_R w(|R|) over
   lattice vectors R within the range (self included), for square and triangular lattices, each weight
   function and several ranges, on any number of ranks: the cell lists, ghosts and periodic images
   together find every neighbour exactly once. */
#include <spam.h>
#include <spam/impl/kernelimpl.h>

static const char help[] = "Lattice-sum density test.\n";

static PetscErrorCode LatticeSum(const char *kernel, PetscInt tri, PetscReal h, PetscReal *sum)
{
  SpamKernel k;
  PetscReal  a1[2] = {1.0, 0.0}, a2[2] = {tri ? 0.5 : 0.0, tri ? PetscSqrtReal(3.0) / 2.0 : 1.0};

  PetscFunctionBeginUser;
  PetscCall(SpamKernelCreate(kernel, 2, h, &k));
  *sum = 0.0;
  for (PetscInt i = -10; i <= 10; i++)
    for (PetscInt j = -10; j <= 10; j++) {
      PetscReal x = i * a1[0] + j * a2[0], y = i * a1[1] + j * a2[1], w, dw;
      SpamKernelEvaluate(k, PetscSqrtReal(x * x + y * y), &w, &dw);
      *sum += w;
    }
  PetscCall(SpamKernelDestroy(&k));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  const char *kernels[3]  = {"lucy", "cusp", "monaghan"};
  const char *lattices[2] = {"square", "triangular"};
  PetscReal   hs[3] = {1.5, 2.0, 2.5}, worst = 0.0;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  for (PetscInt t = 0; t < 3; t++)
    for (PetscInt l = 0; l < 2; l++)
      for (PetscInt ih = 0; ih < 3; ih++) {
        SpamSim          sim;
        char             opts[512];
        const PetscReal *rho;
        PetscInt         n;
        PetscReal        expect, err = 0.0, gerr;

        PetscCall(PetscSNPrintf(opts, sizeof(opts), "-spam_scene lattice -spam_lattice %s -spam_lattice_n 12,12 -spam_kernel %s -spam_h %g -spam_kinetic_energy 0", lattices[l], kernels[t], (double)hs[ih]));
        PetscCall(PetscOptionsInsertString(NULL, opts));
        PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
        PetscCall(SpamSimSetFromOptions(sim));
        PetscCall(SpamSimSetUp(sim));
        PetscCall(SpamSimGetDensity(sim, &rho));
        PetscCall(SpamSimGetLocalSize(sim, &n));
        PetscCall(LatticeSum(kernels[t], l, hs[ih], &expect));
        for (PetscInt p = 0; p < n; p++) err = PetscMax(err, PetscAbsReal(rho[p] - expect) / expect);
        PetscCall(MPIU_Allreduce(&err, &gerr, 1, MPIU_REAL, MPIU_MAX, PETSC_COMM_WORLD));
        worst = PetscMax(worst, gerr);
        PetscCheck(gerr <= 1e-13, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%s lattice, %s, h = %g: density differs from the lattice sum %.15g by %.3e relative", lattices[l], kernels[t], (double)hs[ih], (double)expect, (double)gerr);
        PetscCall(SpamSimDestroy(&sim));
      }
  /* Lucy's square-lattice sum written out by hand at h = 1.5: neighbours at 1 (4) and sqrt 2 (4) */
  {
    PetscReal c = 5.0 / PETSC_PI / (1.5 * 1.5), q1 = 1.0 / 1.5, q2 = PetscSqrtReal(2.0) / 1.5, hand, sum;
    hand = c * (1.0 + 4.0 * (1 + 3 * q1) * PetscPowRealInt(1 - q1, 3) + 4.0 * (1 + 3 * q2) * PetscPowRealInt(1 - q2, 3));
    PetscCall(LatticeSum("lucy", 0, 1.5, &sum));
    PetscCheck(PetscAbsReal(sum - hand) <= 1e-14, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "Lucy lattice sum %.15g, by hand %.15g", (double)sum, (double)hand);
  }
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "lattice density: worst relative deviation from the lattice sum %.3e over 18 cases\n", (double)worst));
  PetscCall(PetscFinalize());
  return 0;
}
