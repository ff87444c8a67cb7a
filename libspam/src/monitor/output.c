/* The output monitor: a frame at step 0 and every -spam_output_every steps (io/ writes it: HDF5 and/or extended XYZ). */
#include <spam/impl/simimpl.h>

static PetscErrorCode OutputObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  PetscFunctionBegin;
  (void)mon;
  if (!sim->output || !(o->step == 0 || (sim->output_every > 0 && o->step % sim->output_every == 0))) PetscFunctionReturn(0);
  PetscCall(SpamOutputWrite(sim));
  sim->output_last_step = o->step;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddOutput(SpamSim sim)
{
  SpamMonitorOps ops = {OutputObserve, NULL, NULL, NULL, NULL, NULL};

  PetscFunctionBegin;
  if (!sim->output) PetscFunctionReturn(0);
  PetscCall(SpamSimMonitorAdd(sim, "output", &ops, NULL));
  PetscFunctionReturn(0);
}
