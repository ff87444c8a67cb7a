/* Verlet lists with a skin from a linked-cell sort of owned and ghost particles. Owned-owned pairs are
   kept once (j > i) and update both members; owned-ghost pairs update only the owned member (the
   ghost's owner computes the mirror pair), so nothing has to be summed back across ranks. */
#include <spam/impl/simimpl.h>
#include <string.h>

static PetscErrorCode ListPush(PetscInt **list, PetscInt *cap, PetscInt k, PetscInt value)
{
  PetscFunctionBegin;
  if (k >= *cap) {
    *cap = PetscMax(2 * *cap, 1024);
    PetscCall(PetscRealloc(sizeof(PetscInt) * (*cap), list));
  }
  (*list)[k] = value;
  PetscFunctionReturn(0);
}

/* floor(q) clamped to [0, n - 1], NaN to 0: a real that does not fit a PetscInt must not be cast (undefined) */
static inline PetscInt CellIndex(PetscReal q, PetscInt n)
{
  if (!(q >= 1.0)) return 0;
  if (q >= (PetscReal)(n - 1)) return n - 1;
  return (PetscInt)q;
}

/* Lists of the pairs closer than rlist into nb, from cells at least rlist wide. */
static PetscErrorCode BuildLists(SpamSim sim, SpamNeighbors *nb, PetscReal rlist)
{
  PetscInt         dim = sim->model.dim, nvar = sim->nvar, n = sim->nown, ntot = n + sim->halo.nghost;
  PetscReal        lo[SPAM_MAX_DIM], hi[SPAM_MAX_DIM], cw[SPAM_MAX_DIM], rl2   = rlist * rlist;
  PetscInt         nc[SPAM_MAX_DIM] = {1, 1, 1}, ncell = 1, *cell, *start, *perm;
  const PetscReal *x = sim->stage.rec;

  PetscFunctionBegin;
  for (PetscInt d = 0; d < dim; d++) {
    lo[d] = PETSC_MAX_REAL;
    hi[d] = PETSC_MIN_REAL;
  }
  for (PetscInt p = 0; p < ntot; p++)
    for (PetscInt d = 0; d < dim; d++) {
      lo[d] = PetscMin(lo[d], x[p * nvar + d]);
      hi[d] = PetscMax(hi[d], x[p * nvar + d]);
    }
  for (PetscInt d = 0; d < dim; d++) {
    if (ntot == 0) lo[d] = hi[d] = 0.0;
    nc[d] = CellIndex((hi[d] - lo[d]) / rlist, 8 * (ntot + 8) + 1); /* huge or NaN spreads: bounded before the cast */
    if (nc[d] < 1) nc[d] = 1;
    while (nc[d] > 1 && ncell * nc[d] > 8 * (ntot + 8)) nc[d]--; /* sparse or strung-out sets: bound the cell count */
    cw[d] = (hi[d] - lo[d]) / nc[d];
    if (cw[d] <= 0.0) cw[d] = 1.0;
    ncell *= nc[d];
  }
  PetscCall(PetscMalloc3(ntot, &cell, ncell + 1, &start, ntot, &perm));
  PetscCall(PetscArrayzero(start, ncell + 1));
  for (PetscInt p = 0; p < ntot; p++) {
    PetscInt c = 0;
    for (PetscInt d = dim - 1; d >= 0; d--) {
      PetscInt k = CellIndex((x[p * nvar + d] - lo[d]) / cw[d], nc[d]);
      c          = c * nc[d] + k;
    }
    cell[p] = c;
    start[c + 1]++;
  }
  for (PetscInt c = 0; c < ncell; c++) start[c + 1] += start[c];
  {
    PetscInt *fill;
    PetscCall(PetscMalloc1(ncell, &fill));
    PetscCall(PetscArraycpy(fill, start, ncell));
    for (PetscInt p = 0; p < ntot; p++) perm[fill[cell[p]]++] = p;
    PetscCall(PetscFree(fill));
  }

  nb->nown = n;
  PetscCall(PetscFree(nb->sym_start));
  PetscCall(PetscFree(nb->one_start));
  PetscCall(PetscMalloc1(n + 1, &nb->sym_start));
  PetscCall(PetscMalloc1(n + 1, &nb->one_start));
  nb->nsym = nb->none = 0;
  for (PetscInt i = 0; i < n; i++) {
    PetscInt ci[SPAM_MAX_DIM] = {0, 0, 0}, c = cell[i];
    for (PetscInt d = 0; d < dim; d++) {
      ci[d] = c % nc[d];
      c /= nc[d];
    }
    nb->sym_start[i] = nb->nsym;
    nb->one_start[i] = nb->none;
    for (PetscInt oz = (dim > 2 ? -1 : 0); oz <= (dim > 2 ? 1 : 0); oz++) {
      for (PetscInt oy = (dim > 1 ? -1 : 0); oy <= (dim > 1 ? 1 : 0); oy++) {
        for (PetscInt ox = -1; ox <= 1; ox++) {
          PetscInt  cc[3] = {ci[0] + ox, ci[1] + oy, ci[2] + oz}, cn = 0;
          PetscBool inside = PETSC_TRUE;
          for (PetscInt d = dim - 1; d >= 0; d--) {
            if (cc[d] < 0 || cc[d] >= nc[d]) inside = PETSC_FALSE;
            cn = cn * nc[d] + cc[d];
          }
          if (!inside) continue;
          for (PetscInt k = start[cn]; k < start[cn + 1]; k++) {
            PetscInt  j  = perm[k];
            PetscReal r2 = 0.0;
            if (j < n && j <= i) continue;
            for (PetscInt d = 0; d < dim; d++) {
              PetscReal dd = x[i * nvar + d] - x[j * nvar + d];
              r2 += dd * dd;
            }
            if (r2 >= rl2) continue;
            if (j < n) PetscCall(ListPush(&nb->sym_nbr, &nb->capsym, nb->nsym++, j));
            else PetscCall(ListPush(&nb->one_nbr, &nb->capone, nb->none++, j));
          }
        }
      }
    }
  }
  nb->sym_start[n] = nb->nsym;
  nb->one_start[n] = nb->none;
  PetscCall(PetscFree3(cell, start, perm));
  PetscFunctionReturn(0);
}

/* The lists of the bulk range (the passes' pairs) and, where a term reaches further (SpamTerm.range), the lists of
   that range: a list of its own, so that the bulk pairs are not slowed by the wider ones. */
PetscErrorCode SpamNeighborsBuild(SpamSim sim)
{
  SpamNeighbors *nb = &sim->lists.nbr;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_NeighborBuild, 0, 0, 0, 0));
  PetscCall(BuildLists(sim, nb, sim->lists.rlist));
  if (sim->model.rwide > sim->model.rcut) PetscCall(BuildLists(sim, &sim->lists.wide, sim->model.rwide + sim->lists.skin));
  /* room for the per-stage pair table */
  {
    SpamPairTable *pt   = &sim->stage.pairs;
    PetscInt       need = nb->nsym + nb->none;
    if (need > pt->cap) {
      PetscCall(SpamPairTableDestroy(pt));
      pt->cap = need + 16; /* the listed pairs bound those in range until the next build */
      PetscCall(PetscMalloc3(pt->cap, &pt->i, pt->cap, &pt->j, pt->cap, &pt->dwr));
    }
  }
  PetscCall(PetscLogEventEnd(SPAM_NeighborBuild, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Two particles at one point have no pair direction: the kernel's gradient and the potential's force there are
   0/0, a NaN a step later. Checked once at set-up over the listed pairs, so that the mistake is named. */
PetscErrorCode SpamNeighborsCheckCoincident(SpamSim sim)
{
  SpamNeighbors   *nb  = &sim->lists.nbr;
  PetscInt         dim = sim->model.dim, nvar = sim->nvar, *id;
  const PetscReal *x                 = sim->stage.rec;
  PetscInt64       loc[2]            = {PETSC_MAX_INT, -1}, glob[2];
  PetscReal        pos[SPAM_MAX_DIM] = {0, 0, 0}, gpos[SPAM_MAX_DIM];
  MPI_Comm         comm              = PetscObjectComm((PetscObject)sim);

  PetscFunctionBegin;
  PetscCall(DMSwarmGetField(sim->swarm, "id", NULL, NULL, (void **)&id));
  for (PetscInt i = 0; i < nb->nown && loc[1] < 0; i++) {
    for (PetscInt pass = 0; pass < 2; pass++) {
      const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
      for (PetscInt k = start[i]; k < start[i + 1]; k++) {
        PetscInt  j  = nbr[k];
        PetscReal r2 = 0.0;
        for (PetscInt d = 0; d < dim; d++) r2 += PetscSqr(x[i * nvar + d] - x[j * nvar + d]);
        if (r2 > 0.0) continue;
        loc[0] = id[i];
        loc[1] = j < nb->nown ? id[j] : PETSC_MAX_INT; /* a ghost's id is its owner's to know */
        for (PetscInt d = 0; d < dim; d++) pos[d] = x[i * nvar + d];
        break;
      }
      if (loc[1] >= 0) break;
    }
  }
  PetscCall(DMSwarmRestoreField(sim->swarm, "id", NULL, NULL, (void **)&id));
  glob[0] = loc[0];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, glob, 1, MPIU_INT64, MPI_MIN, comm));
  if (glob[0] == PETSC_MAX_INT) PetscFunctionReturn(0);
  /* the lowest id found names the error on every rank, with its position and partner from the rank that found it */
  if (loc[0] != glob[0]) {
    loc[1] = PETSC_MAX_INT;
    for (PetscInt d = 0; d < dim; d++) pos[d] = PETSC_MAX_REAL;
  }
  PetscCallMPI(MPI_Allreduce(&loc[1], &glob[1], 1, MPIU_INT64, MPI_MIN, comm));
  PetscCall(MPIU_Allreduce(pos, gpos, dim, MPIU_REAL, MPIU_MIN, comm));
  {
    char at[128] = "", with[64] = "a particle of another rank";
    for (PetscInt d = 0; d < dim; d++) PetscCall(PetscSNPrintf(at + strlen(at), sizeof(at) - strlen(at), "%s%g", d ? ", " : "", (double)gpos[d]));
    if (glob[1] != PETSC_MAX_INT) PetscCall(PetscSNPrintf(with, sizeof(with), "particle %" PetscInt64_FMT, glob[1]));
    SETERRQ(comm, PETSC_ERR_ARG_WRONG, "Particle %" PetscInt64_FMT " is at the same position (%s) as %s: coincident particles have no pair direction (a NaN); move one apart (-spam_particles_file, SpamSimSetParticles())", glob[0], at, with);
  }
}

PetscErrorCode SpamNeighborsDestroy(SpamNeighbors *nb)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(nb->sym_start));
  PetscCall(PetscFree(nb->sym_nbr));
  PetscCall(PetscFree(nb->one_start));
  PetscCall(PetscFree(nb->one_nbr));
  PetscCall(PetscFree(nb->xref));
  nb->capsym = nb->capone = nb->nsym = nb->none = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamPairTableDestroy(SpamPairTable *pt)
{
  PetscFunctionBegin;
  PetscCall(PetscFree3(pt->i, pt->j, pt->dwr));
  pt->cap = pt->npairs = pt->nsym = 0;
  PetscFunctionReturn(0);
}
