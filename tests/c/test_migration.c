/* Migration and ghosts after large moves: every particle of a perfect periodic lattice is shifted by a
   lattice vector longer than two subdomains (so each crosses two or more subdomains, and most the periodic
   boundary, in one move). After the rebuild the global count is unchanged, every particle lives on the
   rank that owns its position, and every density still equals the lattice sum (ghosts and periodic images
   found again). The same lattice starts entirely on rank 0 in the channel scenes' tests. */
#include <spam/impl/simimpl.h>

static const char help[] = "Migration across several subdomains and the periodic boundary.\n";

int main(int argc, char **argv)
{
  SpamSim          sim;
  PetscInt         n, N, shift[2] = {7, 9}, misplaced = 0, gmis;
  PetscMPIInt      rank;
  PetscReal       *u, rho0 = 0.0, err = 0.0, gerr;
  const PetscReal *rho;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCall(PetscOptionsInsertString(NULL, "-spam_scene lattice -spam_lattice_n 12,12 -spam_h 1.5 -spam_kinetic_energy 0"));
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimGetDensity(sim, &rho));
  if (sim->particles.nown) rho0 = rho[0];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &rho0, 1, MPIU_REAL, MPI_MAX, PETSC_COMM_WORLD));

  /* move every particle by the lattice vector (7, 9): the lattice maps onto itself */
  PetscCall(VecGetArray(sim->X, &u));
  for (PetscInt p = 0; p < sim->particles.nown; p++)
    for (PetscInt d = 0; d < 2; d++) u[p * sim->particles.nstate + d] += shift[d];
  PetscCall(VecRestoreArray(sim->X, &u));
  PetscCall(SpamRebuild(sim));

  PetscCall(SpamSimGetGlobalSize(sim, &N));
  PetscCall(SpamSimGetLocalSize(sim, &n));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
  PetscCheck(n == N && N == 144, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%" PetscInt_FMT " particles after the move, expected 144", n);
  PetscCall(VecGetArray(sim->X, &u));
  for (PetscInt p = 0; p < sim->particles.nown; p++) {
    PetscMPIInt owner;
    PetscCall(SpamOwnerRank(sim, &u[p * sim->particles.nstate], &owner));
    if (owner != rank) misplaced++;
  }
  PetscCall(VecRestoreArray(sim->X, &u));
  PetscCallMPI(MPI_Allreduce(&misplaced, &gmis, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
  PetscCheck(gmis == 0, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%" PetscInt_FMT " particles live on a rank that does not own their position", gmis);
  PetscCall(SpamSimGetDensity(sim, &rho));
  for (PetscInt p = 0; p < sim->particles.nown; p++) err = PetscMax(err, PetscAbsReal(rho[p] - rho0) / rho0);
  PetscCallMPI(MPI_Allreduce(&err, &gerr, 1, MPIU_REAL, MPI_MAX, PETSC_COMM_WORLD));
  PetscCheck(gerr <= 1e-13, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "Densities changed by %.3e relative after the move", (double)gerr);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "migration: 144 particles moved by (7, 9) on a %" PetscInt_FMT " x %" PetscInt_FMT " rank grid: none lost or misplaced, densities within %.1e of the lattice sum\n", sim->particles.proc_grid[0], sim->particles.proc_grid[1], (double)gerr));
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
