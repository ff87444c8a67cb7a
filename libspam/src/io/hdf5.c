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
       private_density     float64 [N]     section 10's rho_i = sum_j m_j w_ij over every pair within h, self
                                           included, for smoothed particles and atoms alike
       private_kT          float64 [N]     section 10's private kT_i = sum_j m_j^2 w_ij |v_j - u_i|^2 / (d rho_i),
                                           u_i = sum_j m_j w_ij v_j / rho_i (doc/equations.md)
       id                  int64   [N]     the particle's id, unique and fixed for the run
       type                int32   [N]     0 smoothed particle, 1 MD atom, 2 wall particle (SpamParticleType), 3, ...
                                           the user-named types of -spam_types (root attribute types: their names)
       wall_group          int32   [N]     a wall particle's wall (1, 2, ...), 0 for the others
     /vertices  int64 [N][1], 0 .. N-1: the XDMF sidecar's Polyvertex connectivity (readers such as meshio need
       one), written with the first frame; a later frame with another N carries its own /frame_K/vertices
   FILE.xmf (FILE without .h5, + .xmf) is an XDMF 3 temporal collection of Polyvertex grids over these
   datasets: geometry position, attributes velocity, internal_energy, density, private_density, private_kT (Float) and id, type, wall_group
   (Int). One rank writes through HDF5's POSIX driver; several write collectively through MPI-IO with collective
   metadata (bench/output_cost.py: couette, 384 particles, 1 rank 0.98 -> 0.86 ms per frame, 2 ranks 17.5 -> 5.5 ms,
   against PETSc's HDF5 viewer, which goes through MPI-IO even on one rank); FILE.h5.part and
   FILE.xmf.part are renamed to their final names only when the run finishes. */
#include <petsc/private/viewerhdf5impl.h> /* PetscCallHDF5; before any other HDF5 header */
#include "output.h"
#include <errno.h>
#include <stdio.h>
#include <sys/stat.h>
#include <string.h>

struct _SpamOutputH5 {
  hid_t       file;       /* the open FILE.h5.part, -1 when closed */
  PetscBool   collective; /* through MPI-IO (several ranks) */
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

/* An attribute of loc: n entries, or a scalar for n < 0 (the layout PETSc's viewer wrote: int32, float64). */
static PetscErrorCode WriteArrayAttribute(hid_t file, const char name[], hid_t filetype, hid_t memtype, PetscInt n, const void *a)
{
  hid_t   space, attr;
  hsize_t dims;

  PetscFunctionBegin;
  if (n >= 0) {
    PetscCall(PetscHDF5IntCast(n, &dims));
    PetscCallHDF5Return(space, H5Screate_simple, (1, &dims, NULL));
  } else PetscCallHDF5Return(space, H5Screate, (H5S_SCALAR));
  PetscCallHDF5Return(attr, H5Acreate2, (file, name, filetype, space, H5P_DEFAULT, H5P_DEFAULT));
  PetscCallHDF5(H5Awrite, (attr, memtype, a));
  PetscCallHDF5(H5Aclose, (attr));
  PetscCallHDF5(H5Sclose, (space));
  PetscFunctionReturn(0);
}

/* A string attribute: NUL-terminated ASCII of its length + 1, as PETSc's viewer wrote it. */
static PetscErrorCode WriteStringAttribute(hid_t loc, const char name[], const char value[])
{
  hid_t  type, space, attr;
  size_t len;

  PetscFunctionBegin;
  PetscCall(PetscStrlen(value, &len));
  PetscCallHDF5Return(type, H5Tcopy, (H5T_C_S1));
  PetscCallHDF5(H5Tset_size, (type, len + 1));
  PetscCallHDF5Return(space, H5Screate, (H5S_SCALAR));
  PetscCallHDF5Return(attr, H5Acreate2, (loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT));
  PetscCallHDF5(H5Awrite, (attr, type, value));
  PetscCallHDF5(H5Aclose, (attr));
  PetscCallHDF5(H5Sclose, (space));
  PetscCallHDF5(H5Tclose, (type));
  PetscFunctionReturn(0);
}

static PetscErrorCode WriteIntAttribute(hid_t loc, const char name[], PetscInt v)
{
  int i = (int)v;

  PetscFunctionBegin;
  PetscCall(WriteArrayAttribute(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT, -1, &i));
  PetscFunctionReturn(0);
}

static PetscErrorCode WriteRealAttribute(hid_t loc, const char name[], PetscReal v)
{
  double x = (double)v;

  PetscFunctionBegin;
  PetscCall(WriteArrayAttribute(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, -1, &x));
  PetscFunctionReturn(0);
}

/* The run's description, on the root group. */
static PetscErrorCode WriteMetadata(SpamSim sim, hid_t file)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamScene     *scene     = SpamSimScene(sim);
  PetscInt       dim = model->dim, version = 2;
  int            periodic[SPAM_MAX_DIM];
  char           str[64], *all;
  const char    *particle_model = model->default_type == SPAM_TYPE_ATOM ? "md" : "spam";

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(str, sizeof(str), "%d.%d", SPAM_VERSION_MAJOR, SPAM_VERSION_MINOR));
  PetscCall(WriteStringAttribute(file, "spam_version", str));
  PetscCall(WriteStringAttribute(file, "format", "spam-particles"));
  PetscCall(WriteIntAttribute(file, "format_version", version));
  PetscCall(WriteIntAttribute(file, "dim", dim));
  for (PetscInt d = 0; d < dim; d++) periodic[d] = particles->periodic[d] ? 1 : 0;
  PetscCall(WriteArrayAttribute(file, "box_lo", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dim, particles->box_lo));
  PetscCall(WriteArrayAttribute(file, "box_hi", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dim, particles->box_hi));
  PetscCall(WriteArrayAttribute(file, "box_length", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dim, particles->L));
  PetscCall(WriteArrayAttribute(file, "periodic", H5T_STD_I32LE, H5T_NATIVE_INT, dim, periodic));
  PetscCall(WriteRealAttribute(file, "h", model->h));
  PetscCall(WriteRealAttribute(file, "mass", model->mass));
  PetscCall(WriteStringAttribute(file, "kernel", model->kernel_type));
  PetscCall(WriteStringAttribute(file, "eos", model->eos_type));
  PetscCall(WriteStringAttribute(file, "model", particle_model));
  PetscCall(WriteStringAttribute(file, "potential", model->potential_type));
  PetscCall(WriteStringAttribute(file, "scene", scene->type));
  if (model->rules.ntypes > SPAM_NTYPES) { /* the names of the type numbers, with user-named types (-spam_types) */
    char list[SPAM_MAX_TYPES * (SPAM_TYPE_NAMES + 2)];
    PetscCall(SpamRuleTableTypeList(&model->rules, list, sizeof(list)));
    PetscCall(WriteStringAttribute(file, "types", list));
  }
  PetscCall(WriteStringAttribute(file, "name", SpamSimRunName(sim)));
  PetscCall(PetscOptionsGetAll(((PetscObject)sim)->options, &all));
  PetscCall(WriteStringAttribute(file, "options", all));
  PetscCall(PetscFree(all));
  PetscFunctionReturn(0);
}

/* The file, created (truncated) collectively: one rank through the POSIX driver, several through MPI-IO with
   collective metadata reads and writes (fewer, larger metadata operations than independent ones). */
static PetscErrorCode FileCreate(MPI_Comm comm, const char name[], hid_t *file, PetscBool *collective)
{
  PetscMPIInt size;
  hid_t       fapl;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  *collective = (PetscBool)(size > 1);
  PetscCallHDF5Return(fapl, H5Pcreate, (H5P_FILE_ACCESS));
#if defined(H5_HAVE_PARALLEL)
  if (size > 1) {
    PetscCallHDF5(H5Pset_fapl_mpio, (fapl, comm, MPI_INFO_NULL));
    PetscCallHDF5(H5Pset_all_coll_metadata_ops, (fapl, 1));
    PetscCallHDF5(H5Pset_coll_metadata_write, (fapl, 1));
  } else PetscCallHDF5(H5Pset_fapl_sec2, (fapl));
#else
  PetscCheck(size == 1, comm, PETSC_ERR_SUP, "HDF5 without MPI-IO writes particle files from one rank only");
  PetscCallHDF5(H5Pset_fapl_sec2, (fapl));
#endif
  PetscCallHDF5Return(*file, H5Fcreate, (name, H5F_ACC_TRUNC, H5P_DEFAULT, fapl));
  PetscCallHDF5(H5Pclose, (fapl));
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
  out->file = -1;
  ierr      = FileCreate(comm, out->h5part, &out->file, &out->collective);
  if (ierr) { /* nothing half-made stays behind */
    PetscMPIInt rank;
    (void)MPI_Comm_rank(comm, &rank);
    if (!rank) remove(out->h5part);
    (void)PetscFree(out);
  }
  PetscCall(ierr);
  PetscCall(WriteMetadata(sim, out->file));
  out->nvertices = -1;
  *outp          = out;
  PetscFunctionReturn(0);
}

/* One dataset of group loc from every rank's n rows of bs entries, rows rstart.. of N; a table [N][bs] when
   table, else [N]. Collective. */
static PetscErrorCode WriteDataset(PetscBool collective, hid_t loc, const char name[], hid_t filetype, hid_t memtype, PetscInt N, PetscInt rstart, PetscInt n, PetscInt bs, PetscBool table, const void *a)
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
  if (collective) PetscCallHDF5(H5Pset_dxpl_mpio, (dxpl, H5FD_MPIO_COLLECTIVE)); /* MPI-IO's (not on the POSIX driver) */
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
  file = out->file;
  PetscCallHDF5Return(grp, H5Gcreate2, (file, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  PetscCall(WriteDataset(out->collective, grp, "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 3, PETSC_TRUE, f->x));
  PetscCall(WriteDataset(out->collective, grp, "image", H5T_STD_I32LE, H5T_NATIVE_INT, N, r0, n, dim, PETSC_TRUE, f->image));
  PetscCall(WriteDataset(out->collective, grp, "position_unwrapped", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, dim, PETSC_TRUE, f->xu));
  PetscCall(WriteDataset(out->collective, grp, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 3, PETSC_TRUE, f->v));
  PetscCall(WriteDataset(out->collective, grp, "internal_energy", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 1, PETSC_FALSE, f->e));
  PetscCall(WriteDataset(out->collective, grp, "density", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 1, PETSC_FALSE, f->rho));
  PetscCall(WriteDataset(out->collective, grp, "private_density", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 1, PETSC_FALSE, f->prho));
  PetscCall(WriteDataset(out->collective, grp, "private_kT", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, N, r0, n, 1, PETSC_FALSE, f->pkT));
  PetscCall(WriteDataset(out->collective, grp, "id", H5T_STD_I64LE, H5T_NATIVE_INT64, N, r0, n, 1, PETSC_FALSE, f->id));
  PetscCall(WriteDataset(out->collective, grp, "type", H5T_STD_I32LE, H5T_NATIVE_INT, N, r0, n, 1, PETSC_FALSE, f->type));
  PetscCall(WriteDataset(out->collective, grp, "wall_group", H5T_STD_I32LE, H5T_NATIVE_INT, N, r0, n, 1, PETSC_FALSE, f->group));
  if (N != out->nvertices) { /* the sidecar's connectivity: the rows in order */
    PetscInt64 *vert;

    PetscCall(PetscMalloc1(n + 1, &vert));
    for (PetscInt p = 0; p < n; p++) vert[p] = r0 + p;
    PetscCall(WriteDataset(out->collective, out->nvertices < 0 ? file : grp, "vertices", H5T_STD_I64LE, H5T_NATIVE_INT64, N, r0, n, 1, PETSC_TRUE, vert));
    PetscCall(PetscFree(vert));
  }
  PetscCall(WriteRealAttribute(grp, "time", f->time));
  PetscCall(WriteIntAttribute(grp, "step", f->step));
  PetscCall(WriteRealAttribute(grp, "energy_kinetic", f->en.kinetic));
  PetscCall(WriteRealAttribute(grp, "energy_internal", f->en.internal));
  PetscCall(WriteRealAttribute(grp, "energy_potential", f->en.potential));
  PetscCall(WriteRealAttribute(grp, "energy_total", f->en.total));
  PetscCallHDF5(H5Gclose, (grp));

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
  } scalars[] = {{"internal_energy", "Float", 8}, {"density", "Float", 8}, {"private_density", "Float", 8}, {"private_kT", "Float", 8}, {"id", "Int", 8}, {"type", "Int", 4}, {"wall_group", "Int", 4}};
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

static PetscErrorCode FileClose(hid_t *file)
{
  PetscFunctionBegin;
  if (*file >= 0) PetscCallHDF5(H5Fclose, (*file));
  *file = -1;
  PetscFunctionReturn(0);
}

static PetscErrorCode OutputDestroy(SpamOutputH5 *out)
{
  PetscFunctionBegin;
  PetscCall(FileClose(&(*out)->file));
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
  { /* collective: every rank's part is written; a failed close (a full disk) means the file is not whole: removed below */
    int closed = FileClose(&out->file) ? 0 : 1, all;
    out->file  = -1;
    PetscCall(MPIU_Allreduce(&closed, &all, 1, MPI_INT, MPI_MIN, comm));
    if (!all) success = PETSC_FALSE;
  }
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
