/* The output monitor: a frame at step 0 and every -spam_output_every steps (io/ writes it: HDF5 and/or extended XYZ). */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

static PetscErrorCode OutputObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  SpamMonitoring *monitoring = SpamSimMonitoring(sim);

  PetscFunctionBegin;
  (void)mon;
  if (!SpamOutputIsOpen(sim) || !(o->step == 0 || (monitoring->output_every > 0 && o->step % monitoring->output_every == 0))) PetscFunctionReturn(0);
  PetscCall(SpamOutputWrite(sim));
  monitoring->output_last_step = o->step;
  PetscFunctionReturn(0);
}

/* A frame written outside the monitor (a restart's first state) at step. */
PetscErrorCode SpamMonitorOutputWritten(SpamSim sim, PetscInt step)
{
  SpamMonitoring *monitoring = SpamSimMonitoring(sim);

  PetscFunctionBegin;
  monitoring->output_last_step = step;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddOutput(SpamSim sim)
{
  SpamMonitorOps ops = {OutputObserve, NULL, NULL, NULL, NULL, NULL};

  PetscFunctionBegin;
  if (!SpamOutputIsOpen(sim)) PetscFunctionReturn(0);
  PetscCall(SpamSimMonitorAdd(sim, "output", &ops, NULL));
  PetscFunctionReturn(0);
}
