/* Verlet lists with a skin from a linked-cell sort of owned and ghost particles. Owned-owned pairs are
   kept once (j > i) and update both members; owned-ghost pairs update only the owned member (the
   ghost's owner computes the mirror pair), so nothing has to be summed back across ranks. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>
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

/* Lists of the pairs closer than rlist into nb, from cells at least rlist wide. */
static PetscErrorCode BuildLists(SpamSim sim, SpamNeighbors *nb, PetscReal rlist)
{
  SpamParticles   *particles = SpamSimParticles(sim);
  SpamModel       *model     = SpamSimModel(sim);
  SpamStage       *stage     = SpamSimStage(sim);
  PetscInt         nvar = particles->nvar, n = particles->nown, ntot = n + particles->halo.nghost;
  PetscReal        rl2 = rlist * rlist;
  const PetscReal *x   = stage->rec;
  SpamCells        cells;

  PetscFunctionBegin;
  PetscCall(SpamCellsBuild(model->dim, nvar, x, ntot, rlist, &cells));
  nb->nown = n;
  PetscCall(PetscFree(nb->sym_start));
  PetscCall(PetscFree(nb->one_start));
  PetscCall(PetscMalloc1(n + 1, &nb->sym_start));
  PetscCall(PetscMalloc1(n + 1, &nb->one_start));
  nb->nsym = nb->none = 0;
  for (PetscInt i = 0; i < n; i++) {
    PetscInt stencil[27], ns = SpamCellStencil(&cells, cells.cell[i], stencil);
    nb->sym_start[i] = nb->nsym;
    nb->one_start[i] = nb->none;
    for (PetscInt s = 0; s < ns; s++)
      for (PetscInt k = cells.start[stencil[s]]; k < cells.start[stencil[s] + 1]; k++) {
        PetscInt  j  = cells.perm[k];
        PetscReal r2 = 0.0;
        if (j < n && j <= i) continue;
        for (PetscInt d = 0; d < model->dim; d++) {
          PetscReal dd = x[i * nvar + d] - x[j * nvar + d];
          r2 += dd * dd;
        }
        if (r2 >= rl2) continue;
        if (j < n) PetscCall(ListPush(&nb->sym_nbr, &nb->capsym, nb->nsym++, j));
        else PetscCall(ListPush(&nb->one_nbr, &nb->capone, nb->none++, j));
      }
  }
  nb->sym_start[n] = nb->nsym;
  nb->one_start[n] = nb->none;
  PetscCall(SpamCellsDestroy(&cells));
  PetscFunctionReturn(0);
}

/* The lists of the bulk range (the passes' pairs) and, where a term reaches further (SpamTerm.range), the lists of
   that range: a list of its own, so that the bulk pairs are not slowed by the wider ones. */
PetscErrorCode SpamNeighborsBuild(SpamSim sim)
{
  SpamModel     *model = SpamSimModel(sim);
  SpamStage     *stage = SpamSimStage(sim);
  SpamLists     *lists = SpamSimLists(sim);
  SpamNeighbors *nb    = &lists->nbr;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_NeighborBuild, 0, 0, 0, 0));
  PetscCall(BuildLists(sim, nb, lists->rlist));
  if (model->rwide > model->rcut) PetscCall(BuildLists(sim, &lists->wide, model->rwide + lists->skin));
  /* room for the per-stage pair table */
  {
    SpamPairTable *pt   = &stage->pairs;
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
  SpamParticles   *particles = SpamSimParticles(sim);
  SpamModel       *model     = SpamSimModel(sim);
  SpamStage       *stage     = SpamSimStage(sim);
  SpamLists       *lists     = SpamSimLists(sim);
  SpamNeighbors   *nb        = &lists->nbr;
  PetscInt         dim = model->dim, nvar = particles->nvar, *id;
  const PetscReal *x                 = stage->rec;
  PetscInt64       loc[2]            = {PETSC_MAX_INT, -1}, glob[2];
  PetscReal        pos[SPAM_MAX_DIM] = {0, 0, 0}, gpos[SPAM_MAX_DIM];
  MPI_Comm         comm              = PetscObjectComm((PetscObject)sim);

  PetscFunctionBegin;
  PetscCall(DMSwarmGetField(particles->swarm, "id", NULL, NULL, (void **)&id));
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
  PetscCall(DMSwarmRestoreField(particles->swarm, "id", NULL, NULL, (void **)&id));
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

/* The owned particles' state positions at a build (u of stride bs): the displacement check's reference. */
PetscErrorCode SpamNeighborsSetReference(SpamNeighbors *nb, PetscInt n, PetscInt dim, PetscInt bs, const PetscReal u[])
{
  PetscFunctionBegin;
  PetscCall(PetscFree(nb->xref));
  PetscCall(PetscMalloc1(n * dim + 1, &nb->xref));
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt d = 0; d < dim; d++) nb->xref[p * dim + d] = u[p * bs + d];
  PetscFunctionReturn(0);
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
