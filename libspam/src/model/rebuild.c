/* Re-neighbouring: migrate, rebuild ghosts and lists, re-borrow the TS state from the swarm.
   The state keeps unwrapped positions (continuous in time, as multistep integrators and tangent
   vectors need); the wrap into the box is a per-particle offset fixed between rebuilds. */
#include <spam/impl/simimpl.h>

/* floor(q) clamped to [0, n - 1], NaN to 0: a real that does not fit a PetscInt must not be cast (undefined) */
static inline PetscInt CellIndex(PetscReal q, PetscInt n)
{
  if (!(q >= 1.0)) return 0;
  if (q >= (PetscReal)(n - 1)) return n - 1;
  return (PetscInt)q;
}

/* Owned particles in cell order (cells of the list range over this rank's subdomain): neighbours then sit
   close in memory. A counting sort, then every per-particle swarm field permuted the same way. */
static PetscErrorCode SortByCell(SpamSim sim)
{
  PetscInt    n, bs, dim = sim->model.dim, nc[SPAM_MAX_DIM] = {1, 1, 1}, ncell = 1, *cell, *start, *perm, *ptype, *pid;
  PetscReal  *u, *ubuf;
  const char *ifields[3] = {"id", "type", "group"};

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sim->particles.swarm, &n));
  if (n < 2) PetscFunctionReturn(0);
  for (PetscInt d = 0; d < dim; d++) {
    nc[d] = PetscMax(1, CellIndex((sim->particles.sub_hi[d] - sim->particles.sub_lo[d]) / sim->lists.rhalo, 1000001));
    ncell *= nc[d];
  }
  PetscCall(PetscMalloc3(n, &cell, ncell + 1 + sim->particles.ncarrier, &start, n, &perm));
  PetscCall(PetscArrayzero(start, ncell + 1 + sim->particles.ncarrier));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "type", NULL, NULL, (void **)&ptype));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "id", NULL, NULL, (void **)&pid));
  for (PetscInt p = 0; p < n; p++) {
    PetscInt c = 0;
    if (ptype[p] == SPAM_TYPE_CARRIER) { /* the records of the global slots stay after the particles, in id order (-1, -2, ...): migration may have reordered them */
      cell[p] = ncell + (-1 - pid[p]);
      start[cell[p] + 1]++;
      continue;
    }
    for (PetscInt d = dim - 1; d >= 0; d--) {
      PetscReal x = u[p * bs + d], w = sim->particles.sub_hi[d] - sim->particles.sub_lo[d];
      PetscInt  k;
      if (sim->particles.periodic[d]) x -= sim->particles.L[d] * PetscFloorReal((x - sim->particles.box_lo[d]) / sim->particles.L[d]);
      k = CellIndex((x - sim->particles.sub_lo[d]) / w * nc[d], nc[d]);
      c = c * nc[d] + k;
    }
    cell[p] = c;
    start[c + 1]++;
  }
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "id", NULL, NULL, (void **)&pid));
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "type", NULL, NULL, (void **)&ptype));
  for (PetscInt c = 0; c < ncell + sim->particles.ncarrier; c++) start[c + 1] += start[c];
  for (PetscInt p = 0; p < n; p++) perm[start[cell[p]]++] = p; /* perm[new] = old */
  PetscCall(PetscMalloc1(n * bs, &ubuf));
  for (PetscInt q = 0; q < n; q++) PetscCall(PetscArraycpy(&ubuf[q * bs], &u[perm[q] * bs], bs));
  PetscCall(PetscArraycpy(u, ubuf, n * bs));
  PetscCall(PetscFree(ubuf));
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "u", &bs, NULL, (void **)&u));
  for (PetscInt f = 0; f < 3; f++) {
    PetscInt *a, *abuf;
    PetscCall(DMSwarmGetField(sim->particles.swarm, ifields[f], NULL, NULL, (void **)&a));
    PetscCall(PetscMalloc1(n, &abuf));
    for (PetscInt q = 0; q < n; q++) abuf[q] = a[perm[q]];
    PetscCall(PetscArraycpy(a, abuf, n));
    PetscCall(PetscFree(abuf));
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, ifields[f], NULL, NULL, (void **)&a));
  }
  PetscCall(PetscFree3(cell, start, perm));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamRebuild(SpamSim sim)
{
  PetscInt   n, bs, dim = sim->model.dim;
  PetscReal *u;
  PetscInt  *type, *group;
  PetscBool  first = sim->X ? PETSC_FALSE : PETSC_TRUE;

  PetscFunctionBegin;
  if (sim->X) PetscCall(DMSwarmDestroyGlobalVectorFromField(sim->particles.swarm, "u", &sim->X));
  PetscCall(SpamMigrate(sim));
  PetscCall(SortByCell(sim));
  PetscCall(DMSwarmGetLocalSize(sim->particles.swarm, &n));
  n -= sim->particles.ncarrier_local; /* the records of the global slots: last on rank 0, after the particles */
  sim->particles.nown = n;
  sim->layout.nlocal  = n;
  PetscCall(SpamWorkGrow(sim, n));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "group", NULL, NULL, (void **)&group));
  PetscCall(SpamWorkLoadOwned(sim, n, bs, u, type, group));
  PetscCall(SpamNeighborsSetReference(&sim->lists.nbr, n, dim, bs, u));
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "group", NULL, NULL, (void **)&group));
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(SpamPipelineLoadOwned(sim, u));
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(SpamHaloBuild(sim));
  PetscCall(SpamHaloRefreshRecords(sim, sim->stage.rec));
  PetscCall(SpamNeighborsBuild(sim));

  PetscCall(DMSwarmCreateGlobalVectorFromField(sim->particles.swarm, "u", &sim->X));
  /* The TS is reset at every rebuild, resized or not: adaptive schemes then choose the same steps whatever
     the number of ranks (a reset forgets the adaptor's history). The decision must be global anyway, since
     PETSc objects take their message tags in creation order. */
  if (!first) {
    DM tsdm;
    PetscCall(TSReset(sim->ts));
    PetscCall(TSGetDM(sim->ts, &tsdm));
    PetscCall(DMClearGlobalVectors(tsdm));
  }
  PetscCall(TSSetSolution(sim->ts, sim->X));
  PetscCall(TSRestartStep(sim->ts)); /* particles may have been reordered: no first-same-as-last reuse */
  sim->needs_rebuild = PETSC_FALSE;
  sim->layout.generation++;
  sim->rebuilds++;
  PetscFunctionReturn(0);
}

/* After each step: whether some stage went past half the skin (the step must be redone after a rebuild),
   and whether the next step, at the present speeds, would; also the step's largest jump, for the skin's
   shrinking; collective. */
PetscErrorCode SpamCheckDisplacement(SpamSim sim, PetscBool *redo)
{
  PetscInt         n = sim->particles.nown, dim = sim->model.dim, bs = sim->particles.nstate;
  const PetscReal *x;
  PetscReal        loc[4] = {0.0, 0.0, sim->list_overrun ? 1.0 : 0.0, 0.0}, glob[4], dt;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(sim->X, &x));
  for (PetscInt p = 0; p < n; p++) {
    PetscReal d2 = 0.0, v2 = 0.0, j2 = 0.0;
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal dd = x[p * bs + d] - sim->lists.nbr.xref[p * dim + d], vv = x[p * bs + dim + d], jj = x[p * bs + d] - sim->uprev[p * bs + d];
      d2 += dd * dd;
      v2 += vv * vv;
      j2 += jj * jj;
    }
    loc[0] = PetscMax(loc[0], d2);
    loc[1] = PetscMax(loc[1], v2);
    loc[3] = PetscMax(loc[3], j2);
  }
  PetscCall(VecRestoreArrayRead(sim->X, &x));
  PetscCall(MPIU_Allreduce(loc, glob, 4, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sim)));
  glob[0] = PetscSqrtReal(glob[0]);
  glob[1] = PetscSqrtReal(glob[1]);
  PetscCall(TSGetTimeStep(sim->ts, &dt));
  sim->list_overrun    = PETSC_FALSE;
  sim->lists.skin_jump = PetscMax(sim->lists.skin_jump, PetscSqrtReal(glob[3]));
  *redo                = (PetscBool)(glob[2] > 0.0);
  if (*redo || glob[0] + glob[1] * dt > 0.5 * sim->lists.skin) sim->needs_rebuild = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static PetscErrorCode SkinSet(SpamSim sim, PetscReal skin, PetscInt step)
{
  PetscInt k;

  PetscFunctionBegin;
  sim->lists.skin       = skin;
  sim->lists.rlist      = sim->model.rcut + skin;
  sim->lists.rhalo      = PetscMax(sim->model.rcut, sim->model.rwide) + skin;
  sim->lists.skin_max   = PetscMax(sim->lists.skin_max, skin);
  sim->needs_rebuild    = PETSC_TRUE;
  sim->lists.skin_quiet = 0;
  sim->lists.skin_jump  = 0.0;
  sim->lists.skin_changes++;
  /* the history keeps the first changes and the last one */
  k                            = PetscMin(sim->lists.skin_nhist, (PetscInt)(sizeof(sim->lists.skin_hist) / sizeof(sim->lists.skin_hist[0])) - 1);
  sim->lists.skin_hist_step[k] = step;
  sim->lists.skin_hist[k]      = skin;
  sim->lists.skin_nhist        = k + 1;
  PetscFunctionReturn(0);
}

/* The state vector borrowed from the swarm. */
PetscErrorCode SpamRebuildDestroy(SpamSim sim)
{
  PetscFunctionBegin;
  if (sim->X) PetscCall(DMSwarmDestroyGlobalVectorFromField(sim->particles.swarm, "u", &sim->X));
  PetscFunctionReturn(0);
}

/* -spam_skin, inside the simulation's options block: 0.2 h unless given. */
PetscErrorCode SpamSkinSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  PetscBool flg;

  PetscFunctionBegin;
  PetscCall(PetscOptionsReal("-spam_skin", "Verlet-list skin (default 0.2 h)", "SpamSimSetFromOptions", sim->lists.skin > 0 ? sim->lists.skin : 0.2 * sim->model.h, &sim->lists.skin, &flg));
  if (!flg && sim->lists.skin <= 0.0) sim->lists.skin = 0.2 * sim->model.h;
  PetscFunctionReturn(0);
}

/* The largest skin the halo allows: the list range must not exceed a subdomain's width in the directions that
   exchange ghosts (periodic, or split between ranks); collective. */
PetscErrorCode SpamSkinSetUp(SpamSim sim)
{
  PetscReal w = PETSC_MAX_REAL, gw, Lmax = 0.0;

  PetscFunctionBegin;
  for (PetscInt d = 0; d < sim->model.dim; d++) {
    if (sim->particles.periodic[d] || sim->particles.proc_grid[d] > 1) w = PetscMin(w, sim->particles.sub_hi[d] - sim->particles.sub_lo[d]);
    Lmax = PetscMax(Lmax, sim->particles.L[d]);
  }
  PetscCall(MPIU_Allreduce(&w, &gw, 1, MPIU_REAL, MPIU_MIN, PetscObjectComm((PetscObject)sim)));
  if (gw == PETSC_MAX_REAL) gw = sim->model.rcut + Lmax; /* walls all round on one rank: a list past the box gains nothing */
  sim->lists.skin_start        = sim->lists.skin;
  sim->lists.skin_max          = sim->lists.skin;
  sim->lists.skin_bound        = PetscMax(gw - sim->model.rcut, sim->lists.skin);
  sim->lists.skin_changes      = 0;
  sim->lists.skin_quiet        = 0;
  sim->lists.skin_jump         = 0.0;
  sim->lists.skin_nhist        = 1;
  sim->lists.skin_hist[0]      = sim->lists.skin;
  sim->lists.skin_hist_step[0] = 0;
  PetscFunctionReturn(0);
}

/* A fixed step that jumped past half the skin right after a rebuild: double the skin (at most to skin_bound) so
   that the step can be redone; grown is false when the skin is already as large as the halo allows. */
PetscErrorCode SpamSkinGrow(SpamSim sim, PetscInt step, PetscBool *grown)
{
  PetscReal skin = PetscMin(2.0 * sim->lists.skin, sim->lists.skin_bound);

  PetscFunctionBegin;
  *grown = (PetscBool)(skin > sim->lists.skin * (1.0 + 1e-12));
  if (*grown) PetscCall(SkinSet(sim, skin, step));
  PetscFunctionReturn(0);
}

/* After an accepted step: a grown skin is halved again (not below -spam_skin) once 200 steps have gone by whose
   largest jump is below an eighth of it, a quarter of the halved skin's half: the longer lists then only cost. */
PetscErrorCode SpamSkinAfterStep(SpamSim sim, PetscInt step)
{
  PetscFunctionBegin;
  if (sim->lists.skin <= sim->lists.skin_start) PetscFunctionReturn(0);
  if (++sim->lists.skin_quiet < 200) PetscFunctionReturn(0);
  if (sim->lists.skin_jump < 0.125 * sim->lists.skin) PetscCall(SkinSet(sim, PetscMax(0.5 * sim->lists.skin, sim->lists.skin_start), step));
  sim->lists.skin_quiet = 0;
  sim->lists.skin_jump  = 0.0;
  PetscFunctionReturn(0);
}

/* The skin's record in a checkpoint, SPAM_SKIN_NREC reals: the skin, its start, bound, maximum and jump, its changes,
   quiet steps and history length, then the history's steps and skins. */
void SpamSkinSave(const SpamLists *l, PetscReal rec[])
{
  rec[0] = l->skin;
  rec[1] = l->skin_start;
  rec[2] = l->skin_bound;
  rec[3] = l->skin_max;
  rec[4] = l->skin_jump;
  rec[5] = (PetscReal)l->skin_changes;
  rec[6] = (PetscReal)l->skin_quiet;
  rec[7] = (PetscReal)l->skin_nhist;
  for (PetscInt k = 0; k < 8; k++) {
    rec[8 + k]  = (PetscReal)l->skin_hist_step[k];
    rec[16 + k] = l->skin_hist[k];
  }
}

/* The skin as a checkpoint left it; restarted on another number of ranks (same_ranks false), within what these
   subdomains allow (the bound of this decomposition). */
PetscErrorCode SpamSkinLoad(SpamSim sim, const PetscReal rec[], PetscBool same_ranks)
{
  SpamLists *l = &sim->lists;

  PetscFunctionBegin;
  l->skin_start   = rec[1];
  l->skin_max     = rec[3];
  l->skin_jump    = rec[4];
  l->skin_changes = (PetscInt)rec[5];
  l->skin_quiet   = (PetscInt)rec[6];
  l->skin_nhist   = PetscMin(8, (PetscInt)rec[7]);
  for (PetscInt k = 0; k < 8; k++) {
    l->skin_hist_step[k] = (PetscInt)rec[8 + k];
    l->skin_hist[k]      = rec[16 + k];
  }
  if (same_ranks) l->skin_bound = rec[2];
  l->skin  = PetscMin(rec[0], l->skin_bound);
  l->rlist = sim->model.rcut + l->skin;
  l->rhalo = PetscMax(sim->model.rcut, sim->model.rwide) + l->skin;
  PetscFunctionReturn(0);
}
