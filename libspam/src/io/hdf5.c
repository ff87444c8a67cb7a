/* HDF5 particle output with an XDMF sidecar, for ParaView and h5py.
   FILE.h5 holds one group per frame, /frame_000000, /frame_000001, ..., with attributes time and step and the
   datasets position (N x 3), velocity (N x 3), internal_energy, density, id and type (N each; reals).
   Positions are wrapped into the periodic box and padded to 3 components, as ParaView's XYZ geometry wants.
   The frames go through PETSc's HDF5 viewer (collective MPI-IO), in rank-contiguous order. Both files are
   written under FILE.part names and renamed only when the run finishes, so no half-written output remains
   under the final names. */
#include <spam/impl/simimpl.h>
#include <petscviewerhdf5.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

typedef struct {
  PetscViewer viewer;
  char        h5[PETSC_MAX_PATH_LEN], h5part[PETSC_MAX_PATH_LEN + 8];
  char        xmf[PETSC_MAX_PATH_LEN + 8], xmfpart[PETSC_MAX_PATH_LEN + 16];
  const char *h5base;     /* the final name as the sidecar refers to it, beside the sidecar */
  char        origin[64]; /* what asked for the file, for error messages: -spam_output or SpamSimWrite() */
  PetscInt    nframes, cap;
  PetscInt   *npart; /* per frame, for the sidecar */
  PetscReal  *time;
} SpamOutputH5;

/* Rank 0's errno (0: none), known to all ranks so that an I/O failure on rank 0 fails collectively. */
static PetscErrorCode ShareErrno(MPI_Comm comm, int *err)
{
  PetscFunctionBegin;
  PetscCallMPI(MPI_Bcast(err, 1, MPI_INT, 0, comm));
  PetscFunctionReturn(0);
}

static PetscErrorCode OutputOpen(SpamSim sim, const char file[], const char origin[], SpamOutputH5 **outp)
{
  MPI_Comm      comm = PetscObjectComm((PetscObject)sim);
  SpamOutputH5 *out;
  PetscMPIInt   rank;
  size_t        len;
  int           err = 0;
  char         *slash;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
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
  if (rank == 0) {
    struct stat st;
    FILE       *fp = NULL;
    if ((!stat(out->h5, &st) && S_ISDIR(st.st_mode)) || (!stat(out->xmf, &st) && S_ISDIR(st.st_mode))) err = EISDIR; /* nor is a directory removed below */
    else if (!(fp = fopen(out->h5part, "w"))) err = errno;
    else {
      fclose(fp);
      remove(out->h5part);
      /* an earlier run's output of the same name goes now: a run that fails or is killed leaves none that looks like its own */
      remove(out->h5);
      remove(out->xmf);
    }
  }
  PetscCall(ShareErrno(comm, &err));
  if (err) {
    char part[sizeof(out->h5part)];

    PetscCall(PetscStrncpy(part, out->h5part, sizeof(part)));
    PetscCall(PetscFree(out));
    SETERRQ(comm, PETSC_ERR_FILE_OPEN, "Cannot write the particle output %s %s (temporary file %s): %s", origin, file, part, strerror(err));
  }

  {
    PetscErrorCode ierr = PetscViewerHDF5Open(comm, out->h5part, FILE_MODE_WRITE, &out->viewer);
    if (!ierr) ierr = PetscViewerHDF5SetCollective(out->viewer, PETSC_TRUE);
    if (ierr) { /* nothing half-made stays behind */
      (void)PetscViewerDestroy(&out->viewer);
      if (rank == 0) remove(out->h5part);
      (void)PetscFree(out);
    }
    PetscCall(ierr);
  }
  *outp = out;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputOpen(SpamSim sim)
{
  SpamOutputH5 *out;

  PetscFunctionBegin;
  PetscCall(OutputOpen(sim, sim->output_file, "-spam_output", &out));
  sim->output = out;
  PetscFunctionReturn(0);
}

/* One dataset of the current group from this rank's values: n entries of bs components. */
static PetscErrorCode WriteField(SpamSim sim, PetscViewer viewer, const char name[], PetscInt bs, PetscInt n, const PetscReal a[])
{
  Vec v;

  PetscFunctionBegin;
  PetscCall(VecCreateMPIWithArray(PetscObjectComm((PetscObject)sim), bs, n * bs, PETSC_DECIDE, a, &v));
  PetscCall(PetscObjectSetName((PetscObject)v, name));
  PetscCall(VecView(v, viewer));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(0);
}

static PetscErrorCode OutputWrite(SpamSim sim, SpamOutputH5 *out)
{
  PetscInt         n = sim->nown, dim = sim->dim, bs = sim->nstate, step;
  const PetscReal *u, *rho;
  const PetscInt  *id;
  PetscReal       *x, *v, *e, *fid, *ftype, t;
  char             group[32];

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_Output, 0, 0, 0, 0));
  PetscCall(TSGetStepNumber(sim->ts, &step));
  PetscCall(TSGetTime(sim->ts, &t));
  PetscCall(VecGetArrayRead(sim->X, &u));
  PetscCall(SpamPipelineObserveDensity(sim, u)); /* collective */
  rho = sim->obs.rho;
  PetscCall(SpamSimGetParticleIds(sim, &id));
  /* one extra entry so that no array is NULL on a rank without particles */
  PetscCall(PetscCalloc5(3 * n + 1, &x, 3 * n + 1, &v, n + 1, &e, n + 1, &fid, n + 1, &ftype));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *up = &u[p * bs];
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal xd = up[SPAM_X(dim) + d] + sim->offset[p * dim + d];
      /* the offset is fixed at the last rebuild; particles may have crossed the boundary since */
      if (sim->periodic[d]) {
        xd -= sim->L[d] * PetscFloorReal((xd - sim->box_lo[d]) / sim->L[d]);
        if (xd >= sim->box_hi[d]) xd = sim->box_lo[d]; /* x just below lo rounds up to hi: the same point */
      }
      x[3 * p + d] = xd;
      v[3 * p + d] = up[SPAM_V(dim) + d];
    }
    e[p]     = up[SPAM_E(dim)];
    fid[p]   = (PetscReal)id[p];
    ftype[p] = (PetscReal)sim->ptype[p];
  }
  PetscCall(VecRestoreArrayRead(sim->X, &u));

  PetscCall(PetscSNPrintf(group, sizeof(group), "/frame_%06" PetscInt_FMT, out->nframes));
  PetscCall(PetscViewerHDF5PushGroup(out->viewer, group));
  PetscCall(WriteField(sim, out->viewer, "position", 3, n, x));
  PetscCall(WriteField(sim, out->viewer, "velocity", 3, n, v));
  PetscCall(WriteField(sim, out->viewer, "internal_energy", 1, n, e));
  PetscCall(WriteField(sim, out->viewer, "density", 1, n, rho));
  PetscCall(WriteField(sim, out->viewer, "id", 1, n, fid));
  PetscCall(WriteField(sim, out->viewer, "type", 1, n, ftype));
  PetscCall(PetscViewerHDF5WriteAttribute(out->viewer, group, "time", PETSC_REAL, &t));
  PetscCall(PetscViewerHDF5WriteAttribute(out->viewer, group, "step", PETSC_INT, &step));
  PetscCall(PetscViewerHDF5PopGroup(out->viewer));
  PetscCall(PetscFree5(x, v, e, fid, ftype));

  /* the sidecar, written at close, needs each frame's time and size */
  if (out->nframes == out->cap) {
    out->cap = PetscMax(2 * out->cap, 64);
    PetscCall(PetscRealloc(sizeof(PetscInt) * out->cap, &out->npart));
    PetscCall(PetscRealloc(sizeof(PetscReal) * out->cap, &out->time));
  }
  out->time[out->nframes] = t;
  PetscCall(MPIU_Allreduce(&n, &out->npart[out->nframes], 1, MPIU_INT, MPI_SUM, PetscObjectComm((PetscObject)sim)));
  out->nframes++;
  PetscCall(PetscLogEventEnd(SPAM_Output, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputWrite(SpamSim sim)
{
  PetscFunctionBegin;
  PetscCall(OutputWrite(sim, (SpamOutputH5 *)sim->output));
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

static void XMLDataItem(FILE *fp, const SpamOutputH5 *out, PetscInt frame, const char name[], PetscInt bs)
{
  if (bs > 1) fprintf(fp, "          <DataItem Dimensions=\"%" PetscInt_FMT " %" PetscInt_FMT "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">", out->npart[frame], bs);
  else fprintf(fp, "          <DataItem Dimensions=\"%" PetscInt_FMT "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">", out->npart[frame]);
  XMLText(fp, out->h5base);
  fprintf(fp, ":/frame_%06" PetscInt_FMT "/%s</DataItem>\n", frame, name);
}

/* The XDMF sidecar on rank 0: a temporal collection of point clouds, one per frame. Returns errno or 0. */
static int WriteXDMF(const SpamOutputH5 *out)
{
  static const char *scalars[] = {"internal_energy", "density", "id", "type"};
  FILE              *fp        = fopen(out->xmfpart, "w");
  int                err;

  if (!fp) return errno ? errno : EIO;
  fprintf(fp, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n  <Domain>\n");
  fprintf(fp, "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (PetscInt f = 0; f < out->nframes; f++) {
    fprintf(fp, "      <Grid Name=\"frame_%06" PetscInt_FMT "\" GridType=\"Uniform\">\n", f);
    fprintf(fp, "        <Time Value=\"%.17g\"/>\n", (double)out->time[f]);
    fprintf(fp, "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%" PetscInt_FMT "\" NodesPerElement=\"1\"/>\n", out->npart[f]);
    fprintf(fp, "        <Geometry GeometryType=\"XYZ\">\n");
    XMLDataItem(fp, out, f, "position", 3);
    fprintf(fp, "        </Geometry>\n");
    fprintf(fp, "        <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n");
    XMLDataItem(fp, out, f, "velocity", 3);
    fprintf(fp, "        </Attribute>\n");
    for (size_t k = 0; k < sizeof(scalars) / sizeof(scalars[0]); k++) {
      fprintf(fp, "        <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Node\">\n", scalars[k]);
      XMLDataItem(fp, out, f, scalars[k], 1);
      fprintf(fp, "        </Attribute>\n");
    }
    fprintf(fp, "      </Grid>\n");
  }
  fprintf(fp, "    </Grid>\n  </Domain>\n</Xdmf>\n");
  err = ferror(fp) ? (errno ? errno : EIO) : 0;
  if (fclose(fp) && !err) err = errno ? errno : EIO;
  return err;
}

static PetscErrorCode OutputDestroy(SpamOutputH5 **out)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerDestroy(&(*out)->viewer));
  PetscCall(PetscFree((*out)->npart));
  PetscCall(PetscFree((*out)->time));
  PetscCall(PetscFree(*out));
  PetscFunctionReturn(0);
}

static PetscErrorCode OutputClose(SpamSim sim, SpamOutputH5 *out, PetscBool success)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt rank;
  int         err  = 0;
  const char *what = NULL;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscViewerDestroy(&out->viewer));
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
    PetscCall(ShareErrno(comm, &err));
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

PetscErrorCode SpamOutputClose(SpamSim sim, PetscBool success)
{
  SpamOutputH5 *out = (SpamOutputH5 *)sim->output;

  PetscFunctionBegin;
  if (!out) PetscFunctionReturn(0);
  sim->output = NULL; /* whatever fails below, the run's output is over */
  PetscCall(OutputClose(sim, out, success));
  PetscFunctionReturn(0);
}

/* Writes the present state as a one-frame particle file FILE (HDF5, the layout of -spam_output) with its XDMF
   sidecar; both appear under their final names only once complete. Collective. */
PetscErrorCode SpamOutputWriteFile(SpamSim sim, const char file[])
{
  SpamOutputH5  *out;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  PetscCall(OutputOpen(sim, file, "SpamSimWrite()", &out));
  ierr = OutputWrite(sim, out);
  if (ierr) (void)OutputClose(sim, out, PETSC_FALSE); /* no half-written file stays behind */
  PetscCall(ierr);
  PetscCall(OutputClose(sim, out, PETSC_TRUE));
  PetscFunctionReturn(0);
}
