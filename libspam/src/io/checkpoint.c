/* Checkpoints (-spam_checkpoint FILE.h5 -spam_checkpoint_every N, SpamSimCheckpoint()) and restarts
   (-spam_restart FILE.h5): the whole state, so that a restarted run continues bit for bit on the ranks that
   wrote it (to rounding on another number of ranks).
   Layout of FILE.h5 (format "spam-checkpoint", format_version 1; R rows = the particles and the records of the
   global slots, in rank-contiguous order, each rank's rows in its swarm's order):
     /  root attributes: format, format_version, spam_version, scene, kernel, eos, potential, model, ts_type,
        ts_adapt (strings), dim, nstate, nranks (int32), nparticles, ncarrier, step, seed (int64), time, dt, h,
        mass (float64), options (string: the writing run's whole options database)
     /state      float64 [R][nstate]  every slot of each record: x, v, e, ledgers, integrator history, tangent
                                      vectors; the global slots (thermostat friction) in the carrier records
     /xref       float64 [R][dim]     positions at the last re-neighbouring (the lists are rebuilt from them)
     /id         int64   [R]          the particle's id (carriers: -1, -2, ...)
     /type       int32   [R], /group int32 [R]
     /rank_count int64   [nranks]     rows per rank
     /sim        float64 [CK_N]       the Verlet skin and its adaptive state, cost counters, the pending rebuild,
                                      the observation count, the integrator's own state (SpamTSCheckpointGet_C)
     /monitors/NAME float64 [n]       each monitor's record (SpamMonitorOps save/load): energy, walls, timestep,
                                      lyapunov
   Rank 0 gathers and writes FILE.h5.part with serial HDF5, then renames it: the previous checkpoint stays until
   the new one is whole. Every rank reads the file itself at a restart (its own rows on as many ranks as wrote
   it, else rank 0 reads them all and the rebuild's migration distributes them). */
#include <petsc/private/viewerhdf5impl.h> /* PetscCallHDF5; before any other HDF5 header */
#include <spam/impl/simimpl.h>
#include <petsc/private/hashmapi.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#define CK_FORMAT  "spam-checkpoint"
#define CK_VERSION 1

enum {
  CK_SKIN = 0,
  CK_SKIN_START,
  CK_SKIN_BOUND,
  CK_SKIN_MAX,
  CK_SKIN_JUMP,
  CK_SKIN_CHANGES,
  CK_SKIN_QUIET,
  CK_SKIN_NHIST,
  CK_SKIN_HIST_STEP,
  CK_SKIN_HIST = CK_SKIN_HIST_STEP + 8,
  CK_RHS       = CK_SKIN_HIST + 8, /* = CK_SKIN + SPAM_SKIN_NREC */
  CK_PAIRS,
  CK_REBUILDS,
  CK_REDOS,
  CK_NEEDS_REBUILD,
  CK_VMAX2,
  CK_WALL,
  CK_OBSERVED, /* observations so far, and the last one's step */
  CK_LAST_OBSERVED,
  CK_TS_N, /* the integrator's own state (SpamTSCheckpointGet_C): how many values */
  CK_TS,
  CK_N = CK_TS + SPAM_TS_CHECKPOINT_MAX
};
typedef char CheckpointSkinRecord[CK_RHS - CK_SKIN == SPAM_SKIN_NREC ? 1 : -1]; /* the lists' record fits its slots */

/* The integrator as the checkpoint names it: the TS type, with the RK tableau (-ts_rk_type) */
static PetscErrorCode IntegratorName(TS ts, char name[], size_t len)
{
  const char *type;
  PetscBool   rk;

  PetscFunctionBegin;
  PetscCall(PetscObjectGetType((PetscObject)ts, &type));
  PetscCall(PetscStrncpy(name, type ? type : "", len));
  PetscCall(PetscObjectTypeCompare((PetscObject)ts, TSRK, &rk));
  if (rk) {
    TSRKType rktype;
    PetscCall(TSRKGetType(ts, &rktype));
    PetscCall(PetscSNPrintf(name, len, "%s -ts_rk_type %s", type, rktype));
  }
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------------ writing (rank 0) */

static PetscErrorCode AttrString(hid_t f, const char name[], const char value[])
{
  hid_t  type, space, attr;
  size_t len = strlen(value);

  PetscFunctionBegin;
  PetscCallHDF5Return(type, H5Tcopy, (H5T_C_S1));
  PetscCallHDF5(H5Tset_size, (type, len + 1));
  PetscCallHDF5Return(space, H5Screate, (H5S_SCALAR));
  PetscCallHDF5Return(attr, H5Acreate2, (f, name, type, space, H5P_DEFAULT, H5P_DEFAULT));
  PetscCallHDF5(H5Awrite, (attr, type, value));
  PetscCallHDF5(H5Aclose, (attr));
  PetscCallHDF5(H5Sclose, (space));
  PetscCallHDF5(H5Tclose, (type));
  PetscFunctionReturn(0);
}

static PetscErrorCode AttrNumber(hid_t f, const char name[], hid_t ftype, hid_t mtype, const void *v)
{
  hid_t space, attr;

  PetscFunctionBegin;
  PetscCallHDF5Return(space, H5Screate, (H5S_SCALAR));
  PetscCallHDF5Return(attr, H5Acreate2, (f, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT));
  PetscCallHDF5(H5Awrite, (attr, mtype, v));
  PetscCallHDF5(H5Aclose, (attr));
  PetscCallHDF5(H5Sclose, (space));
  PetscFunctionReturn(0);
}

/* rows x cols (cols 0: one-dimensional) */
static PetscErrorCode Dataset(hid_t f, const char name[], hid_t ftype, hid_t mtype, hsize_t rows, hsize_t cols, const void *buf)
{
  hid_t   space, d;
  hsize_t dims[2] = {rows, cols};

  PetscFunctionBegin;
  PetscCallHDF5Return(space, H5Screate_simple, (cols ? 2 : 1, dims, NULL));
  PetscCallHDF5Return(d, H5Dcreate2, (f, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (rows) PetscCallHDF5(H5Dwrite, (d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf));
  PetscCallHDF5(H5Dclose, (d));
  PetscCallHDF5(H5Sclose, (space));
  PetscFunctionReturn(0);
}

typedef struct {
  PetscInt         R, nranks, rb; /* rows, ranks, reals per gathered row */
  const PetscReal *rows, *counts, *simstate;
  PetscReal        time, dt;
  PetscInt64       step;
  const char      *options;
} CkData;

static PetscErrorCode WriteFile(SpamSim sim, const char part[], const CkData *c)
{
  hid_t       f;
  PetscInt    dim = sim->model.dim, bs = sim->particles.nstate, R = c->R;
  int         version = CK_VERSION, idim = (int)dim, inst = (int)bs, inr = (int)c->nranks, *itype, *igroup;
  PetscInt64  np = sim->particles.nglobal, nc = sim->particles.ncarrier, seed = sim->scene.seed, *id, *cnt;
  PetscReal  *state, *xref;
  char        str[64], tstype[128];
  const char *model = sim->model.default_type == SPAM_TYPE_ATOM ? "md" : "spam", *adtype;
  TSAdapt     adapt;

  PetscFunctionBegin;
  PetscCall(IntegratorName(sim->ts, tstype, sizeof(tstype)));
  PetscCall(TSGetAdapt(sim->ts, &adapt));
  PetscCall(PetscObjectGetType((PetscObject)adapt, &adtype));
  PetscCall(PetscMalloc6(R * bs + 1, &state, R * dim + 1, &xref, R + 1, &id, R + 1, &itype, R + 1, &igroup, c->nranks, &cnt));
  for (PetscInt r = 0; r < R; r++) {
    const PetscReal *row = &c->rows[r * c->rb];
    PetscCall(PetscArraycpy(&state[r * bs], row, bs));
    PetscCall(PetscArraycpy(&xref[r * dim], row + bs, dim));
    id[r]     = (PetscInt64)row[bs + dim];
    itype[r]  = (int)row[bs + dim + 1];
    igroup[r] = (int)row[bs + dim + 2];
  }
  for (PetscInt r = 0; r < c->nranks; r++) cnt[r] = (PetscInt64)c->counts[r];
  PetscCallHDF5Return(f, H5Fcreate, (part, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  PetscCall(AttrString(f, "format", CK_FORMAT));
  PetscCall(AttrNumber(f, "format_version", H5T_STD_I32LE, H5T_NATIVE_INT, &version));
  PetscCall(PetscSNPrintf(str, sizeof(str), "%d.%d", SPAM_VERSION_MAJOR, SPAM_VERSION_MINOR));
  PetscCall(AttrString(f, "spam_version", str));
  PetscCall(AttrString(f, "scene", sim->scene.type));
  PetscCall(AttrString(f, "kernel", sim->model.kernel_type));
  PetscCall(AttrString(f, "eos", sim->model.eos_type));
  PetscCall(AttrString(f, "potential", sim->model.potential_type));
  PetscCall(AttrString(f, "model", model));
  PetscCall(AttrString(f, "ts_type", tstype));
  {
    char types[SPAM_MAX_TYPES * (SPAM_TYPE_NAMES + 2)];
    PetscCall(SpamRuleTableTypeList(&sim->model.rules, types, sizeof(types)));
    PetscCall(AttrString(f, "types", types));
  }
  PetscCall(AttrString(f, "ts_adapt", adtype ? adtype : ""));
  PetscCall(AttrNumber(f, "dim", H5T_STD_I32LE, H5T_NATIVE_INT, &idim));
  PetscCall(AttrNumber(f, "nstate", H5T_STD_I32LE, H5T_NATIVE_INT, &inst));
  PetscCall(AttrNumber(f, "nranks", H5T_STD_I32LE, H5T_NATIVE_INT, &inr));
  PetscCall(AttrNumber(f, "nparticles", H5T_STD_I64LE, H5T_NATIVE_INT64, &np));
  PetscCall(AttrNumber(f, "ncarrier", H5T_STD_I64LE, H5T_NATIVE_INT64, &nc));
  PetscCall(AttrNumber(f, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &c->step));
  PetscCall(AttrNumber(f, "seed", H5T_STD_I64LE, H5T_NATIVE_INT64, &seed));
  PetscCall(AttrNumber(f, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &c->time));
  PetscCall(AttrNumber(f, "dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &c->dt));
  PetscCall(AttrNumber(f, "h", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &sim->model.h));
  PetscCall(AttrNumber(f, "mass", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &sim->model.mass));
  PetscCall(AttrString(f, "options", c->options));
  PetscCall(Dataset(f, "state", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, (hsize_t)R, (hsize_t)bs, state));
  PetscCall(Dataset(f, "xref", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, (hsize_t)R, (hsize_t)dim, xref));
  PetscCall(Dataset(f, "id", H5T_STD_I64LE, H5T_NATIVE_INT64, (hsize_t)R, 0, id));
  PetscCall(Dataset(f, "type", H5T_STD_I32LE, H5T_NATIVE_INT, (hsize_t)R, 0, itype));
  PetscCall(Dataset(f, "group", H5T_STD_I32LE, H5T_NATIVE_INT, (hsize_t)R, 0, igroup));
  PetscCall(Dataset(f, "rank_count", H5T_STD_I64LE, H5T_NATIVE_INT64, (hsize_t)c->nranks, 0, cnt));
  PetscCall(Dataset(f, "sim", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, CK_N, 0, c->simstate));
  {
    hid_t g;
    PetscCallHDF5Return(g, H5Gcreate2, (f, "monitors", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    for (PetscInt k = 0; k < sim->ckpt_nblob; k++) PetscCall(Dataset(g, sim->ckpt_blob_name[k], H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, (hsize_t)sim->ckpt_blob_n[k], 0, sim->ckpt_blob[k]));
    PetscCallHDF5(H5Gclose, (g));
  }
  PetscCallHDF5(H5Fclose, (f));
  PetscCall(PetscFree6(state, xref, id, itype, igroup, cnt));
  PetscFunctionReturn(0);
}

/* Whether rank 0 can create FILE.part; unlike the particle output, an earlier checkpoint of the name is kept
   (the run may be restarting from it). Collective. */
PetscErrorCode SpamCheckpointProbe(SpamSim sim, const char file[])
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt rank;
  int         err = 0;
  char        part[PETSC_MAX_PATH_LEN + 8];

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(part, sizeof(part), "%s.part", file));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) {
    FILE *fp = fopen(part, "w");
    if (!fp) err = errno ? errno : EIO;
    else {
      fclose(fp);
      remove(part);
    }
  }
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(!err, comm, PETSC_ERR_FILE_OPEN, "Cannot write the checkpoint -spam_checkpoint %s (temporary file %s): %s", file, part, strerror(err));
  PetscFunctionReturn(0);
}

/* The whole state into FILE (FILE.part renamed when complete). Collective. */
PetscErrorCode SpamCheckpointWrite(SpamSim sim, const char file[])
{
  MPI_Comm         comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt      rank, size;
  PetscInt         nl, bs = sim->particles.nstate, dim = sim->model.dim, rb = bs + dim + 3, nr;
  PetscReal       *loc, *all = NULL, *counts = NULL, cnt, simstate[CK_N];
  const PetscReal *u;
  PetscInt        *id, *type, *group, step;
  char             part[PETSC_MAX_PATH_LEN + 8], *opts;
  int              err = 0;
  CkData           c;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscSNPrintf(part, sizeof(part), "%s.part", file));
  PetscCall(DMSwarmGetLocalSize(sim->particles.swarm, &nl));
  PetscCall(PetscMalloc1(nl * rb + 1, &loc));
  PetscCall(VecGetArrayRead(sim->X, &u));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&id));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "group", NULL, NULL, (void **)&group));
  for (PetscInt p = 0; p < nl; p++) {
    PetscReal *row = &loc[p * rb];
    PetscCall(PetscArraycpy(row, &u[p * bs], bs));
    for (PetscInt d = 0; d < dim; d++) row[bs + d] = p < sim->particles.nown ? sim->lists.nbr.xref[p * dim + d] : 0.0;
    row[bs + dim]     = (PetscReal)id[p];
    row[bs + dim + 1] = (PetscReal)type[p];
    row[bs + dim + 2] = (PetscReal)group[p];
  }
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "group", NULL, NULL, (void **)&group));
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&id));
  PetscCall(VecRestoreArrayRead(sim->X, &u));
  PetscCall(SpamGatherToZero(sim, rb, nl, loc, &c.R, &all));
  cnt = (PetscReal)nl;
  PetscCall(SpamGatherToZero(sim, 1, 1, &cnt, &nr, &counts));
  PetscCall(PetscFree(loc));

  PetscCall(PetscArrayzero(simstate, CK_N));
  SpamSkinSave(&sim->lists, &simstate[CK_SKIN]); /* the skin's record is the lists' (model/rebuild.c) */
  simstate[CK_RHS]           = (PetscReal)sim->rhs_evals;
  simstate[CK_PAIRS]         = (PetscReal)sim->pair_evals;
  simstate[CK_REBUILDS]      = (PetscReal)sim->rebuilds;
  simstate[CK_REDOS]         = (PetscReal)sim->redos;
  simstate[CK_NEEDS_REBUILD] = sim->needs_rebuild ? 1.0 : 0.0;
  simstate[CK_VMAX2]         = sim->mon.vmax2;
  simstate[CK_WALL]          = sim->wall_seconds;
  simstate[CK_OBSERVED]      = (PetscReal)sim->mon.observed_steps;
  simstate[CK_LAST_OBSERVED] = (PetscReal)sim->mon.last_observed_step;
  {
    PetscErrorCode (*get)(TS, PetscInt *, PetscReal[]) = NULL;
    PetscInt nts                                       = 0;
    PetscCall(PetscObjectQueryFunction((PetscObject)sim->ts, "SpamTSCheckpointGet_C", &get));
    if (get) PetscCall((*get)(sim->ts, &nts, &simstate[CK_TS]));
    PetscCheck(nts >= 0 && nts <= SPAM_TS_CHECKPOINT_MAX, comm, PETSC_ERR_PLIB, "The integrator's checkpoint holds %" PetscInt_FMT " values, at most %d fit", nts, SPAM_TS_CHECKPOINT_MAX);
    simstate[CK_TS_N] = (PetscReal)nts;
  }
  PetscCall(TSGetTime(sim->ts, &c.time));
  PetscCall(TSGetTimeStep(sim->ts, &c.dt));
  PetscCall(TSGetStepNumber(sim->ts, &step));
  c.step     = step;
  c.nranks   = size;
  c.rb       = rb;
  c.rows     = all;
  c.counts   = counts;
  c.simstate = simstate;
  PetscCall(PetscOptionsGetAll(((PetscObject)sim)->options, &opts));
  c.options = opts;
  if (!rank) {
    H5E_auto2_t    func;
    void          *data;
    PetscErrorCode ierr;
    PetscCallHDF5(H5Eget_auto2, (H5E_DEFAULT, &func, &data));
    PetscCallHDF5(H5Eset_auto2, (H5E_DEFAULT, NULL, NULL)); /* HDF5's stack of internals names no option: ours does */
    ierr = WriteFile(sim, part, &c);
    PetscCallHDF5(H5Eset_auto2, (H5E_DEFAULT, func, data));
    if (ierr) err = EIO;
    else if (rename(part, file)) err = errno ? errno : EIO;
    if (err) remove(part);
  }
  PetscCall(PetscFree(opts));
  PetscCall(PetscFree(all));
  PetscCall(PetscFree(counts));
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(!err, comm, PETSC_ERR_FILE_WRITE, "Cannot write the checkpoint -spam_checkpoint %s (temporary file %s): %s", file, part, strerror(err));
  sim->checkpoint_last_step = step;
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------------ reading (every rank) */

/* A string attribute into a new string (NULL when absent). */
static PetscErrorCode ReadString(hid_t f, const char name[], char **out)
{
  hid_t  a, type, mem;
  htri_t has;
  size_t size;

  PetscFunctionBegin;
  *out = NULL;
  PetscCallHDF5Return(has, H5Aexists, (f, name));
  if (has <= 0) PetscFunctionReturn(0);
  PetscCallHDF5Return(a, H5Aopen, (f, name, H5P_DEFAULT));
  PetscCallHDF5Return(type, H5Aget_type, (a));
  if (H5Tget_class(type) == H5T_STRING && !H5Tis_variable_str(type)) {
    size = H5Tget_size(type);
    PetscCallHDF5Return(mem, H5Tcopy, (H5T_C_S1));
    PetscCallHDF5(H5Tset_size, (mem, size));
    PetscCall(PetscCalloc1(size + 1, out));
    PetscCallHDF5(H5Aread, (a, mem, *out));
    PetscCallHDF5(H5Tclose, (mem));
  }
  PetscCallHDF5(H5Tclose, (type));
  PetscCallHDF5(H5Aclose, (a));
  PetscFunctionReturn(0);
}

static PetscErrorCode ReadNumber(hid_t f, const char file[], const char name[], hid_t mtype, void *v)
{
  hid_t  a;
  htri_t has;

  PetscFunctionBegin;
  PetscCallHDF5Return(has, H5Aexists, (f, name));
  PetscCheck(has > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: the checkpoint has no root attribute %s (damaged, or not written by spam)", file, name);
  PetscCallHDF5Return(a, H5Aopen, (f, name, H5P_DEFAULT));
  PetscCallHDF5(H5Aread, (a, mtype, v));
  PetscCallHDF5(H5Aclose, (a));
  PetscFunctionReturn(0);
}

/* Rows [off, off + n) of an R x cols dataset (cols 0: one-dimensional). */
static PetscErrorCode ReadRows(hid_t f, const char file[], const char name[], hid_t mtype, hsize_t R, hsize_t cols, hsize_t off, hsize_t n, void *buf)
{
  hid_t   d, space, mem;
  hsize_t dims[2] = {0, 0}, start[2] = {off, 0}, count[2] = {n, cols};
  int     rk;
  htri_t  has;

  PetscFunctionBegin;
  PetscCallHDF5Return(has, H5Lexists, (f, name, H5P_DEFAULT));
  PetscCheck(has > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: the checkpoint has no dataset /%s (damaged, or not written by spam)", file, name);
  PetscCallHDF5Return(d, H5Dopen2, (f, name, H5P_DEFAULT));
  PetscCallHDF5Return(space, H5Dget_space, (d));
  PetscCallHDF5Return(rk, H5Sget_simple_extent_dims, (space, dims, NULL));
  PetscCheck(rk == (cols ? 2 : 1) && dims[0] == R && (!cols || dims[1] == cols), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: dataset /%s is not %" PetscInt_FMT " x %" PetscInt_FMT, file, name, (PetscInt)R, (PetscInt)(cols ? cols : 1));
  if (n) {
    PetscErrorCode ierr;
    herr_t         st;
    PetscCallHDF5(H5Sselect_hyperslab, (space, H5S_SELECT_SET, start, NULL, count, NULL));
    PetscCallHDF5Return(mem, H5Screate_simple, (cols ? 2 : 1, count, NULL));
    st   = H5Dread(d, mtype, mem, space, H5P_DEFAULT, buf);
    ierr = st < 0 ? PETSC_ERR_FILE_READ : 0;
    PetscCallHDF5(H5Sclose, (mem));
    PetscCheck(!ierr, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "-spam_restart %s: cannot read dataset /%s (the file is truncated or damaged)", file, name);
  }
  PetscCallHDF5(H5Sclose, (space));
  PetscCallHDF5(H5Dclose, (d));
  PetscFunctionReturn(0);
}

/* A string the restarted run must share with the checkpoint's. */
static PetscErrorCode CheckSame(hid_t f, const char file[], const char name[], const char option[], const char mine[])
{
  char     *theirs;
  PetscBool same;

  PetscFunctionBegin;
  PetscCall(ReadString(f, name, &theirs));
  PetscCheck(theirs, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: the checkpoint has no root attribute %s (damaged, or not written by spam)", file, name);
  PetscCall(PetscStrcmp(theirs, mine, &same));
  if (!same) {
    char msg[512];
    PetscCall(PetscSNPrintf(msg, sizeof(msg), "%s", theirs));
    PetscCall(PetscFree(theirs));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-spam_restart %s was written with %s %s, this run has %s %s: restart with the options of the run that wrote it (only the run length, output, summary, monitor and checkpoint options may change)", file, option, msg, option, mine);
  }
  PetscCall(PetscFree(theirs));
  PetscFunctionReturn(0);
}

static PetscErrorCode CheckInt(const char file[], const char what[], PetscInt64 theirs, PetscInt64 mine)
{
  PetscFunctionBegin;
  PetscCheck(theirs == mine, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-spam_restart %s was written by a run with %s %" PetscInt64_FMT ", this run has %" PetscInt64_FMT ": restart with the options of the run that wrote it", file, what, theirs, mine);
  PetscFunctionReturn(0);
}

static PetscErrorCode RestartFromFile(SpamSim sim, hid_t f, const char file[], SpamRestartCounts *counts)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);
  PetscMPIInt rank, size;
  PetscInt    dim = sim->model.dim, bs = sim->particles.nstate, n, off = 0, R, *pid, *ptype, *pgroup, ncar = 0;
  int         version, idim, inst, inr, *itype, *igroup;
  PetscInt64  np, nc, step, seed, *cnt, *id;
  PetscReal   time, dt, simstate[CK_N], *state, *xref, *u;
  char       *format;
  const char *model = sim->model.default_type == SPAM_TYPE_ATOM ? "md" : "spam", *adtype;
  char        hstr[2][64], tstype[128];
  TSAdapt     adapt;
  PetscHMapI  where;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(ReadString(f, "format", &format));
  PetscCheck(format, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s is not a spam checkpoint: it has no root attribute format (an HDF5 file of another program?)", file);
  {
    PetscBool isck, isout;
    PetscCall(PetscStrcmp(format, CK_FORMAT, &isck));
    PetscCall(PetscStrcmp(format, "spam-particles", &isout));
    PetscCall(PetscFree(format));
    PetscCheck(!isout, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s is spam's particle output (format spam-particles), not a checkpoint: write one with -spam_checkpoint, or start from a frame with -spam_scene particles -spam_particles_file %s", file, file);
    PetscCheck(isck, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s is not a spam checkpoint: its format attribute is not %s", file, CK_FORMAT);
  }
  PetscCall(ReadNumber(f, file, "format_version", H5T_NATIVE_INT, &version));
  PetscCheck(version == CK_VERSION, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: checkpoint format_version %d, this spam reads version %d", file, version, CK_VERSION);
  /* what the restarted run must share with the one that wrote the checkpoint */
  PetscCall(CheckSame(f, file, "scene", "-spam_scene", sim->scene.type));
  PetscCall(ReadNumber(f, file, "dim", H5T_NATIVE_INT, &idim));
  PetscCall(CheckInt(file, "-spam_dim", idim, dim));
  PetscCall(CheckSame(f, file, "kernel", "-spam_kernel", sim->model.kernel_type));
  PetscCall(CheckSame(f, file, "eos", "-spam_eos", sim->model.eos_type));
  PetscCall(CheckSame(f, file, "potential", "-spam_potential", sim->model.potential_type));
  PetscCall(CheckSame(f, file, "model", "-spam_model", model));
  { /* the particles' type numbers mean the same types (-spam_types); a checkpoint of before the attribute has the built-in three */
    char types[SPAM_MAX_TYPES * (SPAM_TYPE_NAMES + 2)], *theirs;
    PetscCall(SpamRuleTableTypeList(&sim->model.rules, types, sizeof(types)));
    PetscCall(ReadString(f, "types", &theirs));
    if (theirs) {
      PetscCall(PetscFree(theirs));
      PetscCall(CheckSame(f, file, "types", "-spam_types", types));
    } else {
      PetscCheck(sim->model.rules.ntypes == SPAM_NTYPES, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-spam_restart %s was written with the built-in types, this run has -spam_types %s: restart with the options of the run that wrote it", file, types);
    }
  }
  PetscCall(IntegratorName(sim->ts, tstype, sizeof(tstype)));
  PetscCall(CheckSame(f, file, "ts_type", "-ts_type", tstype));
  PetscCall(TSGetAdapt(sim->ts, &adapt));
  PetscCall(PetscObjectGetType((PetscObject)adapt, &adtype));
  PetscCall(CheckSame(f, file, "ts_adapt", "-ts_adapt_type", adtype ? adtype : ""));
  {
    PetscReal h, mass;
    PetscCall(ReadNumber(f, file, "h", H5T_NATIVE_DOUBLE, &h));
    PetscCall(ReadNumber(f, file, "mass", H5T_NATIVE_DOUBLE, &mass));
    PetscCall(PetscSNPrintf(hstr[0], sizeof(hstr[0]), "%.17g", (double)h));
    PetscCall(PetscSNPrintf(hstr[1], sizeof(hstr[1]), "%.17g", (double)sim->model.h));
    PetscCheck(h == sim->model.h, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-spam_restart %s was written with -spam_h %s, this run has -spam_h %s: restart with the options of the run that wrote it", file, hstr[0], hstr[1]);
    PetscCheck(mass == sim->model.mass, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-spam_restart %s was written with -spam_mass %g, this run has -spam_mass %g: restart with the options of the run that wrote it", file, (double)mass, (double)sim->model.mass);
  }
  PetscCall(ReadNumber(f, file, "nparticles", H5T_NATIVE_INT64, &np));
  PetscCall(CheckInt(file, "a particle count", np, sim->particles.nglobal));
  PetscCall(ReadNumber(f, file, "nstate", H5T_NATIVE_INT, &inst));
  PetscCheck(inst == bs, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-spam_restart %s holds %d state slots per particle, this run has %" PetscInt_FMT " (another integrator, -spam_lyapunov count, walls or thermostat?): restart with the options of the run that wrote it", file, inst, bs);
  PetscCall(ReadNumber(f, file, "ncarrier", H5T_NATIVE_INT64, &nc));
  PetscCall(CheckInt(file, "global-slot records", nc, sim->particles.ncarrier));
  PetscCall(ReadNumber(f, file, "seed", H5T_NATIVE_INT64, &seed));
  PetscCall(CheckInt(file, "-spam_seed", seed, sim->scene.seed));
  PetscCall(ReadNumber(f, file, "step", H5T_NATIVE_INT64, &step));
  PetscCall(ReadNumber(f, file, "time", H5T_NATIVE_DOUBLE, &time));
  PetscCall(ReadNumber(f, file, "dt", H5T_NATIVE_DOUBLE, &dt));
  PetscCall(ReadNumber(f, file, "nranks", H5T_NATIVE_INT, &inr));
  PetscCheck(inr >= 1, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: nranks %d", file, inr);

  /* this rank's rows: its own on as many ranks as wrote the checkpoint, else all on rank 0 */
  R = (PetscInt)(np + nc);
  PetscCall(PetscMalloc1(inr, &cnt));
  PetscCall(ReadRows(f, file, "rank_count", H5T_NATIVE_INT64, (hsize_t)inr, 0, 0, (hsize_t)inr, cnt));
  {
    PetscInt64 sum = 0;
    for (int r = 0; r < inr; r++) sum += cnt[r];
    PetscCheck(sum == R, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: the rank counts add up to %" PetscInt64_FMT " rows, not %" PetscInt_FMT, file, sum, R);
  }
  if (inr == size) {
    for (PetscMPIInt r = 0; r < rank; r++) off += (PetscInt)cnt[r];
    n = (PetscInt)cnt[rank];
  } else n = rank ? 0 : R;
  PetscCall(PetscFree(cnt));
  PetscCall(ReadRows(f, file, "sim", H5T_NATIVE_DOUBLE, CK_N, 0, 0, CK_N, simstate));
  PetscCall(PetscMalloc5(n * bs + 1, &state, n * dim + 1, &xref, n + 1, &id, n + 1, &itype, n + 1, &igroup));
  PetscCall(ReadRows(f, file, "state", H5T_NATIVE_DOUBLE, (hsize_t)R, (hsize_t)bs, (hsize_t)off, (hsize_t)n, state));
  PetscCall(ReadRows(f, file, "xref", H5T_NATIVE_DOUBLE, (hsize_t)R, (hsize_t)dim, (hsize_t)off, (hsize_t)n, xref));
  PetscCall(ReadRows(f, file, "id", H5T_NATIVE_INT64, (hsize_t)R, 0, (hsize_t)off, (hsize_t)n, id));
  PetscCall(ReadRows(f, file, "type", H5T_NATIVE_INT, (hsize_t)R, 0, (hsize_t)off, (hsize_t)n, itype));
  PetscCall(ReadRows(f, file, "group", H5T_NATIVE_INT, (hsize_t)R, 0, (hsize_t)off, (hsize_t)n, igroup));

  /* the swarm becomes the checkpoint's records, positioned where the lists were last built, and is rebuilt
     from there: on as many ranks, the lists, the ghosts and the order are those of the run that wrote it */
  PetscCall(DMSwarmDestroyGlobalVectorFromField(sim->particles.swarm, "u", &sim->X));
  PetscCall(DMSwarmSetLocalSizes(sim->particles.swarm, n, 16));
  {
    PetscInt   bsu;
    PetscReal *su;
    PetscCall(DMSwarmGetField(sim->particles.swarm, "u", &bsu, NULL, (void **)&su));
    PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&pid));
    PetscCall(DMSwarmGetField(sim->particles.swarm, "type", NULL, NULL, (void **)&ptype));
    PetscCall(DMSwarmGetField(sim->particles.swarm, "group", NULL, NULL, (void **)&pgroup));
    for (PetscInt p = 0; p < n; p++) {
      PetscCall(PetscArraycpy(&su[p * bs], &state[p * bs], bs));
      pid[p]    = (PetscInt)id[p];
      ptype[p]  = itype[p];
      pgroup[p] = igroup[p];
      if (itype[p] == SPAM_TYPE_CARRIER) ncar++;
      else
        for (PetscInt d = 0; d < dim; d++) su[p * bs + d] = xref[p * dim + d];
    }
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "group", NULL, NULL, (void **)&pgroup));
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "type", NULL, NULL, (void **)&ptype));
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&pid));
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "u", &bsu, NULL, (void **)&su));
  }
  PetscCall(DMSwarmCreateGlobalVectorFromField(sim->particles.swarm, "u", &sim->X));
  PetscCall(SpamParticlesSetCarriers(sim, ncar));
  sim->layout.ncarrier_local = ncar;
  /* the skin as it was; on another number of ranks within what these subdomains allow */
  PetscCall(SpamSkinLoad(sim, &simstate[CK_SKIN], (PetscBool)(inr == size)));
  PetscCall(SpamRebuild(sim));
  /* then the positions of the state */
  PetscCall(PetscHMapICreate(&where));
  for (PetscInt p = 0; p < n; p++) PetscCall(PetscHMapISet(where, (PetscInt)id[p], p));
  {
    PetscInt *lid, missing = 0;
    PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&lid));
    PetscCall(VecGetArray(sim->X, &u));
    for (PetscInt p = 0; p < sim->particles.nown; p++) {
      PetscInt k;
      PetscCall(PetscHMapIGet(where, lid[p], &k));
      if (k < 0) { /* moved here from another rank: only on another number of ranks, where rank 0 read every row */
        missing++;
        continue;
      }
      for (PetscInt d = 0; d < dim; d++) u[p * bs + d] = state[k * bs + d];
    }
    PetscCall(VecRestoreArray(sim->X, &u));
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&lid));
    if (inr != size) {
      /* rank 0 read every row: the others take their particles' positions from the file by id */
      PetscInt64 *aid;
      PetscReal  *ax;
      PetscInt   *lid2;
      PetscCall(PetscHMapIDestroy(&where));
      PetscCall(PetscHMapICreate(&where));
      PetscCall(PetscMalloc2(R, &aid, R * bs, &ax));
      PetscCall(ReadRows(f, file, "id", H5T_NATIVE_INT64, (hsize_t)R, 0, 0, rank ? (hsize_t)R : 0, aid));
      PetscCall(ReadRows(f, file, "state", H5T_NATIVE_DOUBLE, (hsize_t)R, (hsize_t)bs, 0, rank ? (hsize_t)R : 0, ax));
      if (rank) {
        for (PetscInt p = 0; p < R; p++) PetscCall(PetscHMapISet(where, (PetscInt)aid[p], p));
        PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&lid2));
        PetscCall(VecGetArray(sim->X, &u));
        for (PetscInt p = 0; p < sim->particles.nown; p++) {
          PetscInt k;
          PetscCall(PetscHMapIGet(where, lid2[p], &k));
          PetscCheck(k >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: particle %" PetscInt_FMT " is not in the checkpoint", file, lid2[p]);
          for (PetscInt d = 0; d < dim; d++) u[p * bs + d] = ax[k * bs + d];
        }
        PetscCall(VecRestoreArray(sim->X, &u));
        PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&lid2));
        missing = 0;
      }
      PetscCall(PetscFree2(aid, ax));
    }
    PetscCheck(!missing, PETSC_COMM_SELF, PETSC_ERR_PLIB, "-spam_restart %s: %" PetscInt_FMT " particles changed rank in the rebuild", file, missing);
  }
  PetscCall(PetscHMapIDestroy(&where));
  PetscCall(PetscFree5(state, xref, id, itype, igroup));
  /* the monitors' records, which SpamSimMonitorsStart() hands to them */
  {
    hid_t      g;
    H5G_info_t info;
    htri_t     has;
    PetscCallHDF5Return(has, H5Lexists, (f, "monitors", H5P_DEFAULT));
    PetscCheck(has > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: the checkpoint has no group /monitors (damaged, or not written by spam)", file);
    PetscCallHDF5Return(g, H5Gopen2, (f, "monitors", H5P_DEFAULT));
    PetscCallHDF5(H5Gget_info, (g, &info));
    PetscCheck(info.nlinks <= 16, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: more than 16 monitor records", file);
    sim->ckpt_nblob = 0;
    for (hsize_t k = 0; k < info.nlinks; k++) {
      char    name[64], path[80];
      hid_t   d, space;
      hsize_t dims[1] = {0};
      int     rk;
      ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof(name), H5P_DEFAULT);
      PetscCheck(len > 0 && len < (ssize_t)sizeof(name), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: a monitor record without a fitting name", file);
      PetscCallHDF5Return(d, H5Dopen2, (g, name, H5P_DEFAULT));
      PetscCallHDF5Return(space, H5Dget_space, (d));
      PetscCallHDF5Return(rk, H5Sget_simple_extent_dims, (space, dims, NULL));
      PetscCallHDF5(H5Sclose, (space));
      PetscCallHDF5(H5Dclose, (d));
      PetscCheck(rk == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_restart %s: monitor record /monitors/%s is not one-dimensional", file, name);
      PetscCall(PetscStrncpy(sim->ckpt_blob_name[sim->ckpt_nblob], name, sizeof(sim->ckpt_blob_name[0])));
      sim->ckpt_blob_n[sim->ckpt_nblob] = (PetscInt)dims[0];
      PetscCall(PetscMalloc1(dims[0] + 1, &sim->ckpt_blob[sim->ckpt_nblob]));
      sim->ckpt_nblob++;
      PetscCall(PetscSNPrintf(path, sizeof(path), "monitors/%s", name));
      PetscCall(ReadRows(f, file, path, H5T_NATIVE_DOUBLE, dims[0], 0, 0, dims[0], sim->ckpt_blob[sim->ckpt_nblob - 1]));
    }
    PetscCallHDF5(H5Gclose, (g));
    sim->ckpt_restore = PETSC_TRUE;
  }
  PetscCall(TSSetTime(sim->ts, time));
  PetscCall(TSSetStepNumber(sim->ts, (PetscInt)step));
  PetscCall(TSSetTimeStep(sim->ts, dt));
  sim->rhs_evals             = (PetscInt64)simstate[CK_RHS];
  sim->pair_evals            = (PetscInt64)simstate[CK_PAIRS];
  sim->rebuilds              = (PetscInt64)simstate[CK_REBUILDS];
  sim->redos                 = (PetscInt64)simstate[CK_REDOS];
  sim->needs_rebuild         = (PetscBool)(simstate[CK_NEEDS_REBUILD] != 0.0);
  sim->wall_seconds          = simstate[CK_WALL];
  counts->observed_steps     = (PetscInt)simstate[CK_OBSERVED]; /* the monitors' (the caller hands them over) */
  counts->last_observed_step = (PetscInt)simstate[CK_LAST_OBSERVED];
  counts->vmax2              = simstate[CK_VMAX2];
  {
    PetscErrorCode (*set)(TS, PetscInt, const PetscReal[]) = NULL;
    PetscCall(PetscObjectQueryFunction((PetscObject)sim->ts, "SpamTSCheckpointSet_C", &set));
    if (set) PetscCall((*set)(sim->ts, (PetscInt)simstate[CK_TS_N], &simstate[CK_TS]));
  }
  sim->keep_tangent         = PETSC_TRUE;
  sim->checkpoint_last_step = (PetscInt)step;
  PetscFunctionReturn(0);
}

/* Replaces the set-up state by the checkpoint's: every slot of every record by id, the TS's time, step and step
   size, the skin and the counters. Collective; every rank reads the file. */
PetscErrorCode SpamCheckpointRestart(SpamSim sim, const char file[], SpamRestartCounts *counts)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sim);
  hid_t          f;
  H5E_auto2_t    func;
  void          *data;
  PetscErrorCode ierr;
  int            bad, gbad;

  PetscFunctionBegin;
  {
    int err = access(file, R_OK) ? (errno ? errno : EIO) : 0, gerr;
    PetscCall(MPIU_Allreduce(&err, &gerr, 1, MPI_INT, MPI_MAX, comm));
    PetscCheck(!gerr, comm, PETSC_ERR_FILE_OPEN, "-spam_restart %s: cannot read the checkpoint: %s", file, strerror(gerr));
  }
  PetscCallHDF5(H5Eget_auto2, (H5E_DEFAULT, &func, &data));
  PetscCallHDF5(H5Eset_auto2, (H5E_DEFAULT, NULL, NULL));
  f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT);
  PetscCallHDF5(H5Eset_auto2, (H5E_DEFAULT, func, data));
  bad = f < 0;
  PetscCall(MPIU_Allreduce(&bad, &gbad, 1, MPI_INT, MPI_MAX, comm));
  if (!bad && gbad) PetscCallHDF5(H5Fclose, (f));
  PetscCheck(!gbad, comm, PETSC_ERR_FILE_OPEN, "-spam_restart %s is not a whole HDF5 file (truncated, say by a killed run, or not HDF5)", file);
  PetscCallHDF5(H5Eset_auto2, (H5E_DEFAULT, NULL, NULL));
  ierr = RestartFromFile(sim, f, file, counts);
  PetscCallHDF5(H5Eset_auto2, (H5E_DEFAULT, func, data));
  (void)H5Fclose(f);
  PetscCall(ierr);
  PetscFunctionReturn(0);
}
