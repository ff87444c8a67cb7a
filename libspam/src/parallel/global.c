/* The global state slots live in records after rank 0's particles; every rank needs their values at a stage
   (a thermostat's friction acts on every particle): rank 0 broadcasts them. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>

/* values[k] = global slot k of the state u (stride nstate), on every rank. Collective. */
PetscErrorCode SpamGlobalSlotsShare(SpamSim sim, const PetscReal u[], PetscReal values[])
{
  SpamParticles *particles = SpamSimParticles(sim);
  PetscMPIInt    rank;

  PetscFunctionBegin;
  if (!particles->nglobal_slots) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)sim), &rank));
  if (!rank)
    for (PetscInt k = 0; k < particles->nglobal_slots; k++) values[k] = u[(particles->nown + k / particles->nstate) * particles->nstate + k % particles->nstate];
  PetscCallMPI(MPI_Bcast(values, (PetscMPIInt)particles->nglobal_slots, MPIU_REAL, 0, PetscObjectComm((PetscObject)sim)));
  PetscFunctionReturn(0);
}
