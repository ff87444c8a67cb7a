/* The state of a run, gathered by particle id, written exactly (hexadecimal floats) or compared with a written
   one: shared by test_regression and test_register. Public API only. */
#ifndef SPAM_TEST_STATE_COMPARE_H
#define SPAM_TEST_STATE_COMPARE_H

#include <spam.h>
#include <stdio.h>

/* x, v, e of all particles, ordered by id, on rank 0 (NULL elsewhere). */
PETSC_UNUSED static PetscErrorCode GatherById(SpamSim sim, PetscInt nvar, PetscReal **all)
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

/* The energies, sizes and the records x, v, e (on rank 0) of the present state. Collective. */
PETSC_UNUSED static PetscErrorCode GatherState(SpamSim sim, SpamEnergies *en, PetscInt *dim, PetscInt *N, PetscInt *nvar, PetscReal **x)
{
  PetscFunctionBeginUser;
  PetscCall(SpamSimGetEnergies(sim, en));
  PetscCall(SpamSimGetDimension(sim, dim));
  PetscCall(SpamSimGetGlobalSize(sim, N));
  *nvar = 2 * *dim + 1;
  PetscCall(GatherById(sim, *nvar, x));
  PetscFunctionReturn(0);
}

/* Writes the state after `steps` steps to file (rank 0). Collective. */
PETSC_UNUSED static PetscErrorCode StateWrite(SpamSim sim, PetscInt steps, const char file[])
{
  PetscMPIInt  rank;
  PetscInt     dim, N, nvar;
  PetscReal   *x;
  SpamEnergies en;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)sim), &rank));
  PetscCall(GatherState(sim, &en, &dim, &N, &nvar, &x));
  if (rank == 0) {
    FILE *fp = fopen(file, "w");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot write %s", file);
    fprintf(fp, "%d %d %d %a\n", (int)N, (int)nvar, (int)steps, (double)en.total);
    for (PetscInt i = 0; i < N; i++) {
      for (PetscInt k = 0; k < nvar; k++) fprintf(fp, "%a%c", (double)x[i * nvar + k], k + 1 < nvar ? ' ' : '\n');
    }
    PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "Cannot write %s", file);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "recorded %" PetscInt_FMT " particles after %" PetscInt_FMT " steps in %s\n", N, steps, file));
  }
  PetscCall(PetscFree(x));
  PetscFunctionReturn(0);
}

/* Compares the state after `steps` steps with the one in file, to rtol relative to each field's largest
   magnitude (0: bit for bit), the total energy too unless skip_energy. Collective; fails on rank 0. */
PETSC_UNUSED static PetscErrorCode StateCompare(SpamSim sim, PetscInt steps, const char cfile[], PetscReal rtol, PetscBool skip_energy)
{
  PetscMPIInt  rank, size;
  PetscInt     dim, N, nvar;
  PetscReal   *x;
  SpamEnergies en;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)sim), &rank));
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)sim), &size));
  PetscCall(GatherState(sim, &en, &dim, &N, &nvar, &x));
  if (rank == 0) {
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
  PetscFunctionReturn(0);
}

#endif
