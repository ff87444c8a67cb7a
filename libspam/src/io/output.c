/* Particle output: -spam_output FILE.h5 (HDF5 frames with an XDMF sidecar, hdf5.c) and -spam_output_xyz FILE.xyz
   (extended XYZ, xyz.c), written at the same frames; SpamSimWrite() writes one frame of either. Each frame's
   particle data is computed once here (wrapped positions, images, energies) for both writers. Every file is
   written under FILE.part and renamed when complete, so no half-written output remains under a final name. */
#include <spam/impl/simimpl.h>
#include "output.h"
#include <errno.h>
#include <sys/stat.h>
#include <stdio.h>
#include <string.h>

/* Rank 0's errno (0: none), known to all ranks so that an I/O failure on rank 0 fails collectively. */
PetscErrorCode SpamOutputShareErrno(MPI_Comm comm, int *err)
{
  PetscFunctionBegin;
  PetscCallMPI(MPI_Bcast(err, 1, MPI_INT, 0, comm));
  PetscFunctionReturn(0);
}

/* Whether rank 0 can create part (the temporary name of file); fails collectively naming what asked for it,
   since a library's own failure report would not. */
PetscErrorCode SpamOutputProbe(MPI_Comm comm, const char origin[], const char file[], const char part[])
{
  PetscMPIInt rank;
  int         err = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    struct stat st;
    FILE       *fp = NULL;
    if (!stat(file, &st) && S_ISDIR(st.st_mode)) err = EISDIR; /* nor is a directory removed below */
    else if (!(fp = fopen(part, "w"))) err = errno ? errno : EIO;
    else {
      fclose(fp);
      remove(part);
      remove(file); /* an earlier run's output of the same name goes now: a failed or killed run leaves none that looks like its own */
    }
  }
  PetscCall(SpamOutputShareErrno(comm, &err));
  PetscCheck(!err, comm, PETSC_ERR_FILE_OPEN, "Cannot write the particle output %s %s (temporary file %s): %s", origin, file, part, strerror(err));
  PetscFunctionReturn(0);
}

static PetscErrorCode FrameCreate(SpamSim sim, SpamOutputFrame *f)
{
  PetscInt         n = sim->particles.nown, dim = sim->model.dim, bs = sim->particles.nstate;
  const PetscReal *u;
  const PetscInt  *id;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(f, sizeof(*f)));
  f->n   = n;
  f->dim = dim;
  PetscCall(TSGetStepNumber(sim->ts, &f->step));
  PetscCall(TSGetTime(sim->ts, &f->time));
  PetscCall(SpamSimGetEnergies(sim, &f->en)); /* collective */
  PetscCall(VecGetArrayRead(sim->X, &u));
  PetscCall(SpamPipelineObserveDensity(sim, u)); /* collective */
  PetscCall(SpamPipelineObservePrivate(sim, u)); /* collective */
  PetscCall(SpamSimGetParticleIds(sim, &id));
  /* one extra entry so that no array is NULL on a rank without particles */
  PetscCall(PetscCalloc5(3 * n + 1, &f->x, dim * n + 1, &f->xu, 3 * n + 1, &f->v, n + 1, &f->e, n + 1, &f->rho));
  PetscCall(PetscCalloc4(n + 1, &f->id, n + 1, &f->type, n + 1, &f->group, dim * n + 1, &f->image));
  PetscCall(PetscCalloc2(n + 1, &f->prho, n + 1, &f->pkT));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *up = &u[p * bs];
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal xu = up[SPAM_X(dim) + d], x = xu, k = 0.0;
      /* from the state itself, not the rebuild's offset: particles may have crossed the boundary since */
      if (sim->particles.periodic[d]) {
        k = PetscFloorReal((xu - sim->particles.box_lo[d]) / sim->particles.L[d]);
        x = xu - k * sim->particles.L[d];
        /* x just below lo may round up to hi: the same point as lo, one image further */
        if (x >= sim->particles.box_hi[d]) {
          x = sim->particles.box_lo[d];
          k += 1.0;
        } else if (x < sim->particles.box_lo[d]) x = sim->particles.box_lo[d];
      }
      f->x[3 * p + d]       = x;
      f->xu[dim * p + d]    = xu;
      f->image[dim * p + d] = (int)k;
      f->v[3 * p + d]       = up[SPAM_V(dim) + d];
    }
    f->e[p]     = up[SPAM_E(dim)];
    f->rho[p]   = sim->obs.rho[p];
    f->prho[p]  = sim->obs.prho[p];
    f->pkT[p]   = sim->obs.pkT[p];
    f->id[p]    = (PetscInt64)id[p];
    f->type[p]  = (int)sim->stage.ptype[p];
    f->group[p] = (int)sim->stage.pgroup[p];
  }
  PetscCall(VecRestoreArrayRead(sim->X, &u));
  PetscFunctionReturn(0);
}

static PetscErrorCode FrameDestroy(SpamOutputFrame *f)
{
  PetscFunctionBegin;
  PetscCall(PetscFree5(f->x, f->xu, f->v, f->e, f->rho));
  PetscCall(PetscFree4(f->id, f->type, f->group, f->image));
  PetscCall(PetscFree2(f->prho, f->pkT));
  PetscFunctionReturn(0);
}

/* Closes what is open; the first error is returned after both files were dealt with (a failed one is removed). */
static PetscErrorCode OutputClose(SpamSim sim, SpamOutput *out, PetscBool success)
{
  PetscErrorCode ierr = 0, ierr2 = 0;

  PetscFunctionBegin;
  if (out->h5) ierr = SpamOutputH5Close(sim, &out->h5, success);
  if (out->xyz) ierr2 = SpamOutputXYZClose(sim, &out->xyz, (PetscBool)(success && !ierr));
  PetscCall(ierr);
  PetscCall(ierr2);
  PetscFunctionReturn(0);
}

/* origin and file name the HDF5 output in an error: the HDF5 library's own message names neither */
static PetscErrorCode OutputWrite(SpamSim sim, SpamOutput *out, const char origin[], const char file[])
{
  SpamOutputFrame f;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_Output, 0, 0, 0, 0));
  PetscCall(FrameCreate(sim, &f));
  if (out->h5 && SpamOutputH5WriteFrame(sim, out->h5, &f)) {
    (void)FrameDestroy(&f);
    SETERRQ(PetscObjectComm((PetscObject)sim), PETSC_ERR_FILE_WRITE, "Cannot write a frame of the particle output %s %s (a full disk, a quota?): the run stops and the file is removed", origin, file);
  }
  if (out->xyz) PetscCall(SpamOutputXYZWriteFrame(sim, out->xyz, &f));
  PetscCall(FrameDestroy(&f));
  PetscCall(PetscLogEventEnd(SPAM_Output, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputOpen(SpamSim sim)
{
  SpamOutput    *out;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  /* the format is the option's, not the name's: an HDF5 file named .xyz would be taken for the other format */
  PetscCheck(!sim->output_file[0] || !SpamOutputIsXYZName(sim->output_file), PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONG, "-spam_output %s writes HDF5 (FILE.h5); extended XYZ is -spam_output_xyz %s", sim->output_file, sim->output_file);
  PetscCall(PetscNew(&out));
  if (sim->output_file[0]) {
    ierr = SpamOutputH5Open(sim, sim->output_file, "-spam_output", &out->h5);
    if (ierr) PetscCall(PetscFree(out));
    PetscCall(ierr);
  }
  if (sim->output_xyz_file[0]) {
    ierr = SpamOutputXYZOpen(sim, sim->output_xyz_file, "-spam_output_xyz", &out->xyz);
    if (ierr) {
      (void)OutputClose(sim, out, PETSC_FALSE);
      PetscCall(PetscFree(out));
    }
    PetscCall(ierr);
  }
  sim->output = out;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputWrite(SpamSim sim)
{
  PetscFunctionBegin;
  PetscCall(OutputWrite(sim, (SpamOutput *)sim->output, "-spam_output", sim->output_file));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputClose(SpamSim sim, PetscBool success)
{
  SpamOutput    *out = (SpamOutput *)sim->output;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  if (!out) PetscFunctionReturn(0);
  sim->output = NULL; /* whatever fails below, the run's output is over */
  ierr        = OutputClose(sim, out, success);
  PetscCall(PetscFree(out));
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

/* Writes the present state as a one-frame particle file: extended XYZ when FILE ends in .xyz or .extxyz,
   otherwise HDF5 (the layout of -spam_output) with its XDMF sidecar; each appears under its final name only
   once complete. Collective. */
PetscErrorCode SpamOutputWriteFile(SpamSim sim, const char file[])
{
  SpamOutput     out = {NULL, NULL};
  PetscErrorCode ierr;

  PetscFunctionBegin;
  if (SpamOutputIsXYZName(file)) PetscCall(SpamOutputXYZOpen(sim, file, "SpamSimWrite()", &out.xyz));
  else PetscCall(SpamOutputH5Open(sim, file, "SpamSimWrite()", &out.h5));
  ierr = OutputWrite(sim, &out, "SpamSimWrite()", file);
  if (ierr) (void)OutputClose(sim, &out, PETSC_FALSE); /* no half-written file stays behind */
  PetscCall(ierr);
  PetscCall(OutputClose(sim, &out, PETSC_TRUE));
  PetscFunctionReturn(0);
}

/* -spam_output or -spam_output_xyz is open: the output monitor writes frames. */
PetscBool SpamOutputIsOpen(SpamSim sim)
{
  return sim->output ? PETSC_TRUE : PETSC_FALSE;
}
