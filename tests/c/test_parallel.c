/* A parallel run gives the serial answer: the scene given on the command line runs on all ranks and, on
   rank 0 alone, serially; after -steps N steps their states, matched by particle id, must agree to
   -tol (relative to each field's largest magnitude), and the global particle count must not change. */
#include "state_compare.h"

static const char help[] = "Parallel-versus-serial agreement test.\n";

int main(int argc, char **argv)
{
  SpamSim      par, ser = NULL;
  PetscMPIInt  rank, size;
  PetscInt     steps = 100, dim, N, nvar;
  PetscReal    tol = 1e-10, *xp = NULL, *xs = NULL;
  SpamEnergies ep, es;

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-tol", &tol, NULL));
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &par));
  PetscCall(SpamSimSetFromOptions(par));
  PetscCall(SpamSimSetUp(par));
  PetscCall(SpamSimStep(par, steps));
  PetscCall(SpamSimGetEnergies(par, &ep));
  PetscCall(SpamSimGetDimension(par, &dim));
  PetscCall(SpamSimGetGlobalSize(par, &N));
  nvar = 2 * dim + 1;
  PetscCall(GatherById(par, nvar, &xp));
  if (rank == 0) {
    PetscReal scale[3] = {0, 0, 0}, diff[3] = {0, 0, 0}, worst = 0.0;
    PetscInt  nser, t;
    PetscCall(SpamSimCreate(PETSC_COMM_SELF, &ser));
    PetscCall(SpamSimSetFromOptions(ser));
    PetscCall(SpamSimSetUp(ser));
    PetscCall(SpamSimStep(ser, steps));
    PetscCall(SpamSimGetEnergies(ser, &es));
    PetscCall(SpamSimGetGlobalSize(ser, &nser));
    PetscCheck(nser == N, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Serial run has %" PetscInt_FMT " particles, parallel %" PetscInt_FMT, nser, N);
    PetscCall(GatherById(ser, nvar, &xs));
    for (PetscInt i = 0; i < N; i++)
      for (PetscInt k = 0; k < nvar; k++) {
        t        = k < dim ? 0 : (k < 2 * dim ? 1 : 2);
        scale[t] = PetscMax(scale[t], PetscAbsReal(xs[i * nvar + k]));
        diff[t]  = PetscMax(diff[t], PetscAbsReal(xs[i * nvar + k] - xp[i * nvar + k]));
      }
    for (t = 0; t < 3; t++) worst = PetscMax(worst, scale[t] > 0 ? diff[t] / scale[t] : diff[t]);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "%d ranks vs serial after %" PetscInt_FMT " steps, %" PetscInt_FMT " particles: positions %.2e, velocities %.2e, energies %.2e (relative), total energy %.2e\n", size, steps, N, (double)(diff[0] / scale[0]), (double)(diff[1] / scale[1]), (double)(scale[2] > 0 ? diff[2] / scale[2] : diff[2]), (double)(PetscAbsReal(ep.total - es.total) / PetscAbsReal(es.total))));
    PetscCheck(worst <= tol, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Parallel and serial states differ by %.3e relative, more than -tol %.1e", (double)worst, (double)tol);
    PetscCheck(PetscAbsReal(ep.total - es.total) <= tol * PetscAbsReal(es.total), PETSC_COMM_SELF, PETSC_ERR_PLIB, "Total energies differ: %.16g vs %.16g", (double)ep.total, (double)es.total);
    PetscCall(PetscFree(xs));
    PetscCall(PetscFree(xp));
    PetscCall(SpamSimDestroy(&ser));
  }
  PetscCall(SpamSimDestroy(&par));
  PetscCall(PetscFinalize());
  return 0;
}
