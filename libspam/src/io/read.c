/* Particles from a file, for the particles scene (-spam_particles_file): one frame of spam's own HDF5 output
   (FILE.h5: the positions unwrapped, bit for bit, where the file has them; the box, periodicity and dimension
   from its root attributes) or of an extended-XYZ file (FILE.xyz, FILE.extxyz: Lattice, Origin and pbc from the
   frame's comment line; the columns named by its Properties). Rank 0 reads; the others get the box. */
#define _POSIX_C_SOURCE 200809L           /* getline */
#include <petsc/private/viewerhdf5impl.h> /* PetscCallHDF5; before any other HDF5 header */
#include <spam/impl/ioimpl.h>
#include <spam/impl/stageimpl.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

PetscErrorCode SpamParticleDataDestroy(SpamParticleData **g)
{
  PetscFunctionBegin;
  if (!*g) PetscFunctionReturn(0);
  PetscCall(PetscFree6((*g)->x, (*g)->v, (*g)->e, (*g)->id, (*g)->type, (*g)->group));
  PetscCall(PetscFree(*g));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamParticleDataCreate(PetscInt dim, PetscInt n, SpamParticleData **out)
{
  SpamParticleData *g;

  PetscFunctionBegin;
  PetscCall(PetscNew(&g));
  g->n   = n;
  g->dim = dim;
  PetscCall(PetscCalloc6(n * dim + 1, &g->x, n * dim + 1, &g->v, n + 1, &g->e, n + 1, &g->id, n + 1, &g->type, n + 1, &g->group));
  *out = g;
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------------ HDF5: spam's own frames */

static PetscErrorCode H5ReadAttribute(hid_t obj, const char name[], hid_t type, void *buf, PetscBool *found)
{
  hid_t  a;
  htri_t has;

  PetscFunctionBegin;
  PetscCallHDF5Return(has, H5Aexists, (obj, name));
  *found = (PetscBool)(has > 0);
  if (!*found) PetscFunctionReturn(0);
  PetscCallHDF5Return(a, H5Aopen, (obj, name, H5P_DEFAULT));
  PetscCallHDF5(H5Aread, (a, type, buf));
  PetscCallHDF5(H5Aclose, (a));
  PetscFunctionReturn(0);
}

/* Dataset name of group g, n rows of `cols` values into buf (NULL found: required) */
static PetscErrorCode H5ReadDataset(const char file[], hid_t g, const char name[], hid_t type, PetscInt n, PetscInt cols, void *buf, PetscBool *found)
{
  hid_t   d, space;
  hsize_t dims[2] = {0, 1};
  int     rank;
  htri_t  has;

  PetscFunctionBegin;
  PetscCallHDF5Return(has, H5Lexists, (g, name, H5P_DEFAULT));
  if (found) *found = (PetscBool)(has > 0);
  if (has <= 0) {
    PetscCheck(found, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s: the frame has no dataset %s", file, name);
    PetscFunctionReturn(0);
  }
  PetscCallHDF5Return(d, H5Dopen2, (g, name, H5P_DEFAULT));
  PetscCallHDF5Return(space, H5Dget_space, (d));
  PetscCallHDF5Return(rank, H5Sget_simple_extent_dims, (space, dims, NULL));
  PetscCheck((rank == 1 && cols == 1 && (PetscInt)dims[0] == n) || (rank == 2 && (PetscInt)dims[0] == n && (PetscInt)dims[1] == cols), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s: dataset %s is not %" PetscInt_FMT " x %" PetscInt_FMT, file, name, n, cols);
  PetscCallHDF5(H5Dread, (d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf));
  PetscCallHDF5(H5Sclose, (space));
  PetscCallHDF5(H5Dclose, (d));
  PetscFunctionReturn(0);
}

static PetscErrorCode ReadH5(const char file[], PetscInt frame, PetscInt dim, SpamParticleData **out, SpamParticleBox *box)
{
  hid_t             f, g;
  hsize_t           nobj;
  char              name[64];
  int               fdim, per[3] = {1, 1, 1}, last = -1;
  PetscInt          n;
  PetscBool         found, unwrapped;
  PetscReal        *x3, *v3;
  SpamParticleData *p;
  hid_t             space, d;
  hsize_t           dims[2];

  PetscFunctionBegin;
  PetscCallHDF5Return(f, H5Fopen, (file, H5F_ACC_RDONLY, H5P_DEFAULT));
  PetscCall(H5ReadAttribute(f, "dim", H5T_NATIVE_INT, &fdim, &found));
  PetscCheck(found, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s is not a spam particle file: no dim attribute (spam's -spam_output of version 0.2 or later writes one)", file);
  PetscCheck(fdim == dim, PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-spam_particles_file %s holds %d-dimensional particles: use -spam_dim %d", file, fdim, fdim);
  PetscCall(H5ReadAttribute(f, "box_lo", H5T_NATIVE_DOUBLE, box->lo, &found));
  PetscCall(H5ReadAttribute(f, "box_hi", H5T_NATIVE_DOUBLE, box->hi, &found));
  PetscCall(H5ReadAttribute(f, "periodic", H5T_NATIVE_INT, per, &found));
  box->has = found;
  for (PetscInt k = 0; k < dim; k++) box->periodic[k] = (PetscBool)(per[k] != 0);
  /* the frames: frame_NNNNNN groups; the last unless -spam_particles_frame says which */
  {
    H5G_info_t info;
    PetscCallHDF5(H5Gget_info, (f, &info));
    nobj = info.nlinks;
    for (hsize_t k = 0; k < nobj; k++) {
      ssize_t len;
      int     idx;
      PetscCallHDF5Return(len, H5Lget_name_by_idx, (f, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof(name), H5P_DEFAULT));
      if (len > 0 && sscanf(name, "frame_%d", &idx) == 1 && idx > last) last = idx;
    }
  }
  PetscCheck(last >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s has no frame_NNNNNN groups", file);
  if (frame < 0) frame = last + 1 + frame;
  PetscCheck(frame >= 0 && frame <= last, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-spam_particles_frame: the file %s has frames 0 to %d (-1: the last), not %" PetscInt_FMT, file, last, frame);
  PetscCall(PetscSNPrintf(name, sizeof(name), "frame_%06d", (int)frame));
  PetscCallHDF5Return(g, H5Gopen2, (f, name, H5P_DEFAULT));
  {
    double    t;
    int       step;
    PetscBool has_t, has_step;
    PetscCall(H5ReadAttribute(g, "time", H5T_NATIVE_DOUBLE, &t, &has_t));
    PetscCall(H5ReadAttribute(g, "step", H5T_NATIVE_INT, &step, &has_step));
    box->has_time = (PetscBool)(has_t && has_step);
    box->time     = has_t ? (PetscReal)t : 0.0;
    box->step     = has_step ? (PetscInt)step : 0;
  }
  PetscCallHDF5Return(d, H5Dopen2, (g, "id", H5P_DEFAULT));
  PetscCallHDF5Return(space, H5Dget_space, (d));
  PetscCallHDF5(H5Sget_simple_extent_dims, (space, dims, NULL));
  PetscCallHDF5(H5Sclose, (space));
  PetscCallHDF5(H5Dclose, (d));
  n = (PetscInt)dims[0];
  PetscCall(SpamParticleDataCreate(dim, n, &p));
  PetscCall(PetscMalloc2(3 * n + 1, &x3, 3 * n + 1, &v3));
  {
    long long *id;
    int       *ti;
    PetscCall(PetscMalloc2(n + 1, &id, n + 1, &ti));
    PetscCall(H5ReadDataset(file, g, "id", H5T_NATIVE_LLONG, n, 1, id, NULL));
    for (PetscInt k = 0; k < n; k++) p->id[k] = (PetscInt)id[k];
    PetscCall(H5ReadDataset(file, g, "type", H5T_NATIVE_INT, n, 1, ti, NULL));
    for (PetscInt k = 0; k < n; k++) p->type[k] = ti[k];
    PetscCall(H5ReadDataset(file, g, "wall_group", H5T_NATIVE_INT, n, 1, ti, &found));
    for (PetscInt k = 0; k < n; k++) p->group[k] = found ? ti[k] : 0;
    PetscCall(PetscFree2(id, ti));
  }
  PetscCall(H5ReadDataset(file, g, "position_unwrapped", H5T_NATIVE_DOUBLE, n, dim, p->x, &unwrapped));
  if (!unwrapped) { /* wrapped positions: the same state up to the periodic images */
    PetscCall(H5ReadDataset(file, g, "position", H5T_NATIVE_DOUBLE, n, 3, x3, NULL));
    for (PetscInt k = 0; k < n; k++)
      for (PetscInt c = 0; c < dim; c++) p->x[k * dim + c] = x3[3 * k + c];
  }
  PetscCall(H5ReadDataset(file, g, "velocity", H5T_NATIVE_DOUBLE, n, 3, v3, NULL));
  for (PetscInt k = 0; k < n; k++)
    for (PetscInt c = 0; c < dim; c++) p->v[k * dim + c] = v3[3 * k + c];
  PetscCall(H5ReadDataset(file, g, "internal_energy", H5T_NATIVE_DOUBLE, n, 1, p->e, NULL));
  PetscCall(PetscFree2(x3, v3));
  PetscCallHDF5(H5Gclose, (g));
  PetscCallHDF5(H5Fclose, (f));
  p->e_given = p->type_given = PETSC_TRUE;
  *out                       = p;
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------------ extended XYZ */

/* The value of key in an extended-XYZ comment line (quoted or bare), into val; found or not. */
static PetscBool XYZKey(const char line[], const char key[], char val[], size_t len)
{
  size_t      klen = strlen(key);
  const char *p    = line;

  while ((p = strstr(p, key))) {
    PetscBool   start = (PetscBool)(p == line || isspace((unsigned char)p[-1]));
    const char *q     = p + klen;
    if (start && *q == '=') {
      size_t k = 0;
      q++;
      if (*q == '"') {
        q++;
        while (*q && *q != '"' && k + 1 < len) val[k++] = *q++;
      } else
        while (*q && !isspace((unsigned char)*q) && k + 1 < len) val[k++] = *q++;
      val[k] = 0;
      return PETSC_TRUE;
    }
    p += klen;
  }
  return PETSC_FALSE;
}

static PetscErrorCode ReadXYZ(const char file[], PetscInt frame, PetscInt dim, const SpamRuleTable *rt, SpamParticleData **out, SpamParticleBox *box)
{
  FILE             *fp;
  char             *line = NULL, val[1024];
  size_t            cap  = 0;
  long              n = 0, found_frame = -1;
  long              offsets_cap = 64, nframes = 0, *offsets;
  SpamParticleData *p;
  /* the columns: for each property its first column and width */
  enum {
    C_POS,
    C_VEL,
    C_E,
    C_ID,
    C_TYPE,
    C_GROUP,
    C_SPECIES,
    C_N
  };
  int col[C_N], ncols = 0;

  PetscFunctionBegin;
  fp = fopen(file, "r");
  PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot open -spam_particles_file %s", file);
  /* the frames' offsets, then the one wanted */
  PetscCall(PetscMalloc1(offsets_cap, &offsets));
  for (;;) {
    long    at = ftell(fp), count;
    ssize_t got;
    got = getline(&line, &cap, fp);
    if (got <= 0) break;
    if (sscanf(line, "%ld", &count) != 1 || count < 0) break;
    if (nframes == offsets_cap) {
      long *more;
      PetscCall(PetscMalloc1(2 * offsets_cap, &more));
      PetscCall(PetscArraycpy(more, offsets, offsets_cap));
      PetscCall(PetscFree(offsets));
      offsets = more;
      offsets_cap *= 2;
    }
    offsets[nframes++] = at;
    for (long k = 0; k < count + 1; k++) PetscCheck(getline(&line, &cap, fp) > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s: frame %ld ends early", file, nframes - 1);
  }
  PetscCheck(nframes > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s is not an extended-XYZ file: no frame (a count line, a comment line, the particles)", file);
  found_frame = frame < 0 ? nframes + frame : frame;
  PetscCheck(found_frame >= 0 && found_frame < nframes, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-spam_particles_frame: the file %s has frames 0 to %ld (-1: the last), not %" PetscInt_FMT, file, nframes - 1, frame);
  PetscCheck(fseek(fp, offsets[found_frame], SEEK_SET) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "-spam_particles_file %s: cannot seek", file);
  PetscCall(PetscFree(offsets));
  PetscCheck(getline(&line, &cap, fp) > 0 && sscanf(line, "%ld", &n) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "-spam_particles_file %s: no count line", file);
  PetscCheck(getline(&line, &cap, fp) > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "-spam_particles_file %s: no comment line", file);
  /* the frame's time and step, which a run continued from it takes */
  box->has_time = PETSC_FALSE;
  if (XYZKey(line, "Time", val, sizeof(val))) {
    char *end;
    box->time = (PetscReal)strtod(val, &end);
    if (end != val && XYZKey(line, "step", val, sizeof(val))) {
      box->step     = (PetscInt)strtol(val, &end, 10);
      box->has_time = (PetscBool)(end != val);
    }
  }
  /* the box: Lattice (a diagonal one), Origin, pbc */
  box->has = PETSC_FALSE;
  if (XYZKey(line, "Lattice", val, sizeof(val))) {
    double a[9];
    PetscCheck(sscanf(val, "%lf %lf %lf %lf %lf %lf %lf %lf %lf", &a[0], &a[1], &a[2], &a[3], &a[4], &a[5], &a[6], &a[7], &a[8]) == 9, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s: Lattice needs 9 numbers", file);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) PetscCheck(i == j || a[3 * i + j] == 0.0, PETSC_COMM_SELF, PETSC_ERR_SUP, "-spam_particles_file %s: the Lattice is not rectangular (spam's boxes are)", file);
    for (PetscInt d = 0; d < dim; d++) {
      box->lo[d]       = 0.0;
      box->hi[d]       = a[4 * d];
      box->periodic[d] = PETSC_TRUE;
    }
    box->has = PETSC_TRUE;
    if (XYZKey(line, "Origin", val, sizeof(val))) {
      double o[3] = {0, 0, 0};
      PetscCheck(sscanf(val, "%lf %lf %lf", &o[0], &o[1], &o[2]) == 3, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s: Origin needs 3 numbers", file);
      for (PetscInt d = 0; d < dim; d++) {
        box->lo[d] = o[d];
        box->hi[d] += o[d];
      }
    }
    if (XYZKey(line, "pbc", val, sizeof(val))) {
      char *tok = strtok(val, " ");
      for (PetscInt d = 0; d < 3 && tok; d++, tok = strtok(NULL, " "))
        if (d < dim) box->periodic[d] = (PetscBool)(tok[0] == 'T' || tok[0] == 't' || tok[0] == '1');
    }
  }
  /* the columns */
  for (int c = 0; c < C_N; c++) col[c] = -1;
  if (XYZKey(line, "Properties", val, sizeof(val))) {
    char *save = NULL, *tok = strtok_r(val, ":", &save);
    while (tok) {
      char *kind = strtok_r(NULL, ":", &save), *width = strtok_r(NULL, ":", &save);
      int   w, which                                  = -1;
      PetscCheck(kind && width && sscanf(width, "%d", &w) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s: Properties must be name:type:count triples", file);
      if (!strcmp(tok, "pos") || !strcmp(tok, "positions")) which = C_POS;
      else if (!strcmp(tok, "velo") || !strcmp(tok, "vel") || !strcmp(tok, "velocities")) which = C_VEL;
      else if (!strcmp(tok, "internal_energy") || !strcmp(tok, "e")) which = C_E;
      else if (!strcmp(tok, "id")) which = C_ID;
      else if (!strcmp(tok, "type")) which = C_TYPE;
      else if (!strcmp(tok, "wall_group") || !strcmp(tok, "group")) which = C_GROUP;
      else if (!strcmp(tok, "species")) which = C_SPECIES;
      if (which >= 0) col[which] = ncols;
      ncols += w;
      tok = strtok_r(NULL, ":", &save);
    }
  } else { /* plain XYZ: species x y z */
    col[C_SPECIES] = 0;
    col[C_POS]     = 1;
    ncols          = 4;
  }
  PetscCheck(col[C_POS] >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s: no pos column in Properties", file);
  PetscCall(SpamParticleDataCreate(dim, (PetscInt)n, &p));
  p->e_given    = (PetscBool)(col[C_E] >= 0);
  p->type_given = (PetscBool)(col[C_TYPE] >= 0 || col[C_SPECIES] >= 0);
  for (long k = 0; k < n; k++) {
    char *words[64], *save = NULL;
    int   nw = 0;
    PetscCheck(getline(&line, &cap, fp) > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "-spam_particles_file %s: frame %ld ends at particle %ld of %ld", file, found_frame, k, n);
    for (char *t = strtok_r(line, " \t\n", &save); t && nw < 64; t = strtok_r(NULL, " \t\n", &save)) words[nw++] = t;
    PetscCheck(nw >= ncols, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "-spam_particles_file %s: particle %ld has %d columns, Properties names %d", file, k, nw, ncols);
    for (PetscInt d = 0; d < dim; d++) {
      p->x[k * dim + d] = strtod(words[col[C_POS] + d], NULL);
      if (col[C_VEL] >= 0) p->v[k * dim + d] = strtod(words[col[C_VEL] + d], NULL);
    }
    if (col[C_E] >= 0) p->e[k] = strtod(words[col[C_E]], NULL);
    p->id[k] = col[C_ID] >= 0 ? (PetscInt)strtol(words[col[C_ID]], NULL, 10) : (PetscInt)k;
    if (col[C_TYPE] >= 0) p->type[k] = (PetscInt)strtol(words[col[C_TYPE]], NULL, 10);
    else if (col[C_SPECIES] >= 0) {
      const char *s = words[col[C_SPECIES]];
      p->type[k]    = !strcmp(s, "wall") ? SPAM_TYPE_WALL : (!strcmp(s, "atom") ? SPAM_TYPE_ATOM : SPAM_TYPE_FLUID);
      for (PetscInt t = SPAM_NTYPES; rt && t < rt->ntypes; t++) /* the user-named types of -spam_types by name; other species are fluid */
        if (!strcmp(s, rt->name[t])) p->type[k] = t;
    }
    if (col[C_GROUP] >= 0) p->group[k] = (PetscInt)strtol(words[col[C_GROUP]], NULL, 10);
  }
  free(line);
  fclose(fp);
  *out = p;
  PetscFunctionReturn(0);
}

/* One frame of file into *out on rank 0 (the other ranks: no particles), the box known to every rank. */
static PetscBool IsXYZName(const char file[])
{
  size_t len = strlen(file);
  return (PetscBool)((len > 4 && !strcmp(file + len - 4, ".xyz")) || (len > 7 && !strcmp(file + len - 7, ".extxyz")));
}

/* The options database its run recorded in a file of spam's: an HDF5 frame file's or a checkpoint's root
   attribute "options", an extended-XYZ file's first frame's spam_options; on every rank, NULL when the file has
   none. opt names the option that gave the file, for messages. Collective. */
PetscErrorCode SpamFileOptions(MPI_Comm comm, const char file[], const char opt[], char **text)
{
  PetscMPIInt rank;
  long long   len = -1; /* -1: no such file or attribute */

  PetscFunctionBegin;
  *text = NULL;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank && IsXYZName(file)) { /* the first frame's spam_options="..." */
    FILE  *fp   = fopen(file, "r");
    char  *line = NULL, *val;
    size_t cap  = 0;
    if (fp && getline(&line, &cap, fp) > 0 && getline(&line, &cap, fp) > 0) {
      size_t n = strlen(line) + 1;
      PetscCall(PetscMalloc1(n, &val));
      if (XYZKey(line, "spam_options", val, n)) {
        len   = (long long)strlen(val);
        *text = val;
      } else PetscCall(PetscFree(val));
    }
    free(line);
    if (fp) fclose(fp);
  } else if (!rank) {
    hid_t  f, a, type;
    htri_t has = 0;
    H5E_BEGIN_TRY
    {
      f = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT);
    }
    H5E_END_TRY;
    if (f >= 0) {
      PetscCallHDF5Return(has, H5Aexists, (f, "options"));
      if (has > 0) {
        PetscCallHDF5Return(a, H5Aopen, (f, "options", H5P_DEFAULT));
        PetscCallHDF5Return(type, H5Aget_type, (a));
        len = (long long)H5Tget_size(type);
        PetscCall(PetscMalloc1(len + 1, text));
        PetscCallHDF5(H5Aread, (a, type, *text));
        (*text)[len] = 0;
        PetscCallHDF5(H5Tclose, (type));
        PetscCallHDF5(H5Aclose, (a));
      }
      PetscCallHDF5(H5Fclose, (f));
    }
  }
  PetscCallMPI(MPI_Bcast(&len, 1, MPI_LONG_LONG, 0, comm));
  if (len < 0) PetscFunctionReturn(0); /* the readers say what is wrong with the file */
  if (rank) PetscCall(PetscMalloc1(len + 1, text));
  PetscCallMPI(MPI_Bcast(*text, (PetscMPIInt)(len + 1), MPI_CHAR, 0, comm));
  (void)opt;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamParticleFileRead(MPI_Comm comm, const char file[], PetscInt frame, PetscInt dim, const SpamRuleTable *rt, SpamParticleData **out, SpamParticleBox *box)
{
  PetscMPIInt    rank, size;
  size_t         len;
  PetscErrorCode ierr = 0;
  PetscInt       hasbox;
  PetscBool      h5, xyz;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscStrlen(file, &len));
  h5  = (PetscBool)(len > 3 && !strcmp(file + len - 3, ".h5"));
  xyz = (PetscBool)((len > 4 && !strcmp(file + len - 4, ".xyz")) || (len > 7 && !strcmp(file + len - 7, ".extxyz")));
  PetscCheck(h5 || xyz, comm, PETSC_ERR_ARG_WRONG, "-spam_particles_file %s: the formats are spam's HDF5 frames (.h5) and extended XYZ (.xyz, .extxyz)", file);
  *out = NULL;
  if (size == 1) { /* the reader's own message, straight */
    if (h5) PetscCall(ReadH5(file, frame, dim, out, box));
    else PetscCall(ReadXYZ(file, frame, dim, rt, out, box));
    PetscFunctionReturn(0);
  }
  if (!rank) ierr = h5 ? ReadH5(file, frame, dim, out, box) : ReadXYZ(file, frame, dim, rt, out, box);
  PetscCallMPI(MPI_Bcast(&ierr, 1, MPI_INT, 0, comm));
  PetscCheck(!ierr, comm, ierr, "Reading -spam_particles_file %s failed (rank 0's message above)", file);
  if (rank) PetscCall(SpamParticleDataCreate(dim, 0, out));
  hasbox = box->has;
  PetscCallMPI(MPI_Bcast(&hasbox, 1, MPIU_INT, 0, comm));
  box->has = (PetscBool)hasbox;
  PetscCallMPI(MPI_Bcast(box->lo, 3, MPIU_REAL, 0, comm));
  PetscCallMPI(MPI_Bcast(box->hi, 3, MPIU_REAL, 0, comm));
  PetscCallMPI(MPI_Bcast(box->periodic, 3, MPIU_BOOL, 0, comm));
  PetscCallMPI(MPI_Bcast(&box->has_time, 1, MPIU_BOOL, 0, comm));
  PetscCallMPI(MPI_Bcast(&box->time, 1, MPIU_REAL, 0, comm));
  PetscCallMPI(MPI_Bcast(&box->step, 1, MPIU_INT, 0, comm));
  PetscFunctionReturn(0);
}
