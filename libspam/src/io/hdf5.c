/* HDF5 particle output with an XDMF sidecar, for ParaView, OVITO, meshio, h5py and restarts.
   Layout of FILE.h5 (format "spam-particles", format_version 2; N particles, D = dim, rows in rank-contiguous
   order, the same row in every dataset of a frame is the same particle):
     /  (root attributes: the run)
       spam_version "MAJOR.MINOR", format "spam-particles", format_version 2 (int32)
       dim (int32); box_lo, box_hi, box_length (float64 [D], box_length = box_hi - box_lo);
       periodic (int32 [D], 1 for a periodic dimension)
       h, mass (float64); kernel, eos, model ("spam" or "md"), potential, scene, name (-spam_name) (strings)
       options (string): the whole options database of the run, PetscOptionsGetAll()'s text
     /frame_000000, /frame_000001, ...  (one group per output frame)
       attributes time (float64), step (int32), energy_kinetic, energy_internal, energy_potential,
         energy_total (float64, over all particles, as SpamSimGetEnergies() gives them)
       position            float64 [N][3]  wrapped into [box_lo, box_hi) along each periodic dimension, the
                                           components beyond D zero (ParaView's XYZ geometry wants 3)
       image               int32   [N][D]  periodic images: position_unwrapped = position + image * box_length,
                                           exactly up to the rounding of that sum; 0 along a dimension that is
                                           not periodic (there position = position_unwrapped)
       position_unwrapped  float64 [N][D]  the state's positions, bit for bit (continuous in time): restart
                                           from these
       velocity            float64 [N][3]  components beyond D zero
       internal_energy     float64 [N]     specific internal energy e
       density             float64 [N]     the density sum at this state
       id                  int64   [N]     the particle's id, unique and fixed for the run
       type                int32   [N]     0 smoothed particle, 1 MD atom, 2 wall particle (SpamParticleType)
       wall_group          int32   [N]     a wall particle's wall (1, 2, ...), 0 for the others
     /vertices  int64 [N][1], 0 .. N-1: the XDMF sidecar's Polyvertex connectivity (readers such as meshio need
       one), written with the first frame; a later frame with another N carries its own /frame_K/vertices
   FILE.xmf (FILE without .h5, + .xmf) is an XDMF 3 temporal collection of Polyvertex grids over these
   datasets: geometry position, attributes velocity, internal_energy, density (Float) and id, type, wall_group
   (Int). Everything is written collectively through PETSc's HDF5 viewer (MPI-IO); FILE.h5.part and
   FILE.xmf.part are renamed to their final names only when the run finishes. */
#include <petsc/private/viewerhdf5impl.h> /* PetscCallHDF5; before any other HDF5 header */
#include "output.h"
#include <errno.h>
#include <stdio.h>
#include <sys/stat.h>
#include <string.h>

struct _SpamOutputH5 {
  PetscViewer viewer;
  char        h5[PETSC_MAX_PATH_LEN], h5part[PETSC_MAX_PATH_LEN + 8];
  char        xmf[PETSC_MAX_PATH_LEN + 8], xmfpart[PETSC_MAX_PATH_LEN + 16];
  const char *h5base;     /* the final name as the sidecar refers to it, beside the sidecar */
  char        origin[64]; /* what asked for the file, for error messages: -spam_output or SpamSimWrite() */
  PetscInt    nframes, cap;
  PetscInt   *npart; /* per frame, for the sidecar */
  PetscReal  *time;
  PetscBool  *ownvertices; /* per frame: the frame has its own vertices (its N is not that of /vertices) */
  PetscInt    nvertices;   /* the rows of /vertices, -1 before the first frame */
};

/* A root attribute of n entries. */
static PetscErrorCode WriteArrayAttribute(PetscViewer viewer, const char name[], hid_t filetype, hid_t memtype, PetscInt n, const void *a)
{
  hid_t   file, space, attr;
  hsize_t dims;

  PetscFunctionBegin;
  PetscCall(PetscHDF5IntCast(n, &dims));
  PetscCall(PetscViewerHDF5GetFileId(viewer, &file));
  PetscCallHDF5Return(space, H5Screate_simple, (1, &dims, NULL));
  PetscCallHDF5Return(attr, H5Acreate2, (file, name, filetype, space, H5P_DEFAULT, H5P_DEFAULT));
  PetscCallHDF5(H5Awrite, (attr, memtype, a));
  PetscCallHDF5(H5Aclose, (attr));
  PetscCallHDF5(H5Sclose, (space));
  PetscFunctionReturn(0);
}

/* The run's description, on the root group. */
static PetscErrorCode WriteMetadata(SpamSim sim, PetscViewer viewer)
{
  PetscInt    dim = sim->dim, version = 2;
  int         periodic[SPAM_MAX_DIM];
  char        str[64], *all;
  const char *model = sim->default_type == SPAM_TYPE_ATOM ? "md" : "spam";

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(str, sizeof(str), "%d.%d", SPAM_VERSION_MAJOR, SPAM_VERSION_MINOR));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "spam_version", PETSC_STRING, str));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "format", PETSC_STRING, "spam-particles"));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "format_version", PETSC_INT, &version));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "dim", PETSC_INT, &dim));
  for (PetscInt d = 0; d < dim; d++) periodic[d] = sim->periodic[d] ? 1 : 0;
  PetscCall(WriteArrayAttribute(viewer, "box_lo", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dim, sim->box_lo));
  PetscCall(WriteArrayAttribute(viewer, "box_hi", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dim, sim->box_hi));
  PetscCall(WriteArrayAttribute(viewer, "box_length", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dim, sim->L));
  PetscCall(WriteArrayAttribute(viewer, "periodic", H5T_STD_I32LE, H5T_NATIVE_INT, dim, periodic));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "h", PETSC_REAL, &sim->h));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "mass", PETSC_REAL, &sim->mass));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "kernel", PETSC_STRING, sim->kernel_type));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "eos", PETSC_STRING, sim->eos_type));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "model", PETSC_STRING, model));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "potential", PETSC_STRING, sim->potential_type));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "scene", PETSC_STRING, sim->scene_type));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "name", PETSC_STRING, sim->run_name));
  PetscCall(PetscOptionsGetAll(((PetscObject)sim)->options, &all));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "options", PETSC_STRING, all));
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputH5Open(SpamSim sim, const char file[], const char origin[], SpamOutputH5 *outp)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sim);
  SpamOutputH5   out;
  size_t         len;
  char          *slash;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  PetscCall(PetscNew(&out));
  PetscCall(PetscStrncpy(out->origin, origin, sizeof(out->origin)));
  PetscCall(PetscStrncpy(out->h5, file, sizeof(out->h5)));
  PetscCall(PetscSNPrintf(out->h5part, sizeof(out->h5part), "%s.part", out->h5));
  PetscCall(PetscStrlen(out->h5, &len));
  PetscCall(PetscStrncpy(out->xmf, out->h5, sizeof(out->xmf)));
  if (len > 3 && !strcmp(out->h5 + len - 3, ".h5")) out->xmf[len - 3] = 0;
  PetscCall(PetscStrlcat(out->xmf, ".xmf", sizeof(out->xmf)));
  PetscCall(PetscSNPrintf(out->xmfpart, sizeof(out->xmfpart), "%s.part", out->xmf));
  slash       = strrchr(out->h5, '/');
  out->h5base = slash ? slash + 1 : out->h5;

  /* HDF5's own failure report is a stack of library internals: probe the path first to name the option */
  ierr = SpamOutputProbe(comm, origin, file, out->h5part);
  if (ierr) PetscCall(PetscFree(out));
  PetscCall(ierr);
  {
    PetscMPIInt rank;
    struct stat st;
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    if (!rank && !(stat(out->xmf, &st) == 0 && S_ISDIR(st.st_mode))) remove(out->xmf); /* an earlier run's sidecar goes too */
  }
  ierr = PetscViewerHDF5Open(comm, out->h5part, FILE_MODE_WRITE, &out->viewer);
  if (!ierr) ierr = PetscViewerHDF5SetCollective(out->viewer, PETSC_TRUE);
  if (ierr) { /* nothing half-made stays behind */
    PetscMPIInt rank;
    (void)PetscViewerDestroy(&out->viewer);
    (void)MPI_Comm_rank(comm, &rank);
    if (!rank) remove(out->h5part);
    (void)PetscFree(out);
  }
  PetscCall(ierr);
  PetscCall(WriteMetadata(sim, out->viewer));
  out->nvertices = -1;
  *outp          = out;
  PetscFunctionReturn(0);
}

/* One dataset of group loc from every rank's n rows of bs entries, rows rstart.. of N; a table [N][bs] when
   table, else [N]. Collective. */
static PetscErrorCode WriteDataset(hid_t loc, const char name[], hid_t filetype, hid_t memtype, PetscInt N, PetscInt rstart, PetscInt n, PetscInt bs, PetscBool table, const void *a)
{
  hsize_t dims[2], start[2], count[2];
  hid_t   filespace, memspace, dset, dxpl;
  int     rank = table ? 2 : 1;

  PetscFunctionBegin;
  PetscCall(PetscHDF5IntCast(N, &dims[0]));
  PetscCall(PetscHDF5IntCast(bs, &dims[1]));
  PetscCall(PetscHDF5IntCast(rstart, &start[0]));
  PetscCall(PetscHDF5IntCast(n, &count[0]));
  start[1] = 0;
  count[1] = dims[1];
  PetscCallHDF5Return(filespace, H5Screate_simple, (rank, dims, NULL));
  PetscCallHDF5Return(memspace, H5Screate_simple, (rank, count, NULL));
  PetscCallHDF5Return(dset, H5Dcreate2, (loc, name, filetype, filespace, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (n > 0) PetscCallHDF5(H5Sselect_hyperslab, (filespace, H5S_SELECT_SET, start, NULL, count, NULL));
  else { /* a rank without particles still takes part in the collective write */ PetscCallHDF5(H5Sselect_none, (filespace));
    PetscCallHDF5(H5Sselect_none, (memspace));
  }
  PetscCallHDF5Return(dxpl, H5Pcreate, (H5P_DATASET_XFER));
#if defined(H5_HAVE_PARALLEL)
  PetscCallHDF5(H5Pset_dxpl_mpio, (dxpl, H5FD_MPIO_COLLECTIVE));
#endif
  PetscCallHDF5(H5Dwrite, (dset, memtype, memspace, filespace, dxpl, a));
  PetscCallHDF5(H5Pclose, (dxpl));
  PetscCallHDF5(H5Dclose, (dset));
  PetscCallHDF5(H5Sclose, (memspace));
  PetscCallHDF5(H5Sclose, (filespace));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputH5WriteFrame(SpamSim sim, SpamOutputH5 out, const SpamOutputFrame *f)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscLayout map;
  PetscInt    N, r0, n = f->n, dim = f->dim;
  hid_t       file, grp;
  char        group[32];

  PetscFunctionBegin;
  /* rank-contiguous rows: this rank's particles from r0 */
  PetscCall(PetscLayoutCreateFromSizes(comm, n, PETSC_DECIDE, 1, &map));
  PetscCall(PetscLayoutGetRange(map, &r0, NULL));
  PetscCall(PetscLayoutGetSize(map, &N));
  PetscCall(PetscLayoutDestroy(&map));

  PetscCall(PetscSNPrintf(group, sizeof(group), "/frame_%06" PetscInt_FMT, out->nframes));
  PetscCall(PetscViewerHDF5GetFileId(out->viewer, &file));
  PetscCallHDF5Return(grp, H5Gcreate2, (file, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  PetscCall(WriteDataset(grp, "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 3, PETSC_TRUE, f->x));
  PetscCall(WriteDataset(grp, "image", H5T_STD_I32LE, H5T_NATIVE_INT, N, r0, n, dim, PETSC_TRUE, f->image));
  PetscCall(WriteDataset(grp, "position_unwrapped", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, dim, PETSC_TRUE, f->xu));
  PetscCall(WriteDataset(grp, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 3, PETSC_TRUE, f->v));
  PetscCall(WriteDataset(grp, "internal_energy", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 1, PETSC_FALSE, f->e));
  PetscCall(WriteDataset(grp, "density", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 1, PETSC_FALSE, f->rho));
  PetscCall(WriteDataset(grp, "id", H5T_STD_I64LE, H5T_NATIVE_INT64, N, r0, n, 1, PETSC_FALSE, f->id));
  PetscCall(WriteDataset(grp, "type", H5T_STD_I32LE, H5T_NATIVE_INT, N, r0, n, 1, PETSC_FALSE, f->type));
  PetscCall(WriteDataset(grp, "wall_group", H5T_STD_I32LE, H5T_NATIVE_INT, N, r0, n, 1, PETSC_FALSE, f->group));
  if (N != out->nvertices) { /* the sidecar's connectivity: the rows in order */
    PetscInt64 *vert;

    PetscCall(PetscMalloc1(n + 1, &vert));
    for (PetscInt p = 0; p < n; p++) vert[p] = r0 + p;
    PetscCall(WriteDataset(out->nvertices < 0 ? file : grp, "vertices", H5T_STD_I64LE, H5T_NATIVE_INT64, N, r0, n, 1, PETSC_TRUE, vert));
    PetscCall(PetscFree(vert));
  }
  PetscCallHDF5(H5Gclose, (grp));
  PetscCall(PetscViewerHDF5WriteAttribute(out->viewer, group, "time", PETSC_REAL, &f->time));
  PetscCall(PetscViewerHDF5WriteAttribute(out->viewer, group, "step", PETSC_INT, &f->step));
  PetscCall(PetscViewerHDF5WriteAttribute(out->viewer, group, "energy_kinetic", PETSC_REAL, &f->en.kinetic));
  PetscCall(PetscViewerHDF5WriteAttribute(out->viewer, group, "energy_internal", PETSC_REAL, &f->en.internal));
  PetscCall(PetscViewerHDF5WriteAttribute(out->viewer, group, "energy_potential", PETSC_REAL, &f->en.potential));
  PetscCall(PetscViewerHDF5WriteAttribute(out->viewer, group, "energy_total", PETSC_REAL, &f->en.total));

  /* the sidecar, written at close, needs each frame's time and size */
  if (out->nframes == out->cap) {
    out->cap = PetscMax(2 * out->cap, 64);
    PetscCall(PetscRealloc(sizeof(PetscInt) * out->cap, &out->npart));
    PetscCall(PetscRealloc(sizeof(PetscReal) * out->cap, &out->time));
    PetscCall(PetscRealloc(sizeof(PetscBool) * out->cap, &out->ownvertices));
  }
  if (out->nvertices < 0) out->nvertices = N;
  out->ownvertices[out->nframes] = (PetscBool)(N != out->nvertices);
  out->time[out->nframes]        = f->time;
  out->npart[out->nframes]       = N;
  out->nframes++;
  PetscFunctionReturn(0);
}

/* The file name as XML attribute or text content. */
static void XMLText(FILE *fp, const char *s)
{
  for (; *s; s++) {
    switch (*s) {
    case '&': fputs("&amp;", fp); break;
    case '<': fputs("&lt;", fp); break;
    case '>': fputs("&gt;", fp); break;
    case '"': fputs("&quot;", fp); break;
    default: fputc(*s, fp);
    }
  }
}

/* A dataset of the frame (frame >= 0) or of the root group (frame < 0); bs > 0 for a table [N][bs]. */
static void XMLDataItem(FILE *fp, const struct _SpamOutputH5 *out, PetscInt frame, const char name[], PetscInt N, PetscInt bs, const char numbertype[], int precision)
{
  fprintf(fp, "          <DataItem Dimensions=\"%" PetscInt_FMT, N);
  if (bs > 0) fprintf(fp, " %" PetscInt_FMT, bs);
  fprintf(fp, "\" NumberType=\"%s\" Precision=\"%d\" Format=\"HDF\">", numbertype, precision);
  XMLText(fp, out->h5base);
  if (frame >= 0) fprintf(fp, ":/frame_%06" PetscInt_FMT "/%s</DataItem>\n", frame, name);
  else fprintf(fp, ":/%s</DataItem>\n", name);
}

/* The XDMF sidecar on rank 0: a temporal collection of point clouds, one per frame. Returns errno or 0. */
static int WriteXDMF(const struct _SpamOutputH5 *out)
{
  static const struct {
    const char *name, *numbertype;
    int         precision;
  } scalars[] = {{"internal_energy", "Float", 8}, {"density", "Float", 8}, {"id", "Int", 8}, {"type", "Int", 4}, {"wall_group", "Int", 4}};
  FILE *fp    = fopen(out->xmfpart, "w");
  int   err;

  if (!fp) return errno ? errno : EIO;
  fprintf(fp, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n  <Domain>\n");
  fprintf(fp, "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (PetscInt f = 0; f < out->nframes; f++) {
    fprintf(fp, "      <Grid Name=\"frame_%06" PetscInt_FMT "\" GridType=\"Uniform\">\n", f);
    fprintf(fp, "        <Time Value=\"%.17g\"/>\n", (double)out->time[f]);
    fprintf(fp, "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%" PetscInt_FMT "\" NodesPerElement=\"1\">\n", out->npart[f]);
    XMLDataItem(fp, out, out->ownvertices[f] ? f : -1, "vertices", out->npart[f], 1, "Int", 8);
    fprintf(fp, "        </Topology>\n");
    fprintf(fp, "        <Geometry GeometryType=\"XYZ\">\n");
    XMLDataItem(fp, out, f, "position", out->npart[f], 3, "Float", 8);
    fprintf(fp, "        </Geometry>\n");
    fprintf(fp, "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n");
    XMLDataItem(fp, out, f, "velocity", out->npart[f], 3, "Float", 8);
    fprintf(fp, "        </Attribute>\n");
    for (size_t k = 0; k < sizeof(scalars) / sizeof(scalars[0]); k++) {
      fprintf(fp, "        <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", scalars[k].name);
      XMLDataItem(fp, out, f, scalars[k].name, out->npart[f], 0, scalars[k].numbertype, scalars[k].precision);
      fprintf(fp, "        </Attribute>\n");
    }
    fprintf(fp, "      </Grid>\n");
  }
  fprintf(fp, "    </Grid>\n  </Domain>\n</Xdmf>\n");
  err = ferror(fp) ? (errno ? errno : EIO) : 0;
  if (fclose(fp) && !err) err = errno ? errno : EIO;
  return err;
}

static PetscErrorCode OutputDestroy(SpamOutputH5 *out)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerDestroy(&(*out)->viewer));
  PetscCall(PetscFree((*out)->npart));
  PetscCall(PetscFree((*out)->time));
  PetscCall(PetscFree((*out)->ownvertices));
  PetscCall(PetscFree(*out));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputH5Close(SpamSim sim, SpamOutputH5 *outp, PetscBool success)
{
  MPI_Comm     comm = PetscObjectComm((PetscObject)sim);
  SpamOutputH5 out  = *outp;
  PetscMPIInt  rank;
  int          err  = 0;
  const char  *what = NULL;

  PetscFunctionBegin;
  *outp = NULL;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (PetscViewerDestroy(&out->viewer)) success = PETSC_FALSE; /* the file is not whole: removed below */
  if (success) {
    /* every rank's part of the file is on disk before rank 0 gives it its final name */
    PetscCallMPI(MPI_Barrier(comm));
    if (rank == 0) {
      if ((err = WriteXDMF(out))) what = out->xmfpart;
      else if (rename(out->h5part, out->h5)) {
        err  = errno;
        what = out->h5;
      } else if (rename(out->xmfpart, out->xmf)) {
        err  = errno;
        what = out->xmf;
      }
    }
    PetscCall(SpamOutputShareErrno(comm, &err));
  }
  if ((!success || err) && rank == 0) {
    remove(out->h5part);
    remove(out->xmfpart);
  }
  if (err) {
    char msg[2 * PETSC_MAX_PATH_LEN + 64], origin[sizeof(out->origin)];

    PetscCall(PetscSNPrintf(msg, sizeof(msg), "%s%s%s", out->h5, what ? " at " : "", what ? what : ""));
    PetscCall(PetscStrncpy(origin, out->origin, sizeof(origin)));
    PetscCall(OutputDestroy(&out));
    SETERRQ(comm, PETSC_ERR_FILE_WRITE, "Cannot finish the particle output %s %s: %s", origin, msg, strerror(err));
  }
  PetscCall(OutputDestroy(&out));
  PetscFunctionReturn(0);
}
