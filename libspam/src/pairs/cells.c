/* Linked cells: a counting sort of points (the records of owned particles and ghosts) into cells at least a given
   width wide over their bounding box, the cell count bounded by the number of points. The Verlet lists
   (neighbors.c) and the sweeps whose destinations are points (points.c) both search through them. */
#include <spam/impl/pairsimpl.h>

PetscErrorCode SpamCellsBuild(PetscInt dim, PetscInt nvar, const PetscReal x[], PetscInt ntot, PetscReal width, SpamCells *c)
{
  PetscReal hi[3];
  PetscInt *fill;

  PetscFunctionBegin;
  c->dim   = dim;
  c->ncell = 1;
  for (PetscInt d = 0; d < 3; d++) {
    c->nc[d] = 1;
    c->lo[d] = PETSC_MAX_REAL;
    hi[d]    = PETSC_MIN_REAL;
    c->cw[d] = 1.0;
  }
  for (PetscInt p = 0; p < ntot; p++)
    for (PetscInt d = 0; d < dim; d++) {
      c->lo[d] = PetscMin(c->lo[d], x[p * nvar + d]);
      hi[d]    = PetscMax(hi[d], x[p * nvar + d]);
    }
  for (PetscInt d = 0; d < dim; d++) {
    if (ntot == 0) c->lo[d] = hi[d] = 0.0;
    c->nc[d] = SpamCellIndex((hi[d] - c->lo[d]) / width, 8 * (ntot + 8) + 1); /* huge or NaN spreads: bounded before the cast */
    if (c->nc[d] < 1) c->nc[d] = 1;
    while (c->nc[d] > 1 && c->ncell * c->nc[d] > 8 * (ntot + 8)) c->nc[d]--; /* sparse or strung-out sets: bound the cell count */
    c->cw[d] = (hi[d] - c->lo[d]) / c->nc[d];
    if (c->cw[d] <= 0.0) c->cw[d] = 1.0;
    c->ncell *= c->nc[d];
  }
  PetscCall(PetscMalloc3(ntot, &c->cell, c->ncell + 1, &c->start, ntot, &c->perm));
  PetscCall(PetscArrayzero(c->start, c->ncell + 1));
  for (PetscInt p = 0; p < ntot; p++) {
    c->cell[p] = SpamCellOf(c, &x[p * nvar]);
    c->start[c->cell[p] + 1]++;
  }
  for (PetscInt k = 0; k < c->ncell; k++) c->start[k + 1] += c->start[k];
  PetscCall(PetscMalloc1(c->ncell, &fill));
  PetscCall(PetscArraycpy(fill, c->start, c->ncell));
  for (PetscInt p = 0; p < ntot; p++) c->perm[fill[c->cell[p]]++] = p;
  PetscCall(PetscFree(fill));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamCellsDestroy(SpamCells *c)
{
  PetscFunctionBegin;
  PetscCall(PetscFree3(c->cell, c->start, c->perm));
  PetscFunctionReturn(0);
}
