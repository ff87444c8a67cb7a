/* Smoothed fields on a grid (SpamSimGetGridFields), an observer whose destinations are grid nodes, not particles:
   after -steps N steps of the scene on the command line, the density and momentum density on an -n NX,NY grid
   of the periodic box integrate to the total mass and momentum (each particle's weight function integrates to one,
   and the midpoint rule of a smooth periodic function is accurate far beyond -tol), and on several ranks the grid
   is the serial one (-write FILE on 1 rank, -compare FILE -rtol R on more). Public API only. */
#include <spam.h>
#include <stdio.h>

static const char help[] = "Smoothed fields on grid nodes: mass and momentum integrals, ranks.\n";

int main(int argc, char **argv)
{
  SpamSim      sim;
  SpamEnergies en;
  PetscInt     n[3] = {32, 32, 1}, nn = 3, steps = 0, N, dim = 2, np;
  PetscReal    tol = 1e-6, rtol = 1e-12, *rho, *mom, mass = 1.0, lo[3], hi[3], area = 1.0, M = 0.0, P[3] = {0, 0, 0}, ptot = 0.0;
  char         wfile[PETSC_MAX_PATH_LEN] = "", cfile[PETSC_MAX_PATH_LEN] = "";
  PetscMPIInt  rank;
  PetscBool    periodic = PETSC_TRUE;

  PetscCall(SpamInitialize(&argc, &argv, NULL, help));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCall(PetscOptionsGetIntArray(NULL, NULL, "-n", n, &nn, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-tol", &tol, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-rtol", &rtol, NULL));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-periodic_box", &periodic, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-write", wfile, sizeof(wfile), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-compare", cfile, sizeof(cfile), NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-spam_mass", &mass, NULL));
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimStep(sim, steps));
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCall(SpamSimGetBox(sim, lo, hi));
  PetscCall(SpamSimGetGlobalSize(sim, &np));
  N = 1;
  for (PetscInt d = 0; d < dim; d++) {
    N *= n[d];
    area *= (hi[d] - lo[d]) / n[d];
  }
  PetscCall(PetscMalloc2(N, &rho, N * dim, &mom));
  PetscCall(SpamSimGetGridFields(sim, n, rho, mom));
  PetscCall(SpamSimGetEnergies(sim, &en));
  for (PetscInt g = 0; g < N; g++) {
    M += rho[g] * area;
    for (PetscInt d = 0; d < dim; d++) P[d] += mom[g * dim + d] * area;
  }
  for (PetscInt d = 0; d < dim; d++) ptot += PetscAbsReal(en.momentum[d]) + PetscSqrtReal(2.0 * mass * np * en.kinetic) / dim; /* momentum scale */
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "grid %" PetscInt_FMT " nodes: mass integral %.15g (particles %.15g, relative error %.2e), momentum integral %.6e %.6e (particles %.6e %.6e, error %.2e of %.3e)\n", N, (double)M, (double)(mass * np), (double)(PetscAbsReal(M - mass * np) / (mass * np)), (double)P[0], (double)P[1],
                        (double)en.momentum[0], (double)en.momentum[1], (double)(PetscAbsReal(P[0] - en.momentum[0]) + PetscAbsReal(P[1] - en.momentum[1])), (double)ptot));
  if (periodic) {
    PetscCheck(PetscAbsReal(M - mass * np) <= tol * mass * np, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "the grid's mass %g is not the particles' %g to %g", (double)M, (double)(mass * np), (double)tol);
    for (PetscInt d = 0; d < dim; d++) PetscCheck(PetscAbsReal(P[d] - en.momentum[d]) <= tol * ptot, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "the grid's momentum %g is not the particles' %g", (double)P[d], (double)en.momentum[d]);
  }
  if (wfile[0] && !rank) {
    FILE *f = fopen(wfile, "w");
    PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", wfile);
    for (PetscInt g = 0; g < N; g++) fprintf(f, "%a\n", (double)rho[g]);
    fclose(f);
  }
  if (cfile[0]) {
    PetscReal err = 0.0, scale = 0.0;
    if (!rank) {
      FILE *f = fopen(cfile, "r");
      PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot read %s", cfile);
      for (PetscInt g = 0; g < N; g++) {
        double v;
        PetscCheck(fscanf(f, "%la", &v) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "%s: too few values", cfile);
        err   = PetscMax(err, PetscAbsReal(v - rho[g]));
        scale = PetscMax(scale, PetscAbsReal(v));
      }
      fclose(f);
    }
    PetscCallMPI(MPI_Bcast(&err, 1, MPIU_REAL, 0, PETSC_COMM_WORLD));
    PetscCallMPI(MPI_Bcast(&scale, 1, MPIU_REAL, 0, PETSC_COMM_WORLD));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "grid against %s: largest difference %.3e of %.3e\n", cfile, (double)err, (double)scale));
    PetscCheck(err <= rtol * scale, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "the grid differs from %s by %g relative, beyond -rtol %g", cfile, (double)(err / scale), (double)rtol);
  }
  PetscCall(PetscFree2(rho, mom));
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
