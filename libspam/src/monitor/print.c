/* The print monitor: energies every -spam_monitor N steps. */
#include <spam/impl/simimpl.h>

static PetscErrorCode PrintObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  MPI_Comm            comm = PetscObjectComm((PetscObject)sim);
  const SpamEnergies *en   = &o->en;
  PetscReal           pmax = PetscMax(PetscAbsReal(en->momentum[0]), PetscMax(PetscAbsReal(en->momentum[1]), PetscAbsReal(en->momentum[2])));

  PetscFunctionBegin;
  (void)mon;
  if (o->step % sim->monitor_every) PetscFunctionReturn(0);
  PetscCall(PetscPrintf(comm, "%6" PetscInt_FMT " t %10.4f  kinetic %.12e  internal %.12e  potential %.12e  total %.15e  |P| %.3e", o->step, (double)o->t, (double)en->kinetic, (double)en->internal, (double)en->potential, (double)en->total, (double)pmax));
  if (sim->twin) PetscCall(PetscPrintf(comm, "  twin %.3e", (double)o->twin_separation));
  PetscCall(PetscPrintf(comm, "\n"));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddPrint(SpamSim sim)
{
  SpamMonitorOps ops = {PrintObserve, NULL, NULL, NULL};

  PetscFunctionBegin;
  if (sim->monitor_every <= 0) PetscFunctionReturn(0);
  PetscCall(SpamSimMonitorAdd(sim, "print", &ops, NULL));
  PetscFunctionReturn(0);
}
