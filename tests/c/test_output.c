/* HDF5 and extended-XYZ particle output through the public API: a short periodic 36-particle run writes three
   frames (steps 0, 10, 20) with -spam_output and -spam_output_xyz; the root metadata (version, dim, box,
   periodicity, h, scene, options), frame 2's attributes and dtypes are read back, and its positions must lie in
   the 6 x 6 box with z = 0. A hot run written by SpamSimWrite() is compared with the simulation's own state:
   ids, types, unwrapped positions bit for bit, wrapped positions in [lo, hi) with unwrapped = wrapped +
   image * L to rounding (some images nonzero), densities and energies. The channel scene's walls carry type 2
   and their wall group. Only the final files may remain, no .part; a run stepped by hand keeps its output when
   destroyed, and a run whose step fails leaves no output at all. Runs on any number of ranks. */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include <spam.h>
#include <petscviewerhdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] = "Test of -spam_output and -spam_output_xyz (HDF5 + XDMF and extended-XYZ particle output).\n";

static PetscErrorCode CheckExists(MPI_Comm comm, const char path[], PetscBool want)
{
  PetscBool has;

  PetscFunctionBegin;
  PetscCall(PetscTestFile(path, 'r', &has));
  PetscCheck(has == want, comm, PETSC_ERR_PLIB, "%s %s after the run", path, want ? "is missing" : "must not exist");
  PetscFunctionReturn(0);
}

/* A whole dataset of a file opened by this rank alone, checked for its class, size and shape (cols 0: [rows]). */
static PetscErrorCode ReadDataset(MPI_Comm comm, hid_t file, const char path[], H5T_class_t cls, size_t size, hid_t memtype, PetscInt rows, PetscInt cols, void *buf)
{
  hid_t   dset, type, space;
  hsize_t dims[2] = {0, 0};
  int     ndims;

  PetscFunctionBegin;
  dset = H5Dopen2(file, path, H5P_DEFAULT);
  PetscCheck(dset >= 0, comm, PETSC_ERR_PLIB, "Dataset %s is missing", path);
  type = H5Dget_type(dset);
  PetscCheck(H5Tget_class(type) == cls && H5Tget_size(type) == size, comm, PETSC_ERR_PLIB, "Dataset %s has type class %d and size %d, expected %d and %d", path, (int)H5Tget_class(type), (int)H5Tget_size(type), (int)cls, (int)size);
  space = H5Dget_space(dset);
  ndims = H5Sget_simple_extent_dims(space, dims, NULL);
  PetscCheck(ndims == (cols ? 2 : 1) && dims[0] == (hsize_t)rows && (!cols || dims[1] == (hsize_t)cols), comm, PETSC_ERR_PLIB, "Dataset %s has %d dimensions (%d x %d), expected %" PetscInt_FMT " x %" PetscInt_FMT, path, ndims, (int)dims[0], (int)dims[1], rows, cols);
  PetscCheck(H5Dread(dset, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0, comm, PETSC_ERR_PLIB, "Cannot read %s", path);
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(dset);
  PetscFunctionReturn(0);
}

/* A root attribute of n numbers. */
static PetscErrorCode ReadAttribute(MPI_Comm comm, hid_t file, const char name[], hid_t memtype, PetscInt n, void *buf)
{
  hid_t attr, space;

  PetscFunctionBegin;
  attr = H5Aopen(file, name, H5P_DEFAULT);
  PetscCheck(attr >= 0, comm, PETSC_ERR_PLIB, "Root attribute %s is missing", name);
  space = H5Aget_space(attr);
  PetscCheck(H5Sget_simple_extent_npoints(space) == (hssize_t)n, comm, PETSC_ERR_PLIB, "Root attribute %s has %d entries, expected %" PetscInt_FMT, name, (int)H5Sget_simple_extent_npoints(space), n);
  PetscCheck(H5Aread(attr, memtype, buf) >= 0, comm, PETSC_ERR_PLIB, "Cannot read the root attribute %s", name);
  H5Sclose(space);
  H5Aclose(attr);
  PetscFunctionReturn(0);
}

/* The run's description on the root group of the 6 x 6 periodic lattice with h = 1.5. */
static PetscErrorCode CheckMetadata(MPI_Comm comm, const char h5[])
{
  PetscViewer viewer;
  hid_t       file;
  PetscInt    dim;
  int         periodic[2];
  double      lo[2], hi[2], L[2];
  PetscReal   h;
  char       *scene, *version, *options, want[16];

  PetscFunctionBegin;
  PetscCall(PetscViewerHDF5Open(comm, h5, FILE_MODE_READ, &viewer));
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", "dim", PETSC_INT, NULL, &dim));
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", "h", PETSC_REAL, NULL, &h));
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", "scene", PETSC_STRING, NULL, &scene));
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", "spam_version", PETSC_STRING, NULL, &version));
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/", "options", PETSC_STRING, NULL, &options));
  PetscCall(PetscViewerHDF5GetFileId(viewer, &file));
  PetscCall(ReadAttribute(comm, file, "box_lo", H5T_NATIVE_DOUBLE, 2, lo));
  PetscCall(ReadAttribute(comm, file, "box_hi", H5T_NATIVE_DOUBLE, 2, hi));
  PetscCall(ReadAttribute(comm, file, "box_length", H5T_NATIVE_DOUBLE, 2, L));
  PetscCall(ReadAttribute(comm, file, "periodic", H5T_NATIVE_INT, 2, periodic));
  PetscCall(PetscViewerDestroy(&viewer));
  PetscCheck(dim == 2 && h == 1.5, comm, PETSC_ERR_PLIB, "Root attributes dim %" PetscInt_FMT " and h %g, expected 2 and 1.5", dim, (double)h);
  PetscCheck(lo[0] == 0.0 && lo[1] == 0.0 && hi[0] == 6.0 && hi[1] == 6.0 && L[0] == 6.0 && L[1] == 6.0, comm, PETSC_ERR_PLIB, "Root attributes box_lo (%g, %g), box_hi (%g, %g), box_length (%g, %g), expected [0, 6) x [0, 6)", lo[0], lo[1], hi[0], hi[1], L[0], L[1]);
  PetscCheck(periodic[0] == 1 && periodic[1] == 1, comm, PETSC_ERR_PLIB, "Root attribute periodic (%d, %d), expected (1, 1)", periodic[0], periodic[1]);
  PetscCheck(!strcmp(scene, "lattice"), comm, PETSC_ERR_PLIB, "Root attribute scene %s, expected lattice", scene);
  PetscCall(PetscSNPrintf(want, sizeof(want), "%d.%d", SPAM_VERSION_MAJOR, SPAM_VERSION_MINOR));
  PetscCheck(!strcmp(version, want), comm, PETSC_ERR_PLIB, "Root attribute spam_version %s, expected %s", version, want);
  PetscCheck(strstr(options, "-spam_h 1.5") && strstr(options, "-spam_output_every 10"), comm, PETSC_ERR_PLIB, "Root attribute options lacks the run's options: %s", options);
  PetscCall(PetscFree(scene));
  PetscCall(PetscFree(version));
  PetscCall(PetscFree(options));
  PetscFunctionReturn(0);
}

/* The file written by SpamSimWrite() against the simulation's own state: this rank's particles are rows r0.. */
static PetscErrorCode CheckAgainstState(SpamSim sim, const char h5[], PetscBool want_images)
{
  MPI_Comm         comm = PetscObjectComm((PetscObject)sim);
  PetscInt         dim, n, N, stride, r0 = 0, bad = 0, images = 0, loc[2], glob[2];
  const PetscReal *u, *rho;
  const PetscInt  *ids, *types;
  PetscReal        lo[3], hi[3], L[3];
  int              per[3];
  hid_t            file;
  double          *x, *xu, *v, *e, *dens, et;
  long long       *id;
  int             *type, *image, *group;
  SpamEnergies     en;
  PetscMPIInt      nr;

  PetscFunctionBegin;
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCall(SpamSimGetLocalSize(sim, &n));
  PetscCall(SpamSimGetGlobalSize(sim, &N));
  PetscCallMPI(MPI_Exscan(&n, &r0, 1, MPIU_INT, MPI_SUM, comm));
  PetscCallMPI(MPI_Comm_rank(comm, &nr));
  if (nr == 0) r0 = 0;
  PetscCall(SpamSimGetEnergies(sim, &en));
  PetscCall(SpamSimGetDensity(sim, &rho));
  PetscCall(SpamSimGetParticleIds(sim, &ids));
  PetscCall(SpamSimGetParticleTypes(sim, &types));
  PetscCall(PetscMalloc5(3 * N, &x, dim * N, &xu, 3 * N, &v, N, &e, N, &dens));
  PetscCall(PetscMalloc4(N, &id, N, &type, dim * N, &image, N, &group));
  file = H5Fopen(h5, H5F_ACC_RDONLY, H5P_DEFAULT);
  PetscCheck(file >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot open %s", h5);
  PetscCall(ReadAttribute(comm, file, "box_lo", H5T_NATIVE_DOUBLE, dim, lo));
  PetscCall(ReadAttribute(comm, file, "box_hi", H5T_NATIVE_DOUBLE, dim, hi));
  PetscCall(ReadAttribute(comm, file, "box_length", H5T_NATIVE_DOUBLE, dim, L));
  PetscCall(ReadAttribute(comm, file, "periodic", H5T_NATIVE_INT, dim, per));
  PetscCall(ReadDataset(comm, file, "/frame_000000/position", H5T_FLOAT, 8, H5T_NATIVE_DOUBLE, N, 3, x));
  PetscCall(ReadDataset(comm, file, "/frame_000000/position_unwrapped", H5T_FLOAT, 8, H5T_NATIVE_DOUBLE, N, dim, xu));
  PetscCall(ReadDataset(comm, file, "/frame_000000/velocity", H5T_FLOAT, 8, H5T_NATIVE_DOUBLE, N, 3, v));
  PetscCall(ReadDataset(comm, file, "/frame_000000/internal_energy", H5T_FLOAT, 8, H5T_NATIVE_DOUBLE, N, 0, e));
  PetscCall(ReadDataset(comm, file, "/frame_000000/density", H5T_FLOAT, 8, H5T_NATIVE_DOUBLE, N, 0, dens));
  PetscCall(ReadDataset(comm, file, "/frame_000000/id", H5T_INTEGER, 8, H5T_NATIVE_LLONG, N, 0, id));
  PetscCall(ReadDataset(comm, file, "/frame_000000/type", H5T_INTEGER, 4, H5T_NATIVE_INT, N, 0, type));
  PetscCall(ReadDataset(comm, file, "/frame_000000/wall_group", H5T_INTEGER, 4, H5T_NATIVE_INT, N, 0, group));
  PetscCall(ReadDataset(comm, file, "/frame_000000/image", H5T_INTEGER, 4, H5T_NATIVE_INT, N, dim, image));
  {
    hid_t grp = H5Gopen2(file, "/frame_000000", H5P_DEFAULT), attr = H5Aopen(grp, "energy_total", H5P_DEFAULT);
    PetscCheck(attr >= 0 && H5Aread(attr, H5T_NATIVE_DOUBLE, &et) >= 0, comm, PETSC_ERR_PLIB, "/frame_000000 has no attribute energy_total");
    H5Aclose(attr);
    H5Gclose(grp);
  }
  H5Fclose(file);
  PetscCheck(et == en.total, comm, PETSC_ERR_PLIB, "Attribute energy_total %.17g, the simulation's %.17g", et, (double)en.total);

  PetscCall(SpamSimGetStateArray(sim, &u, &stride));
  for (PetscInt p = 0; p < n; p++) {
    PetscInt r = r0 + p;
    if (id[r] != ids[p] || type[r] != types[p] || e[r] != u[p * stride + 2 * dim] || dens[r] != rho[p]) bad++;
    if ((type[r] == 2) != (group[r] > 0)) bad++; /* walls and only walls belong to a wall group */
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal xs = u[p * stride + d], w = x[3 * r + d], k = image[dim * r + d];
      if (xu[dim * r + d] != xs || v[3 * r + d] != u[p * stride + dim + d]) bad++; /* bit for bit */
      if (PetscAbsReal(w + k * L[d] - xs) > 8 * PETSC_MACHINE_EPSILON * (PetscAbsReal(xs) + L[d])) bad++;
      if (per[d] && !(w >= lo[d] && w < hi[d])) bad++;
      if (!per[d] && (k != 0 || w != xs)) bad++;
      if (k != 0) images++;
    }
    for (PetscInt d = dim; d < 3; d++)
      if (x[3 * r + d] != 0.0 || v[3 * r + d] != 0.0) bad++;
  }
  PetscCall(SpamSimRestoreStateArray(sim, &u));
  loc[0] = bad;
  loc[1] = images;
  PetscCall(MPIU_Allreduce(loc, glob, 2, MPIU_INT, MPI_SUM, comm));
  PetscCheck(glob[0] == 0, comm, PETSC_ERR_PLIB, "%s: %" PetscInt_FMT " entries differ from the simulation's state or break wrapped + image * L = unwrapped", h5, glob[0]);
  PetscCheck(!want_images || glob[1] > 0, comm, PETSC_ERR_PLIB, "%s: no particle has left the box, so the images go untested", h5);
  PetscCall(PetscFree5(x, xu, v, e, dens));
  PetscCall(PetscFree4(id, type, image, group));
  PetscFunctionReturn(0);
}

/* An extended-XYZ file of nframes frames of N particles whose first comment line holds header. */
static PetscErrorCode CheckXYZ(MPI_Comm comm, const char path[], PetscInt nframes, PetscInt N, const char header[])
{
  PetscMPIInt rank;
  PetscInt    res[3] = {0, -1, 0}; /* lines, the first frame's count, the header found */
  char        line[4096];

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) { /* read by rank 0, judged by all: a failure must not leave the others waiting */
    FILE *fp = fopen(path, "r");
    while (fp && fgets(line, sizeof(line), fp)) {
      if (res[0] == 0) res[1] = atoi(line);
      if (res[0] == 1) res[2] = strstr(line, header) ? 1 : 0;
      res[0]++;
    }
    if (fp) fclose(fp);
  }
  PetscCallMPI(MPI_Bcast(res, 3, MPIU_INT, 0, comm));
  PetscCheck(res[1] == N && res[0] == nframes * (N + 2), comm, PETSC_ERR_PLIB, "%s: %" PetscInt_FMT " particles and %" PetscInt_FMT " lines, expected %" PetscInt_FMT " frames of %" PetscInt_FMT, path, res[1], res[0], nframes, N);
  PetscCheck(res[2], comm, PETSC_ERR_PLIB, "%s: the first comment line lacks %s", path, header);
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
  char             dir[PETSC_MAX_PATH_LEN] = "/tmp/spam_test_output_XXXXXX", h5[PETSC_MAX_PATH_LEN + 16], xyz[PETSC_MAX_PATH_LEN + 16], path[PETSC_MAX_PATH_LEN + 32], opts[3 * PETSC_MAX_PATH_LEN];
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
  PetscCall(PetscSNPrintf(xyz, sizeof(xyz), "%s/run.xyz", dir));
  PetscCall(PetscSNPrintf(opts, sizeof(opts), "-spam_scene lattice -spam_lattice_n 6,6 -spam_h 1.5 -spam_e0 0.0277777777777777776 -ts_max_steps 20 -spam_output %s -spam_output_xyz %s -spam_output_every 10", h5, xyz));
  PetscCall(PetscOptionsInsertString(NULL, opts));
  PetscCall(RunSim(comm, 0));

  PetscCall(CheckExists(comm, h5, PETSC_TRUE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s.part", h5));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/run.xmf", dir));
  PetscCall(CheckExists(comm, path, PETSC_TRUE));
  PetscCall(CheckExists(comm, xyz, PETSC_TRUE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s.part", xyz));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));
  PetscCall(CheckXYZ(comm, xyz, 3, 36, "Lattice=\"6 0 0 0 6 0 0 0 1\" Origin=\"0 0 0\" pbc=\"T T F\" Properties=species:S:1:pos:R:3:velo:R:3:id:I:1:type:I:1"));
  PetscCall(CheckMetadata(comm, h5));

  PetscCall(PetscViewerHDF5Open(comm, h5, FILE_MODE_READ, &viewer));
  PetscCall(PetscViewerHDF5HasGroup(viewer, "/frame_000003", &has));
  PetscCheck(!has, comm, PETSC_ERR_PLIB, "20 steps with -spam_output_every 10 must give 3 frames, found /frame_000003");
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000002", "step", PETSC_INT, NULL, &step));
  PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000002", "time", PETSC_REAL, NULL, &t));
  PetscCheck(step == 20 && PetscAbsReal(t - 1.0) < 1e-12, comm, PETSC_ERR_PLIB, "/frame_000002 has step %" PetscInt_FMT " and time %g, expected 20 and 1", step, (double)t);
  {
    PetscReal ek, ei, ep, et, ei0, et0;
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000002", "energy_kinetic", PETSC_REAL, NULL, &ek));
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000002", "energy_internal", PETSC_REAL, NULL, &ei));
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000002", "energy_potential", PETSC_REAL, NULL, &ep));
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000002", "energy_total", PETSC_REAL, NULL, &et));
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000000", "energy_internal", PETSC_REAL, NULL, &ei0));
    PetscCall(PetscViewerHDF5ReadAttribute(viewer, "/frame_000000", "energy_total", PETSC_REAL, NULL, &et0));
    /* 36 e0 = 1 at the start; the gas exchanges kinetic and internal energy and conserves the total (no atoms:
       no potential energy) */
    PetscCheck(PetscAbsReal(ei0 - 1.0) < 1e-14 && ei != ei0 && ep == 0.0 && PetscAbsReal(ek + ei + ep - et) < 1e-14 && PetscAbsReal(et - et0) < 1e-6, comm, PETSC_ERR_PLIB, "Frame energies: internal %g at the start (expected 1); kinetic %g internal %g potential %g total %g at step 20 (expected the start's total %g)", (double)ei0, (double)ek, (double)ei, (double)ep, (double)et, (double)et0);
  }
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

  /* a hot gas whose particles cross the periodic boundary, written by SpamSimWrite() and compared with its state */
  {
    SpamSim sim;

    PetscCall(PetscOptionsClearValue(NULL, "-spam_output"));
    PetscCall(PetscOptionsClearValue(NULL, "-spam_output_xyz"));
    PetscCall(PetscOptionsSetValue(NULL, "-spam_kinetic_energy", "36"));
    PetscCall(SpamSimCreate(comm, &sim));
    PetscCall(SpamSimSetFromOptions(sim));
    PetscCall(SpamSimStep(sim, 100));
    PetscCall(PetscSNPrintf(path, sizeof(path), "%s/hot.h5", dir));
    PetscCall(SpamSimWrite(sim, path));
    PetscCall(CheckAgainstState(sim, path, PETSC_TRUE));
    PetscCall(PetscSNPrintf(path, sizeof(path), "%s/hot.xyz", dir));
    PetscCall(SpamSimWrite(sim, path));
    PetscCall(CheckXYZ(comm, path, 1, 36, " step=100 energy_kinetic="));
    PetscCall(SpamSimDestroy(&sim));
    PetscCall(PetscOptionsClearValue(NULL, "-spam_kinetic_energy"));

    /* the channel's walls: type 2 and a wall group; x periodic, y not (a database of its own: no output options) */
    {
      PetscOptions own;

      PetscCall(PetscOptionsCreate(&own));
      PetscCall(PetscOptionsInsertFile(comm, own, "share/scenes/heatflow.opts", PETSC_TRUE));
      PetscCall(SpamSimCreate(comm, &sim));
      PetscCall(PetscObjectSetOptions((PetscObject)sim, own));
      PetscCall(SpamSimSetFromOptions(sim));
      PetscCall(SpamSimStep(sim, 2));
      PetscCall(PetscSNPrintf(path, sizeof(path), "%s/walls.h5", dir));
      PetscCall(SpamSimWrite(sim, path));
      PetscCall(CheckAgainstState(sim, path, PETSC_FALSE));
      PetscCall(SpamSimDestroy(&sim));
      PetscCall(PetscOptionsDestroy(&own));
    }
  }

  /* a run stepped by hand keeps its output */
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/stepped.h5", dir));
  PetscCall(PetscOptionsSetValue(NULL, "-spam_output", path));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/stepped.xyz", dir));
  PetscCall(PetscOptionsSetValue(NULL, "-spam_output_xyz", path));
  PetscCall(RunSim(comm, 1));
  PetscCall(CheckExists(comm, path, PETSC_TRUE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/stepped.h5", dir));
  PetscCall(CheckExists(comm, path, PETSC_TRUE));

  /* a run that fails leaves neither the output nor its temporary files */
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/unfinished.xyz", dir));
  PetscCall(PetscOptionsSetValue(NULL, "-spam_output_xyz", path));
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
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/unfinished.xyz", dir));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/unfinished.xyz.part", dir));
  PetscCall(CheckExists(comm, path, PETSC_FALSE));

  /* clean up only when everything passed: a failure leaves the files to look at */
  PetscCallMPI(MPI_Barrier(comm));
  if (rank == 0) {
    const char *files[] = {"run.h5", "run.xmf", "run.xyz", "hot.h5", "hot.xmf", "hot.xyz", "walls.h5", "walls.xmf", "stepped.h5", "stepped.xmf", "stepped.xyz"};
    for (size_t k = 0; k < sizeof(files) / sizeof(files[0]); k++) {
      PetscCall(PetscSNPrintf(path, sizeof(path), "%s/%s", dir, files[k]));
      remove(path);
    }
    remove(dir);
  }
  PetscCall(PetscPrintf(comm, "test_output: 3 frames with metadata, the files against the state (images, walls), no temporary files left: OK\n"));
  PetscCall(PetscFinalize());
  return 0;
}
