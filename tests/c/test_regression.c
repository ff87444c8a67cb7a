/* Behaviour unchanged across a refactoring (and two runs that must agree: -skip_energy ignores the total energy): the scene given on the command line runs -steps N steps; its state
   (positions, velocities, e of every particle, ordered by id) and its total energy are either written to
   -write FILE (hexadecimal floats, exact) or compared with -compare FILE, to -rtol relative to each field's
   largest magnitude (-rtol 0: bit for bit). Uses the public API only, so the same program records a state on
   one commit and checks it on another. Regenerate the recorded states with tests/c/regression/record.sh. */
#include <spam.h>
#include <stdio.h>

static const char help[] = "Recorded-state regression test.\n";

/* x, v, e of all particles, ordered by id, on rank 0 (NULL elsewhere). */
static PetscErrorCode GatherById(SpamSim sim, PetscInt nvar, PetscReal **all)
{
  MPI_Comm         comm;
  PetscMPIInt      size, rank, nloc;
  PetscInt         n, N, stride;
  const PetscReal *u;
  const PetscInt  *id;
  PetscReal       *send, *recv = NULL;
  PetscMPIInt     *counts = NULL, *displs = NULL;

  PetscFunctionBeginUser;
  *all = NULL;
  PetscCall(PetscObjectGetComm((PetscObject)sim, &comm));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(SpamSimGetLocalSize(sim, &n));
  PetscCall(SpamSimGetGlobalSize(sim, &N));
  PetscCall(SpamSimGetParticleIds(sim, &id));
  PetscCall(SpamSimGetStateArray(sim, &u, &stride));
  PetscCall(PetscMalloc1(n * (nvar + 1) + 1, &send));
  for (PetscInt p = 0; p < n; p++) {
    send[p * (nvar + 1)] = (PetscReal)id[p];
    for (PetscInt k = 0; k < nvar; k++) send[p * (nvar + 1) + 1 + k] = u[p * stride + k];
  }
  PetscCall(SpamSimRestoreStateArray(sim, &u));
  nloc = (PetscMPIInt)(n * (nvar + 1));
  if (rank == 0) PetscCall(PetscMalloc3(size, &counts, size, &displs, N * (nvar + 1), &recv));
  PetscCallMPI(MPI_Gather(&nloc, 1, MPI_INT, counts, 1, MPI_INT, 0, comm));
  if (rank == 0) {
    displs[0] = 0;
    for (PetscMPIInt r = 1; r < size; r++) displs[r] = displs[r - 1] + counts[r - 1];
    PetscCheck(displs[size - 1] + counts[size - 1] == N * (nvar + 1), PETSC_COMM_SELF, PETSC_ERR_PLIB, "Particles were lost or duplicated");
  }
  PetscCallMPI(MPI_Gatherv(send, nloc, MPIU_REAL, recv, counts, displs, MPIU_REAL, 0, comm));
  if (rank == 0) {
    PetscCall(PetscCalloc1(N * nvar, all));
    for (PetscInt q = 0; q < N; q++) {
      PetscInt i = (PetscInt)recv[q * (nvar + 1)];
      for (PetscInt k = 0; k < nvar; k++) (*all)[i * nvar + k] = recv[q * (nvar + 1) + 1 + k];
    }
    PetscCall(PetscFree3(counts, displs, recv));
  }
  PetscCall(PetscFree(send));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  SpamSim      sim;
  PetscMPIInt  rank, size;
  PetscInt     steps = 100, dim, N, nvar;
  PetscReal    rtol = 1e-13, *x = NULL;
  PetscBool    skip_energy               = PETSC_FALSE;
  char         wfile[PETSC_MAX_PATH_LEN] = "", cfile[PETSC_MAX_PATH_LEN] = "";
  SpamEnergies en;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-rtol", &rtol, NULL));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-skip_energy", &skip_energy, NULL)); /* the same motion, energies booked differently */
  PetscCall(PetscOptionsGetString(NULL, NULL, "-write", wfile, sizeof(wfile), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-compare", cfile, sizeof(cfile), NULL));
  PetscCheck(wfile[0] || cfile[0], PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "Give -write FILE or -compare FILE");
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimStep(sim, steps));
  PetscCall(SpamSimGetEnergies(sim, &en));
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCall(SpamSimGetGlobalSize(sim, &N));
  nvar = 2 * dim + 1;
  PetscCall(GatherById(sim, nvar, &x));
  if (rank == 0 && wfile[0]) {
    FILE *fp = fopen(wfile, "w");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot write %s", wfile);
    fprintf(fp, "%d %d %d %a\n", (int)N, (int)nvar, (int)steps, (double)en.total);
    for (PetscInt i = 0; i < N; i++) {
      for (PetscInt k = 0; k < nvar; k++) fprintf(fp, "%a%c", (double)x[i * nvar + k], k + 1 < nvar ? ' ' : '\n');
    }
    PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "Cannot write %s", wfile);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "recorded %" PetscInt_FMT " particles after %" PetscInt_FMT " steps in %s\n", N, steps, wfile));
  }
  if (rank == 0 && cfile[0]) {
    FILE     *fp = fopen(cfile, "r");
    int       rN, rnvar, rsteps;
    double    rtotal, v;
    PetscReal scale[3] = {0, 0, 0}, diff[3] = {0, 0, 0}, worst = 0.0, ediff;
    PetscInt  nbits = 0;
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot read the recorded state %s", cfile);
    PetscCheck(fscanf(fp, "%d %d %d %la", &rN, &rnvar, &rsteps, &rtotal) == 4, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "%s: not a recorded state", cfile);
    PetscCheck(rN == N && rnvar == nvar && rsteps == steps, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "%s holds %d particles x %d after %d steps; this run has %" PetscInt_FMT " x %" PetscInt_FMT " after %" PetscInt_FMT, cfile, rN, rnvar, rsteps, N, nvar, steps);
    for (PetscInt i = 0; i < N; i++)
      for (PetscInt k = 0; k < nvar; k++) {
        PetscInt t = k < dim ? 0 : (k < 2 * dim ? 1 : 2);
        PetscCheck(fscanf(fp, "%la", &v) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "%s: truncated", cfile);
        scale[t] = PetscMax(scale[t], PetscAbsReal(v));
        diff[t]  = PetscMax(diff[t], PetscAbsReal(v - x[i * nvar + k]));
        if (v != x[i * nvar + k]) nbits++;
      }
    fclose(fp);
    for (PetscInt t = 0; t < 3; t++) worst = PetscMax(worst, scale[t] > 0 ? diff[t] / scale[t] : diff[t]);
    ediff = skip_energy ? 0.0 : PetscAbsReal(en.total - rtotal) / PetscMax(PetscAbsReal(rtotal), PETSC_SMALL);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "%d rank(s) against %s after %" PetscInt_FMT " steps, %" PetscInt_FMT " particles: positions %.2e, velocities %.2e, e %.2e (relative), total energy %.2e; %s (%" PetscInt_FMT " of %" PetscInt_FMT " numbers differ)\n", size, cfile, steps, N, (double)(scale[0] > 0 ? diff[0] / scale[0] : diff[0]), (double)(scale[1] > 0 ? diff[1] / scale[1] : diff[1]), (double)(scale[2] > 0 ? diff[2] / scale[2] : diff[2]), (double)ediff, nbits ? "not bit for bit" : "bit for bit", nbits, N * nvar));
    PetscCheck(worst <= rtol && ediff <= PetscMax(rtol, 0.0), PETSC_COMM_SELF, PETSC_ERR_PLIB, "The state differs from the recorded one by %.3e relative (total energy %.3e), more than -rtol %.1e", (double)worst, (double)ediff, (double)rtol);
  }
  PetscCall(PetscFree(x));
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
