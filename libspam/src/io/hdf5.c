/* HDF5 particle output with an XDMF sidecar. (placeholder: filled in below) */
#include <spam/impl/simimpl.h>

PetscErrorCode SpamOutputOpen(SpamSim sim)
{
  PetscFunctionBegin;
  (void)sim;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputWrite(SpamSim sim)
{
  PetscFunctionBegin;
  (void)sim;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputClose(SpamSim sim, PetscBool success)
{
  PetscFunctionBegin;
  (void)sim;
  (void)success;
  PetscFunctionReturn(0);
}
