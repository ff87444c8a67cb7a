/* The global state slots live in records after rank 0's particles; every rank needs their values at a stage
   (a thermostat's friction acts on every particle): rank 0 broadcasts them. */
#include <spam/impl/simimpl.h>

/* values[k] = global slot k of the state u (stride nstate), on every rank. Collective. */
PetscErrorCode SpamGlobalSlotsShare(SpamSim sim, const PetscReal u[], PetscReal values[])
{
  PetscMPIInt rank;

  PetscFunctionBegin;
  if (!sim->nglobal_slots) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)sim), &rank));
  if (!rank)
    for (PetscInt k = 0; k < sim->nglobal_slots; k++) values[k] = u[(sim->nown + k / sim->nstate) * sim->nstate + k % sim->nstate];
  PetscCallMPI(MPI_Bcast(values, (PetscMPIInt)sim->nglobal_slots, MPIU_REAL, 0, PetscObjectComm((PetscObject)sim)));
  PetscFunctionReturn(0);
}
