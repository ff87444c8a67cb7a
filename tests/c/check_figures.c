/* Runs a scene through the public API and asserts bounds on its figures:
     check_figures -options_file SCENE.opts -check "name<=value,name>=value,..."
   Each bound is stated in the CMake test that runs it. */
#include <spam.h>

static const char help[] = "Run a scene and check its figures against stated bounds.\n";

int main(int argc, char **argv)
{
  SpamSim  sim;
  char     checks[4096] = "", *tok;
  PetscInt nfail = 0, nchecked = 0;

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  PetscCall(PetscOptionsGetString(NULL, NULL, "-check", checks, sizeof(checks), NULL));
  PetscCheck(checks[0], PETSC_COMM_WORLD, PETSC_ERR_USER, "Give the bounds to check with -check \"name<=value,...\"");
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSolve(sim));
  PetscCall(SpamSimViewFigures(sim, PETSC_VIEWER_STDOUT_WORLD));
  for (tok = strtok(checks, ","); tok; tok = strtok(NULL, ",")) {
    char     *op = strstr(tok, "<=");
    PetscBool le = PETSC_TRUE, found, ok;
    PetscReal bound, value;
    if (!op) {
      op = strstr(tok, ">=");
      le = PETSC_FALSE;
    }
    PetscCheck(op, PETSC_COMM_WORLD, PETSC_ERR_USER, "Bound %s is not of the form name<=value or name>=value", tok);
    *op   = 0;
    bound = atof(op + 2);
    PetscCall(SpamSimGetFigure(sim, tok, &value, &found));
    PetscCheck(found, PETSC_COMM_WORLD, PETSC_ERR_USER, "The run has no figure %s", tok);
    ok = le ? (PetscBool)(value <= bound) : (PetscBool)(value >= bound);
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "check %-32s %.6e %s %.6e  %s\n", tok, (double)value, le ? "<=" : ">=", (double)bound, ok ? "ok" : "FAILED"));
    if (!ok) nfail++;
    nchecked++;
  }
  PetscCall(SpamSimDestroy(&sim));
  PetscCheck(!nfail, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%" PetscInt_FMT " of %" PetscInt_FMT " figure bounds failed", nfail, nchecked);
  PetscCall(PetscFinalize());
  return 0;
}
