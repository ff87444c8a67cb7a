/* HDF5 particle output through the public API: a short periodic 36-particle run writes three frames
   (steps 0, 10, 20); frame 2 is read back with PETSc's HDF5 viewer and its positions must lie in the
   6 x 6 box with z = 0. Only the final FILE.h5 and FILE.xmf may remain, no FILE.h5.part; a run stepped by
   hand keeps its output when destroyed, and a run whose step fails leaves no output at all. Runs on any
   number of ranks. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include <spam.h>
#include <petscviewerhdf5.h>
#include <stdio.h>
#include <stdlib.h>

static const char help[] = "Test of -spam_output (HDF5 + XDMF particle output).\n";

static PetscErrorCode CheckExists(MPI_Comm comm, const char path[], PetscBool want)
{
  PetscBool has;

  PetscFunctionBegin;
  PetscCall(PetscTestFile(path, 'r', &has));
  PetscCheck(has == want, comm, PETSC_ERR_PLIB, "%s %s after the run", path, want ? "is missing" : "must not exist");
  PetscFunctionReturn(0);
}

/* mode 0: solve; 1: step by hand, then destroy; 2: a step that fails (a tolerance no step can meet) */
static PetscErrorCode RunSim(MPI_Comm comm, PetscInt mode)
{
  SpamSim        sim;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  PetscCall(SpamSimCreate(comm, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  if (mode == 0) PetscCall(SpamSimSolve(sim));
  else if (mode == 1) PetscCall(SpamSimStep(sim, 5));
  else {
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = SpamSimStep(sim, 5);
    PetscCall(PetscPopErrorHandler());
    PetscCheck(ierr, comm, PETSC_ERR_PLIB, "The step with an unreachable tolerance and no rejections allowed should have failed");
  }
  PetscCall(SpamSimDestroy(&sim));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  MPI_Comm         comm;
  PetscMPIInt      rank;
  char             dir[PETSC_MAX_PATH_LEN] = "/tmp/spam_test_output_XXXXXX", h5[PETSC_MAX_PATH_LEN + 16], path[PETSC_MAX_PATH_LEN + 32], opts[2 * PETSC_MAX_PATH_LEN];
  PetscViewer      viewer;
  Vec              x;
  PetscInt         N, bs, n, bad = 0, gbad, step;
  PetscReal        t;
  const PetscReal *a;
  PetscBool        has;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  comm = PETSC_COMM_WORLD;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  /* a private directory, so that concurrent runs of this test do not share files */
  if (rank == 0) PetscCheck(mkdtemp(dir), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot create a temporary directory %s", dir);
  PetscCallMPI(MPI_Bcast(dir, sizeof(dir), MPI_CHAR, 0, comm));

  PetscCall(PetscSNPrintf(h5, sizeof(h5), "%s/run.h5", dir));
  PetscCall(PetscSNPrintf(opts, sizeof(opts), "-spam_scene lattice -spam_lattice_n 6,6 -spam_h 1.5 -spam_e0 0.0277777777777777776 -ts_max_steps 20 -spam_output %s -spam_output_every 10", h5));
  PetscCall(PetscOptionsInsertString(NULL, opts));
  PetscCall(RunSim(comm, 0));

  PetscCall(CheckExists(comm, h5, PETSC_TRUE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s.part", h5));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/run.xmf", dir));
  PetscCall(CheckExists(comm, path, PETSC_TRUE));

  PetscCall(PetscViewerHDF5Open(comm, h5, FILE_MODE_READ, &viewer));
  PetscCall(PetscViewerHDF5HasGroup(viewer, "/frame_000003", &has));
  PetscCheck(!has, comm, PETSC_ERR_PLIB, "20 steps with -spam_output_every 10 must give 3 frames, found /frame_000003");
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000002", "step", PETSC_INT, NULL, &step));
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000002", "time", PETSC_REAL, NULL, &t));
  PetscCheck(step == 20 && PetscAbsReal(t - 1.0) < 1e-12, comm, PETSC_ERR_PLIB, "/frame_000002 has step %" PetscInt_FMT " and time %g, expected 20 and 1", step, (double)t);
  PetscCall(PetscViewerHDF5PushGroup(viewer, "/frame_000002"));
  PetscCall(VecCreate(comm, &x));
  PetscCall(VecSetBlockSize(x, 3));
  PetscCall(PetscObjectSetName((PetscObject)x, "position"));
  PetscCall(VecLoad(x, viewer));
  PetscCall(PetscViewerHDF5PopGroup(viewer));
  PetscCall(PetscViewerDestroy(&viewer));

  PetscCall(VecGetSize(x, &N));
  PetscCall(VecGetBlockSize(x, &bs));
  PetscCheck(N == 36 * 3 && bs == 3, comm, PETSC_ERR_PLIB, "/frame_000002/position has %" PetscInt_FMT " entries in blocks of %" PetscInt_FMT ", expected 36 x 3", N, bs);
  PetscCall(VecGetLocalSize(x, &n));
  PetscCall(VecGetArrayRead(x, &a));
  for (PetscInt p = 0; p < n / 3; p++) {
    const PetscReal *r = &a[3 * p];
    if (!(r[0] >= 0.0 && r[0] < 6.0 && r[1] >= 0.0 && r[1] < 6.0 && r[2] == 0.0)) bad++;
  }
  PetscCall(VecRestoreArrayRead(x, &a));
  PetscCall(VecDestroy(&x));
  PetscCall(MPIU_Allreduce(&bad, &gbad, 1, MPIU_INT, MPI_SUM, comm));
  PetscCheck(gbad == 0, comm, PETSC_ERR_PLIB, "%" PetscInt_FMT " positions of /frame_000002 lie outside [0,6) x [0,6) x {0}", gbad);

  /* a run stepped by hand keeps its output */
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/stepped.h5", dir));
  PetscCall(PetscOptionsSetValue(NULL, "-spam_output", path));
  PetscCall(RunSim(comm, 1));
  PetscCall(CheckExists(comm, path, PETSC_TRUE));
  PetscCallMPI(MPI_Barrier(comm));
  if (rank == 0) {
    remove(path);
    PetscCall(PetscSNPrintf(path, sizeof(path), "%s/stepped.xmf", dir));
    remove(path);
  }

  /* a run that fails leaves neither the output nor its temporary files */
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/unfinished.h5", dir));
  PetscCall(PetscOptionsSetValue(NULL, "-spam_output", path));
  PetscCall(PetscOptionsInsertString(NULL, "-ts_rk_type 5dp -ts_adapt_type basic -ts_rtol 1e-14 -ts_atol 1e-14 -ts_max_reject 0 -ts_dt 1"));
  PetscCall(RunSim(comm, 2));
  PetscCall(PetscOptionsInsertString(NULL, "-ts_rk_type 4 -ts_adapt_type none -ts_dt 0.05"));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/unfinished.h5.part", dir));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/unfinished.xmf", dir));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/unfinished.xmf.part", dir));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));

  /* clean up only when everything passed: a failure leaves the files to look at */
  PetscCallMPI(MPI_Barrier(comm));
  if (rank == 0) {
    remove(h5);
    PetscCall(PetscSNPrintf(path, sizeof(path), "%s/run.xmf", dir));
    remove(path);
    remove(dir);
  }
  PetscCall(PetscPrintf(comm, "test_output: 3 frames, 36 particles in the box, no temporary files left: OK\n"));
  PetscCall(PetscFinalize());
  return 0;
}
