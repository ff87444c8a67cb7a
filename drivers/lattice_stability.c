static const char help[] = "lattice_stability: shear stability of square and triangular lattices of smoothed particles\n"
                           "(seed section 6.1): for each lattice, weight function and range h, the energy change under\n"
                           "simple shear along and between the bonds, and the smallest omega^2 of the phonons of the\n"
                           "isomorphic crystal with pair potential phi = w.\n"
                           "  lattice_stability [-h_min 1] [-h_max 3] [-h_step 0.05] [-strain 0.01] [-nk 32]\n"
                           "                    [-lattices square,triangular] [-kernels lucy,cusp,monaghan] [-summary FILE]\n";

#include <spamanalysis.h>
#include <petsctime.h>
#include <stdio.h>

#define MAXLIST 8

typedef struct {
  char                 lattice[32], kernel[32];
  PetscReal            h;
  SpamLatticeStability st;
} Row;

static PetscErrorCode WriteSummary(const char file[], const Row *rows, PetscInt nrows, PetscReal hmin, PetscReal hmax, PetscReal hstep, PetscReal strain, PetscInt nk, PetscLogDouble wall)
{
  char        part[PETSC_MAX_PATH_LEN + 8];
  FILE       *fp;
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCall(PetscSNPrintf(part, sizeof(part), "%s.part", file));
  PetscCall(PetscFOpen(PETSC_COMM_WORLD, part, "w", &fp));
  PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "{\n  \"driver\": \"lattice_stability\",\n  \"seed_section\": \"6.1\",\n"));
  PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "  \"options\": {\"h_min\": %.17g, \"h_max\": %.17g, \"h_step\": %.17g, \"strain\": %.17g, \"nk\": %" PetscInt_FMT "},\n", (double)hmin, (double)hmax, (double)hstep, (double)strain, nk));
  PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "  \"wall_seconds\": %.6f,\n  \"rows\": [\n", (double)wall));
  for (PetscInt r = 0; r < nrows; r++) {
    const SpamLatticeStability *s = &rows[r].st;

    PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp,
                           "    {\"lattice\": \"%s\", \"kernel\": \"%s\", \"h\": %.17g, \"neighbours\": %" PetscInt_FMT ", \"e0\": %.17g, \"pressure\": %.17g, "
                           "\"theta\": [%.17g, %.17g], \"strain\": %.17g, \"de\": [%.17g, %.17g], \"modulus\": [%.17g, %.17g], \"modulus_scale\": %.17g, "
                           "\"shear\": \"%s\", \"nk\": %" PetscInt_FMT ", \"omega2_min\": %.17g, \"kmin\": [%.17g, %.17g], \"omega2_scale\": %.17g, \"dispersion\": \"%s\"}%s\n",
                           rows[r].lattice, rows[r].kernel, (double)rows[r].h, s->neighbours, (double)s->e0, (double)s->pressure, (double)s->theta[0], (double)s->theta[1], (double)s->strain, (double)s->de[0], (double)s->de[1], (double)s->modulus[0],
                           (double)s->modulus[1], (double)s->modulus_scale, SpamStabilityVerdicts[s->shear], s->nk, (double)s->omega2_min, (double)s->kmin[0], (double)s->kmin[1], (double)s->omega2_scale, SpamStabilityVerdicts[s->dispersion], r + 1 < nrows ? "," : ""));
  }
  PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "  ]\n}\n"));
  PetscCall(PetscFClose(PETSC_COMM_WORLD, fp));
  if (rank == 0) PetscCheck(rename(part, file) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "Cannot rename %s to -summary %s", part, file);
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscReal      hmin = 1.0, hmax = 3.0, hstep = 0.05, strain = 0.01;
  PetscInt       nk = 32, nlat = MAXLIST, nker = MAXLIST, nh, nrows = 0;
  char          *lattices[MAXLIST], *kernels[MAXLIST], summary[PETSC_MAX_PATH_LEN] = "";
  PetscBool      haslat, hasker, hassum;
  PetscLogDouble t0, t1;
  Row           *rows;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(PetscTime(&t0));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "Lattice shear stability (seed section 6.1)", NULL);
  PetscCall(PetscOptionsReal("-h_min", "smallest range h of the weight function", NULL, hmin, &hmin, NULL));
  PetscCall(PetscOptionsReal("-h_max", "largest range h", NULL, hmax, &hmax, NULL));
  PetscCall(PetscOptionsReal("-h_step", "step in h", NULL, hstep, &hstep, NULL));
  PetscCall(PetscOptionsReal("-strain", "simple shear strain gamma for the energy change", NULL, strain, &strain, NULL));
  PetscCall(PetscOptionsInt("-nk", "Brillouin-zone grid points a side", NULL, nk, &nk, NULL));
  PetscCall(PetscOptionsStringArray("-lattices", "lattices: square, triangular", NULL, lattices, &nlat, &haslat));
  PetscCall(PetscOptionsStringArray("-kernels", "weight functions: lucy, cusp, monaghan", NULL, kernels, &nker, &hasker));
  PetscCall(PetscOptionsString("-summary", "JSON summary file", NULL, summary, summary, sizeof(summary), &hassum));
  PetscOptionsEnd();
  if (!haslat) {
    nlat = 2;
    PetscCall(PetscStrallocpy("square", &lattices[0]));
    PetscCall(PetscStrallocpy("triangular", &lattices[1]));
  }
  if (!hasker) {
    nker = 3;
    PetscCall(PetscStrallocpy("lucy", &kernels[0]));
    PetscCall(PetscStrallocpy("cusp", &kernels[1]));
    PetscCall(PetscStrallocpy("monaghan", &kernels[2]));
  }
  PetscCheck(hmin > 0.0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-h_min must be positive, got %g", (double)hmin);
  PetscCheck(hmax >= hmin, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-h_max %g must not be below -h_min %g", (double)hmax, (double)hmin);
  PetscCheck(hstep > 0.0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-h_step must be positive, got %g", (double)hstep);
  nh = (PetscInt)PetscFloorReal((hmax - hmin) / hstep + 1e-9) + 1;
  PetscCall(PetscMalloc1(nlat * nker * nh, &rows));

  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "Lattice shear stability, unit density: simple shear gamma = %g along bonds (theta = 0) and between them (45 deg square, 30 deg triangular);\n", (double)strain));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "dE = E(gamma) - E(0) per particle, stable if dE > 0 for both; omega2_min over a %" PetscInt_FMT "x%" PetscInt_FMT " Brillouin-zone grid of D(k) with phi = w.\n", nk, nk));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%-10s %-8s %5s %4s %12s %12s %12s %8s %12s %7s %8s\n", "lattice", "kernel", "h", "nbrs", "E0", "dE(0)", "dE(diag)", "shear", "omega2_min", "|kmin|", "phonons"));
  for (PetscInt l = 0; l < nlat; l++)
    for (PetscInt k = 0; k < nker; k++)
      for (PetscInt i = 0; i < nh; i++) {
        Row                  *row = &rows[nrows++];
        SpamLatticeStability *s   = &row->st;

        /* h on the decimal grid, so that h = 2.0 is exactly 2 and a lattice vector there is exactly at the edge */
        row->h = PetscFloorReal((hmin + i * hstep) * 1e10 + 0.5) / 1e10;
        PetscCall(PetscStrncpy(row->lattice, lattices[l], sizeof(row->lattice)));
        PetscCall(PetscStrncpy(row->kernel, kernels[k], sizeof(row->kernel)));
        PetscCall(SpamLatticeStabilityCompute(row->kernel, row->lattice, row->h, strain, nk, s));
        PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%-10s %-8s %5.2f %4" PetscInt_FMT " %12.5e %12.4e %12.4e %8s %12.4e %7.3f %8s\n", row->lattice, row->kernel, (double)row->h, s->neighbours, (double)s->e0, (double)s->de[0], (double)s->de[1], SpamStabilityVerdicts[s->shear],
                              (double)s->omega2_min, (double)PetscSqrtReal(s->kmin[0] * s->kmin[0] + s->kmin[1] * s->kmin[1]), SpamStabilityVerdicts[s->dispersion]));
      }
  PetscCall(PetscTime(&t1));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%" PetscInt_FMT " cases in %.3f s\n", nrows, (double)(t1 - t0)));
  if (hassum && summary[0]) PetscCall(WriteSummary(summary, rows, nrows, hmin, hmax, hstep, strain, nk, t1 - t0));
  for (PetscInt l = 0; l < nlat; l++) PetscCall(PetscFree(lattices[l]));
  for (PetscInt k = 0; k < nker; k++) PetscCall(PetscFree(kernels[k]));
  PetscCall(PetscFree(rows));
  PetscCall(PetscFinalize());
  return 0;
}
