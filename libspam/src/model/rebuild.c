/* Re-neighbouring: migrate, rebuild ghosts and lists, re-borrow the TS state from the swarm.
   The state keeps unwrapped positions (continuous in time, as multistep integrators and tangent
   vectors need); the wrap into the box is a per-particle offset fixed between rebuilds. */
#include <spam/impl/simimpl.h>

/* Owned particles in cell order (cells of the list range over this rank's subdomain): neighbours then sit
   close in memory. A counting sort, then every per-particle swarm field permuted the same way. */
static PetscErrorCode SortByCell(SpamSim sim)
{
  PetscInt    n, bs, dim = sim->dim, nc[SPAM_MAX_DIM] = {1, 1, 1}, ncell = 1, *cell, *start, *perm, *ptype, *pid;
  PetscReal  *u, *ubuf;
  const char *ifields[3] = {"id", "type", "group"};

  PetscFunctionBegin;
  PetscCall(DMSwarmGetLocalSize(sim->swarm, &n));
  if (n < 2) PetscFunctionReturn(0);
  for (PetscInt d = 0; d < dim; d++) {
    nc[d] = PetscMax(1, (PetscInt)((sim->sub_hi[d] - sim->sub_lo[d]) / sim->rlist));
    ncell *= nc[d];
  }
  PetscCall(PetscMalloc3(n, &cell, ncell + 1 + sim->ncarrier, &start, n, &perm));
  PetscCall(PetscArrayzero(start, ncell + 1 + sim->ncarrier));
  PetscCall(DMSwarmGetField(sim->swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(DMSwarmGetField(sim->swarm, "type", NULL, NULL, (void **)&ptype));
  PetscCall(DMSwarmGetField(sim->swarm, "id", NULL, NULL, (void **)&pid));
  for (PetscInt p = 0; p < n; p++) {
    PetscInt c = 0;
    if (ptype[p] == SPAM_TYPE_CARRIER) { /* the records of the global slots stay after the particles, in id order (-1, -2, ...): migration may have reordered them */
      cell[p] = ncell + (-1 - pid[p]);
      start[cell[p] + 1]++;
      continue;
    }
    for (PetscInt d = dim - 1; d >= 0; d--) {
      PetscReal x = u[p * bs + d], w = sim->sub_hi[d] - sim->sub_lo[d];
      PetscInt  k;
      if (sim->periodic[d]) x -= sim->L[d] * PetscFloorReal((x - sim->box_lo[d]) / sim->L[d]);
      k = (PetscInt)PetscFloorReal((x - sim->sub_lo[d]) / w * nc[d]);
      c = c * nc[d] + PetscMin(PetscMax(k, 0), nc[d] - 1);
    }
    cell[p] = c;
    start[c + 1]++;
  }
  PetscCall(DMSwarmRestoreField(sim->swarm, "id", NULL, NULL, (void **)&pid));
  PetscCall(DMSwarmRestoreField(sim->swarm, "type", NULL, NULL, (void **)&ptype));
  for (PetscInt c = 0; c < ncell + sim->ncarrier; c++) start[c + 1] += start[c];
  for (PetscInt p = 0; p < n; p++) perm[start[cell[p]]++] = p; /* perm[new] = old */
  PetscCall(PetscMalloc1(n * bs, &ubuf));
  for (PetscInt q = 0; q < n; q++) PetscCall(PetscArraycpy(&ubuf[q * bs], &u[perm[q] * bs], bs));
  PetscCall(PetscArraycpy(u, ubuf, n * bs));
  PetscCall(PetscFree(ubuf));
  PetscCall(DMSwarmRestoreField(sim->swarm, "u", &bs, NULL, (void **)&u));
  for (PetscInt f = 0; f < 3; f++) {
    PetscInt *a, *abuf;
    PetscCall(DMSwarmGetField(sim->swarm, ifields[f], NULL, NULL, (void **)&a));
    PetscCall(PetscMalloc1(n, &abuf));
    for (PetscInt q = 0; q < n; q++) abuf[q] = a[perm[q]];
    PetscCall(PetscArraycpy(a, abuf, n));
    PetscCall(PetscFree(abuf));
    PetscCall(DMSwarmRestoreField(sim->swarm, ifields[f], NULL, NULL, (void **)&a));
  }
  PetscCall(PetscFree3(cell, start, perm));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamRebuild(SpamSim sim)
{
  PetscInt   n, bs, dim = sim->dim;
  PetscReal *u;
  PetscInt  *type, *group;
  PetscBool  first = sim->X ? PETSC_FALSE : PETSC_TRUE;

  PetscFunctionBegin;
  if (sim->X) PetscCall(DMSwarmDestroyGlobalVectorFromField(sim->swarm, "u", &sim->X));
  PetscCall(SpamMigrate(sim));
  PetscCall(SortByCell(sim));
  PetscCall(DMSwarmGetLocalSize(sim->swarm, &n));
  n -= sim->ncarrier_local; /* the records of the global slots: last on rank 0, after the particles */
  sim->nown          = n;
  sim->layout.nlocal = n;
  PetscCall(SpamWorkGrow(sim, n));
  PetscCall(PetscFree(sim->nbr.xref));
  PetscCall(PetscMalloc1(n * dim + 1, &sim->nbr.xref));
  PetscCall(DMSwarmGetField(sim->swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(DMSwarmGetField(sim->swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(DMSwarmGetField(sim->swarm, "group", NULL, NULL, (void **)&group));
  for (PetscInt p = 0; p < n; p++) {
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal x = u[p * bs + d], off = 0.0;
      if (sim->periodic[d]) off = -sim->L[d] * PetscFloorReal((x - sim->box_lo[d]) / sim->L[d]);
      sim->offset[p * dim + d]   = off;
      sim->nbr.xref[p * dim + d] = x;
    }
    sim->ptype[p]  = type[p];
    sim->pgroup[p] = group[p];
  }
  PetscCall(DMSwarmRestoreField(sim->swarm, "group", NULL, NULL, (void **)&group));
  PetscCall(DMSwarmRestoreField(sim->swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(SpamPipelineLoadOwned(sim, u));
  PetscCall(DMSwarmRestoreField(sim->swarm, "u", &bs, NULL, (void **)&u));
  PetscCall(SpamHaloBuild(sim));
  PetscCall(SpamHaloRefreshRecords(sim, sim->rec));
  PetscCall(SpamNeighborsBuild(sim));

  PetscCall(DMSwarmCreateGlobalVectorFromField(sim->swarm, "u", &sim->X));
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
   and whether the next step, at the present speeds, would; collective. */
PetscErrorCode SpamCheckDisplacement(SpamSim sim, PetscBool *redo)
{
  PetscInt         n = sim->nown, dim = sim->dim, bs = sim->nstate;
  const PetscReal *x;
  PetscReal        loc[3] = {0.0, 0.0, sim->list_overrun ? 1.0 : 0.0}, glob[3], dt;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(sim->X, &x));
  for (PetscInt p = 0; p < n; p++) {
    PetscReal d2 = 0.0, v2 = 0.0;
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal dd = x[p * bs + d] - sim->nbr.xref[p * dim + d], vv = x[p * bs + dim + d];
      d2 += dd * dd;
      v2 += vv * vv;
    }
    loc[0] = PetscMax(loc[0], d2);
    loc[1] = PetscMax(loc[1], v2);
  }
  PetscCall(VecRestoreArrayRead(sim->X, &x));
  PetscCall(MPIU_Allreduce(loc, glob, 3, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sim)));
  glob[0] = PetscSqrtReal(glob[0]);
  glob[1] = PetscSqrtReal(glob[1]);
  PetscCall(TSGetTimeStep(sim->ts, &dt));
  sim->list_overrun = PETSC_FALSE;
  *redo             = (PetscBool)(glob[2] > 0.0);
  if (*redo || glob[0] + glob[1] * dt > 0.5 * sim->skin) sim->needs_rebuild = PETSC_TRUE;
  PetscFunctionReturn(0);
}
