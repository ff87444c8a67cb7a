/* Behaviour unchanged across a refactoring (and two runs that must agree: -skip_energy ignores the total energy): the scene given on the command line runs -steps N steps; its state
   (positions, velocities, e of every particle, ordered by id) and its total energy are either written to
   -write FILE (hexadecimal floats, exact) or compared with -compare FILE, to -rtol relative to each field's
   largest magnitude (-rtol 0: bit for bit). Uses the public API only, so the same program records a state on
   one commit and checks it on another. Regenerate the recorded states with tests/c/regression/record.sh. */
#include "state_compare.h"

static const char help[] = "Recorded-state regression test.\n";

int main(int argc, char **argv)
{
  SpamSim   sim;
  PetscInt  steps                     = 100;
  PetscReal rtol                      = 1e-13;
  PetscBool skip_energy               = PETSC_FALSE;
  char      wfile[PETSC_MAX_PATH_LEN] = "", cfile[PETSC_MAX_PATH_LEN] = "";

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-rtol", &rtol, NULL));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-skip_energy", &skip_energy, NULL)); /* the same motion, energies booked differently */
  PetscCall(PetscOptionsGetString(NULL, NULL, "-write", wfile, sizeof(wfile), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-compare", cfile, sizeof(cfile), NULL));
  PetscCheck(wfile[0] || cfile[0], PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "Give -write FILE or -compare FILE");
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimStep(sim, steps));
  if (wfile[0]) PetscCall(StateWrite(sim, steps, wfile));
  if (cfile[0]) PetscCall(StateCompare(sim, steps, cfile, rtol, skip_energy));
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
