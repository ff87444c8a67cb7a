/* pairs/: Verlet lists from linked cells, the pair table of a stage, the pair loops of the passes (which compute
   and never communicate) and the observers' sweeps. */
#ifndef SPAM_PAIRSIMPL_H
#define SPAM_PAIRSIMPL_H

#include <spam/types.h>

/* Verlet lists with a skin, built from the positions at the last rebuild. */
typedef struct {
  PetscInt   nown;                /* owned count at build */
  PetscInt  *sym_start, *sym_nbr; /* owned-owned pairs, j > i: both members updated */
  PetscInt  *one_start, *one_nbr; /* owned-ghost pairs: only the owned member updated */
  PetscInt   nsym, none, capsym, capone;
  PetscReal *xref; /* owned state positions at build */
} SpamNeighbors;

/* Points sorted into cells at least a width wide (pairs/cells.c): cell[p] of each point, the points of cell k at
   perm[start[k]] .. perm[start[k + 1] - 1]; the cells x fastest. */
typedef struct {
  PetscInt  dim, nc[3], ncell;
  PetscReal lo[3], cw[3];
  PetscInt *cell, *start, *perm;
} SpamCells;

/* floor(q) clamped to [0, n - 1], NaN to 0: a real that does not fit a PetscInt must not be cast (undefined) */
static inline PetscInt SpamCellIndex(PetscReal q, PetscInt n)
{
  if (!(q >= 1.0)) return 0;
  if (q >= (PetscReal)(n - 1)) return n - 1;
  return (PetscInt)q;
}

/* The cell of a position (clamped into the grid). */
static inline PetscInt SpamCellOf(const SpamCells *c, const PetscReal X[])
{
  PetscInt k = 0;
  for (PetscInt d = c->dim - 1; d >= 0; d--) k = k * c->nc[d] + SpamCellIndex((X[d] - c->lo[d]) / c->cw[d], c->nc[d]);
  return k;
}

/* The cells next to cell k and k itself (3^dim at most, fewer at the grid's edges), z slowest, x fastest, into
   nbr[]; returns their count. */
static inline PetscInt SpamCellStencil(const SpamCells *c, PetscInt k, PetscInt nbr[27])
{
  const PetscInt dim   = c->dim;
  PetscInt       ci[3] = {0, 0, 0}, n = 0;

  for (PetscInt d = 0; d < dim; d++) {
    ci[d] = k % c->nc[d];
    k /= c->nc[d];
  }
  for (PetscInt oz = (dim > 2 ? -1 : 0); oz <= (dim > 2 ? 1 : 0); oz++)
    for (PetscInt oy = (dim > 1 ? -1 : 0); oy <= (dim > 1 ? 1 : 0); oy++)
      for (PetscInt ox = -1; ox <= 1; ox++) {
        PetscInt  cc[3] = {ci[0] + ox, ci[1] + oy, ci[2] + oz}, cn = 0;
        PetscBool inside = PETSC_TRUE;
        for (PetscInt d = dim - 1; d >= 0; d--) {
          if (cc[d] < 0 || cc[d] >= c->nc[d]) inside = PETSC_FALSE;
          cn = cn * c->nc[d] + cc[d];
        }
        if (inside) nbr[n++] = cn;
      }
  return n;
}

PETSC_INTERN PetscErrorCode SpamCellsBuild(PetscInt, PetscInt, const PetscReal[], PetscInt, PetscReal, SpamCells *);
PETSC_INTERN PetscErrorCode SpamCellsDestroy(SpamCells *);

/* The Verlet lists of a run and their skin: the lists of the bulk range (rlist = rcut + skin) and, where a term
   reaches further, those of its range; the ghosts reach rhalo (the widest range + skin). The skin adapts only where
   a fixed step would otherwise stop: grown after a jump past half of it right after a rebuild (up to skin_bound,
   what the subdomains allow), shrunk back towards skin_start once it is wasteful. */
struct _n_SpamLists {
  SpamNeighbors nbr, wide;
  PetscReal     skin, rlist, rhalo;
  PetscReal     skin_start, skin_bound, skin_max, skin_jump;
  PetscInt      skin_changes, skin_quiet, skin_nhist;
  PetscInt      skin_hist_step[8];
  PetscReal     skin_hist[8];
};

/* The pairs within interaction range at the current stage, with their geometry. */
typedef struct {
  PetscInt   npairs, nsym, cap; /* the first nsym pairs are owned-owned */
  PetscInt  *i, *j;
  PetscReal *dwr; /* w'(r)/r (w goes into the density sums; r_i - r_j is taken again from the records) */
} SpamPairTable;

/* A pair's exchange for the flux observers: members i, j (their records xi, xj), weight 1 or 1/2 (a pair with a
   ghost, seen from both sides), force F on i from j, power from j to i, and the pair potential (md pairs). */
typedef PetscErrorCode (*SpamPairVisit)(void *, PetscInt, PetscInt, PetscReal, const PetscReal[], const PetscReal[], const PetscReal[], PetscReal, PetscReal);

PETSC_INTERN PetscErrorCode SpamNeighborsBuild(SpamSim);
PETSC_INTERN PetscErrorCode SpamNeighborsCheckCoincident(SpamSim);
PETSC_INTERN PetscErrorCode SpamNeighborsSetReference(SpamNeighbors *, PetscInt, PetscInt, PetscInt, const PetscReal[]);
PETSC_INTERN PetscErrorCode SpamNeighborsDestroy(SpamNeighbors *);
PETSC_INTERN PetscErrorCode SpamPairTableDestroy(SpamPairTable *);

#endif
