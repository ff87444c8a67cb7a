static const char help[] = "spam: smoothed-particle applied mechanics and molecular dynamics.\n"
                           "Run a scene: spam -options_file share/scenes/periodic36.opts [-spam_summary out.json] [-help]\n";

#include <spam.h>

int main(int argc, char **argv)
{
  SpamSim   sim;
  PetscBool view = PETSC_FALSE;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-spam_view", &view, NULL));
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  if (view) PetscCall(SpamSimView(sim, PETSC_VIEWER_STDOUT_WORLD));
  PetscCall(SpamSimSolve(sim));
  PetscCall(SpamSimViewFigures(sim, PETSC_VIEWER_STDOUT_WORLD));
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
