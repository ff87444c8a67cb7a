/* Migration: each particle moves to the rank owning its (wrapped) position, in one DMSwarm BASIC push.
   DMSwarm's own PIC location loses particles in 3.18 (see the notes), so the destination is computed here. */
#include <spam/impl/simimpl.h>

PetscErrorCode SpamMigrate(SpamSim sim)
{
  MPI_Comm   comm = PetscObjectComm((PetscObject)sim);
  PetscInt   n, nglobal, *rank, *type, bs;
  PetscReal *u;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_Migrate, 0, 0, 0, 0));
  PetscCall(DMSwarmGetLocalSize(sim->swarm, &n));
  PetscCall(DMSwarmGetField(sim->swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(DMSwarmGetField(sim->swarm, DMSwarmField_rank, NULL, NULL, (void **)&rank));
  PetscCall(DMSwarmGetField(sim->swarm, "type", NULL, NULL, (void **)&type));
  for (PetscInt p = 0; p < n; p++) {
    PetscMPIInt owner = 0; /* the records of the global slots belong to rank 0 */
    if (type[p] != SPAM_TYPE_CARRIER) PetscCall(SpamOwnerRank(sim, &u[p * bs], &owner));
    rank[p] = owner;
  }
  PetscCall(DMSwarmRestoreField(sim->swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(DMSwarmRestoreField(sim->swarm, DMSwarmField_rank, NULL, NULL, (void **)&rank));
  PetscCall(DMSwarmRestoreField(sim->swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(DMSwarmMigrate(sim->swarm, PETSC_TRUE));
  PetscCall(DMSwarmGetLocalSize(sim->swarm, &n));
  PetscCall(MPIU_Allreduce(&n, &nglobal, 1, MPIU_INT, MPI_SUM, comm));
  PetscCheck(nglobal == sim->nglobal + sim->ncarrier, comm, PETSC_ERR_PLIB, "Migration changed the particle count from %" PetscInt_FMT " to %" PetscInt_FMT, sim->nglobal, nglobal);
  PetscCall(PetscLogEventEnd(SPAM_Migrate, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
