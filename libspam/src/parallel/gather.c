/* Gathers of whole per-particle records to rank 0, for writers that need the particles in one place (the
   extended-XYZ output): the only gather of particle data, here with the other MPI. */
#include <spam/impl/parallelimpl.h>

/* Rank 0 receives every rank's n records of bs reals, in rank order, in a new array *all of *N records (NULL and
   0 elsewhere); free it with PetscFree(). Collective. */
PetscErrorCode SpamGatherToZero(SpamSim sim, PetscInt bs, PetscInt n, const PetscReal a[], PetscInt *N, PetscReal **all)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt rank, size, cnt, *counts = NULL, *displs = NULL;
  PetscInt    total = 0;
  PetscReal   dummy = 0.0;
  PetscInt64  big;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscMPIIntCast(n * bs, &cnt));
  if (rank == 0) PetscCall(PetscMalloc2(size, &counts, size, &displs));
  PetscCallMPI(MPI_Gather(&cnt, 1, MPI_INT, counts, 1, MPI_INT, 0, comm));
  if (rank == 0) {
    big = 0;
    for (PetscMPIInt r = 0; r < size; r++) {
      PetscCall(PetscMPIIntCast(big, &displs[r]));
      big += counts[r];
    }
    total = (PetscInt)(big / bs);
    PetscCall(PetscMalloc1(big + 1, all));
  } else *all = NULL;
  PetscCallMPI(MPI_Gatherv(n ? a : &dummy, cnt, MPIU_REAL, rank == 0 ? *all : NULL, counts, displs, MPIU_REAL, 0, comm));
  if (rank == 0) PetscCall(PetscFree2(counts, displs));
  *N = total;
  PetscFunctionReturn(0);
}
