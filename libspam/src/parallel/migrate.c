/* Migration: each particle moves to the rank owning its (wrapped) position, in one DMSwarm BASIC push.
   DMSwarm's own PIC location loses particles in 3.18 (see the notes), so the destination is computed here. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>

PetscErrorCode SpamMigrate(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);
  MPI_Comm       comm      = PetscObjectComm((PetscObject)sim);
  PetscInt       n, nglobal, *rank, *type, bs;
  PetscReal     *u;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_Migrate, 0, 0, 0, 0));
  PetscCall(DMSwarmGetLocalSize(particles->swarm, &n));
  PetscCall(DMSwarmGetField(particles->swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(DMSwarmGetField(particles->swarm, DMSwarmField_rank, NULL, NULL, (void **)&rank));
  PetscCall(DMSwarmGetField(particles->swarm, "type", NULL, NULL, (void **)&type));
  for (PetscInt p = 0; p < n; p++) {
    PetscMPIInt owner = 0; /* the records of the global slots belong to rank 0 */
    if (type[p] != SPAM_TYPE_CARRIER) PetscCall(SpamOwnerRank(sim, &u[p * bs], &owner));
    rank[p] = owner;
  }
  PetscCall(DMSwarmRestoreField(particles->swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(DMSwarmRestoreField(particles->swarm, DMSwarmField_rank, NULL, NULL, (void **)&rank));
  PetscCall(DMSwarmRestoreField(particles->swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(DMSwarmMigrate(particles->swarm, PETSC_TRUE));
  PetscCall(DMSwarmGetLocalSize(particles->swarm, &n));
  PetscCall(MPIU_Allreduce(&n, &nglobal, 1, MPIU_INT, MPI_SUM, comm));
  PetscCheck(nglobal == particles->nglobal + particles->ncarrier, comm, PETSC_ERR_PLIB, "Migration changed the particle count from %" PetscInt_FMT " to %" PetscInt_FMT, particles->nglobal, nglobal);
  PetscCall(PetscLogEventEnd(SPAM_Migrate, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* The records of the global slots this rank holds (after its particles: rank 0's), as a restart found them. */
PetscErrorCode SpamParticlesSetCarriers(SpamSim sim, PetscInt ncarrier_local)
{
  SpamParticles *particles = SpamSimParticles(sim);

  PetscFunctionBegin;
  particles->ncarrier_local = ncarrier_local;
  PetscFunctionReturn(0);
}
