/* Extended-XYZ particle output (-spam_output_xyz FILE.xyz, or SpamSimWrite() to a .xyz/.extxyz name), readable by
   OVITO, ASE and VMD: one frame per output frame, the particles gathered to rank 0 in id order. Each frame is
     N
     Lattice="Lx 0 0 0 Ly 0 0 0 Lz" Origin="lox loy loz" pbc="T T F" Properties=species:S:1:pos:R:3:velo:R:3:
       id:I:1:type:I:1:wall_group:I:1:internal_energy:R:1:density:R:1 Time=t step=s energy_kinetic=...
       energy_internal=... energy_potential=... energy_total=... (on one line)
     one line per particle: species (fluid, atom, wall or a -spam_types name), the wrapped position (the HDF5 output's position),
     velocity, id, type (0, 1, 2, ... in the order of -spam_types), wall group, e and density, reals with 17 significant digits
   The box is padded to 3D: a dimension beyond dim gets origin 0, length 1 and pbc F (the particles sit at 0).
   Rank 0 writes FILE.part and renames it to FILE when the run finishes; a failed run leaves neither. */
#include "output.h"
#include <errno.h>
#include <stdio.h>
#include <string.h>

struct _SpamOutputXYZ {
  FILE *fp; /* rank 0 only */
  char  file[PETSC_MAX_PATH_LEN], part[PETSC_MAX_PATH_LEN + 8];
  char  origin[64];
};

/* The fields of a gathered record, in this order. */
enum {
  R_ID,
  R_TYPE,
  R_GROUP,
  R_X,
  R_V = R_X + 3,
  R_E = R_V + 3,
  R_RHO,
  R_N
};

PetscBool SpamOutputIsXYZName(const char name[])
{
  size_t len = strlen(name);

  return (PetscBool)((len > 4 && !strcmp(name + len - 4, ".xyz")) || (len > 7 && !strcmp(name + len - 7, ".extxyz")));
}

/* A file name for extended XYZ; origin names the option in the error. */
PetscErrorCode SpamOutputXYZCheckName(MPI_Comm comm, const char origin[], const char name[])
{
  PetscFunctionBegin;
  PetscCheck(SpamOutputIsXYZName(name), comm, PETSC_ERR_ARG_WRONG, "%s %s: the extended-XYZ file's name must end in .xyz or .extxyz", origin, name);
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputXYZOpen(SpamSim sim, const char file[], const char origin[], SpamOutputXYZ *outp)
{
  MPI_Comm      comm = PetscObjectComm((PetscObject)sim);
  SpamOutputXYZ out;
  PetscMPIInt   rank;
  int           err = 0;

  PetscFunctionBegin;
  PetscCall(SpamOutputXYZCheckName(comm, origin, file));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscNew(&out));
  PetscCall(PetscStrncpy(out->origin, origin, sizeof(out->origin)));
  PetscCall(PetscStrncpy(out->file, file, sizeof(out->file)));
  PetscCall(PetscSNPrintf(out->part, sizeof(out->part), "%s.part", file));
  if (rank == 0 && !(out->fp = fopen(out->part, "w"))) err = errno ? errno : EIO;
  PetscCall(SpamOutputShareErrno(comm, &err));
  if (err) {
    char part[sizeof(out->part)];

    PetscCall(PetscStrncpy(part, out->part, sizeof(part)));
    PetscCall(PetscFree(out));
    SETERRQ(comm, PETSC_ERR_FILE_OPEN, "Cannot write the particle output %s %s (temporary file %s): %s", origin, file, part, strerror(err));
  }
  *outp = out;
  PetscFunctionReturn(0);
}

static void WriteFrame(FILE *fp, SpamSim sim, const SpamOutputFrame *f, PetscInt N, const PetscReal *rec, const PetscInt *perm, const char options[])
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  PetscInt       dim       = model->dim;

  fprintf(fp, "%" PetscInt_FMT "\nLattice=\"", N);
  for (PetscInt d = 0; d < 3; d++)
    for (PetscInt c = 0; c < 3; c++) fprintf(fp, "%s%.17g", d || c ? " " : "", c != d ? 0.0 : (double)(d < dim ? particles->L[d] : 1.0));
  fprintf(fp, "\" Origin=\"");
  for (PetscInt d = 0; d < 3; d++) fprintf(fp, "%s%.17g", d ? " " : "", (double)(d < dim ? particles->box_lo[d] : 0.0));
  fprintf(fp, "\" pbc=\"%s %s %s\"", particles->periodic[0] ? "T" : "F", dim > 1 && particles->periodic[1] ? "T" : "F", dim > 2 && particles->periodic[2] ? "T" : "F");
  fprintf(fp, " Properties=species:S:1:pos:R:3:velo:R:3:id:I:1:type:I:1:wall_group:I:1:internal_energy:R:1:density:R:1");
  fprintf(fp, " Time=%.17g step=%" PetscInt_FMT " energy_kinetic=%.17g energy_internal=%.17g energy_potential=%.17g energy_total=%.17g", (double)f->time, f->step, (double)f->en.kinetic, (double)f->en.internal, (double)f->en.potential, (double)f->en.total);
  fprintf(fp, " spam_options=\"%s\"\n", options); /* the run's options, for a run continued from this frame */
  for (PetscInt q = 0; q < N; q++) {
    const PetscReal *r    = &rec[perm[q] * R_N];
    int              type = (int)r[R_TYPE];

    fprintf(fp, "%s", type >= 0 && type < model->rules.ntypes ? model->rules.name[type] : "other"); /* the names of -spam_types */
    for (PetscInt c = 0; c < 3; c++) fprintf(fp, " %.17g", (double)r[R_X + c]);
    for (PetscInt c = 0; c < 3; c++) fprintf(fp, " %.17g", (double)r[R_V + c]);
    fprintf(fp, " %.0f %d %.0f %.17g %.17g\n", (double)r[R_ID], type, (double)r[R_GROUP], (double)r[R_E], (double)r[R_RHO]);
  }
}

PetscErrorCode SpamOutputXYZWriteFrame(SpamSim sim, SpamOutputXYZ out, const SpamOutputFrame *f)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscReal  *rec, *all;
  PetscInt    n = f->n, N, *ids, *perm;
  PetscMPIInt rank;
  int         err = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscMalloc1(n * R_N + 1, &rec));
  for (PetscInt p = 0; p < n; p++) {
    PetscReal *r = &rec[p * R_N];
    r[R_ID]      = (PetscReal)f->id[p]; /* exact below 2^53 */
    r[R_TYPE]    = (PetscReal)f->type[p];
    r[R_GROUP]   = (PetscReal)f->group[p];
    for (PetscInt c = 0; c < 3; c++) {
      r[R_X + c] = f->x[3 * p + c];
      r[R_V + c] = f->v[3 * p + c];
    }
    r[R_E]   = f->e[p];
    r[R_RHO] = f->rho[p];
  }
  PetscCall(SpamGatherToZero(sim, R_N, n, rec, &N, &all));
  PetscCall(PetscFree(rec));
  if (rank == 0) {
    /* in id order, so that line k of every frame is the same particle */
    PetscCall(PetscMalloc2(N + 1, &ids, N + 1, &perm));
    for (PetscInt q = 0; q < N; q++) {
      ids[q]  = (PetscInt)all[q * R_N + R_ID];
      perm[q] = q;
    }
    PetscCall(PetscSortIntWithPermutation(N, ids, perm));
    {
      char *options;
      PetscCall(PetscOptionsGetAll(((PetscObject)sim)->options, &options));
      for (char *c = options; *c; c++)
        if (*c == '"' || *c == '\n') *c = '\''; /* one quoted value on one line */
      WriteFrame(out->fp, sim, f, N, all, perm, options);
      PetscCall(PetscFree(options));
    }
    if (fflush(out->fp) || ferror(out->fp)) err = errno ? errno : EIO;
    PetscCall(PetscFree2(ids, perm));
    PetscCall(PetscFree(all));
  }
  PetscCall(SpamOutputShareErrno(comm, &err));
  PetscCheck(!err, comm, PETSC_ERR_FILE_WRITE, "Cannot write the particle output %s %s (temporary file %s): %s", out->origin, out->file, out->part, strerror(err));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamOutputXYZClose(SpamSim sim, SpamOutputXYZ *outp, PetscBool success)
{
  MPI_Comm      comm = PetscObjectComm((PetscObject)sim);
  SpamOutputXYZ out  = *outp;
  PetscMPIInt   rank;
  int           err = 0;
  char          file[sizeof(out->file)], origin[sizeof(out->origin)];

  PetscFunctionBegin;
  *outp = NULL;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    if (fclose(out->fp) && success) err = errno ? errno : EIO;
    if (success && !err && rename(out->part, out->file)) err = errno ? errno : EIO;
    if (!success || err) remove(out->part);
  }
  PetscCall(SpamOutputShareErrno(comm, &err));
  PetscCall(PetscStrncpy(file, out->file, sizeof(file)));
  PetscCall(PetscStrncpy(origin, out->origin, sizeof(origin)));
  PetscCall(PetscFree(out));
  PetscCheck(!err, comm, PETSC_ERR_FILE_WRITE, "Cannot finish the particle output %s %s: %s", origin, file, strerror(err));
  PetscFunctionReturn(0);
}
