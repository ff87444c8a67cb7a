/* With eta = eta_V = kappa = 0 the gradient pass and the tensor rates reduce to the inviscid equations:
   periodic36 run 100 steps both ways (-spam_transport_always forces the transport path) must agree to
   -tol relative. The same holds with walls (the heatflow geometry without transport coefficients). */
#include <spam.h>

static const char help[] = "Transport passes reduce to the inviscid spine.\n";

static PetscErrorCode Run(PetscBool transport, PetscInt steps, PetscReal **state, PetscInt *nv)
{
  SpamSim          sim;
  const PetscReal *u;
  const PetscInt  *id;
  PetscInt         n, stride, dim;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsSetValue(NULL, "-spam_transport_always", transport ? "1" : "0"));
  PetscCall(SpamSimCreate(PETSC_COMM_SELF, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimStep(sim, steps));
  PetscCall(SpamSimGetLocalSize(sim, &n));
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCall(SpamSimGetParticleIds(sim, &id));
  PetscCall(SpamSimGetStateArray(sim, &u, &stride));
  *nv = n * (2 * dim + 1);
  PetscCall(PetscMalloc1(*nv, state));
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = 0; k < 2 * dim + 1; k++) (*state)[id[p] * (2 * dim + 1) + k] = u[p * stride + k];
  PetscCall(SpamSimRestoreStateArray(sim, &u));
  PetscCall(SpamSimDestroy(&sim));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscReal *a, *b, tol = 1e-12, diff = 0.0, scale = 0.0;
  PetscInt   na, nb, steps = 100;

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-tol", &tol, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(Run(PETSC_FALSE, steps, &a, &na));
  PetscCall(Run(PETSC_TRUE, steps, &b, &nb));
  PetscCheck(na == nb, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Different particle counts");
  for (PetscInt k = 0; k < na; k++) {
    diff  = PetscMax(diff, PetscAbsReal(a[k] - b[k]));
    scale = PetscMax(scale, PetscAbsReal(a[k]));
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "transport path with zero coefficients vs inviscid path after %" PetscInt_FMT " steps: max difference %.3e (relative %.3e)\n", steps, (double)diff, (double)(diff / scale)));
  PetscCheck(diff <= tol * scale, PETSC_COMM_SELF, PETSC_ERR_PLIB, "The transport path differs from the inviscid one by %.3e relative", (double)(diff / scale));
  PetscCall(PetscFree(a));
  PetscCall(PetscFree(b));
  PetscCall(PetscFinalize());
  return 0;
}
