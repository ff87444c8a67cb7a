/* Sweeps whose destinations are points, not particles (smoothed fields on grid nodes): each point gathers the
   particles of a stage within the weight function's range through cells of its own, as the passes gather pairs,
   and knows nothing of ranks: the sequencer gives it the points this rank owns and a stage with ghosts. */
#include "kinds.h"

/* floor(q) clamped to [0, n - 1] (NaN to 0) */
static inline PetscInt PointCell(PetscReal q, PetscInt n)
{
  if (!(q >= 1.0)) return 0;
  if (q >= (PetscReal)(n - 1)) return n - 1;
  return (PetscInt)q;
}

/* rho(X) = sum_j m_j w(|X - x_j|) and the momentum density sum_j m_j v_j w(|X - x_j|) at npts points (stride dim),
   over the stage's records, owned and ghosts. mom may be NULL. */
PetscErrorCode SpamPairsSweepPoints(const SpamModel *model, const SpamStage *st, PetscInt npts, const PetscReal pts[], PetscReal rho[], PetscReal mom[])
{
  const PetscInt   dim = model->dim, nvar = 2 * dim + 1, ntot = st->nown + st->nghost;
  const PetscReal *x = st->rec, h = model->h;
  PetscReal        lo[SPAM_MAX_DIM], hi[SPAM_MAX_DIM], cw[SPAM_MAX_DIM];
  PetscInt         nc[SPAM_MAX_DIM] = {1, 1, 1}, ncell = 1, *start, *perm, *cell;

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
  for (PetscInt d = 0; d < dim; d++) { /* cells at least h wide, at most a few per particle */
    if (ntot == 0) lo[d] = hi[d] = 0.0;
    nc[d] = PetscMax(1, PointCell((hi[d] - lo[d]) / h, 8 * (ntot + 8) + 1));
    while (nc[d] > 1 && ncell * nc[d] > 8 * (ntot + 8)) nc[d]--;
    cw[d] = (hi[d] - lo[d]) / nc[d];
    if (cw[d] <= 0.0) cw[d] = 1.0;
    ncell *= nc[d];
  }
  PetscCall(PetscCalloc3(ncell + 1, &start, ntot, &perm, ntot, &cell));
  for (PetscInt p = 0; p < ntot; p++) {
    PetscInt c = 0;
    for (PetscInt d = dim - 1; d >= 0; d--) c = c * nc[d] + PointCell((x[p * nvar + d] - lo[d]) / cw[d], nc[d]);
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
  for (PetscInt g = 0; g < npts; g++) {
    const PetscReal *X                = &pts[g * dim];
    PetscInt         ci[SPAM_MAX_DIM] = {0, 0, 0};
    PetscReal        r_g = 0.0, m_g[SPAM_MAX_DIM] = {0, 0, 0};
    for (PetscInt d = 0; d < dim; d++) ci[d] = PointCell((X[d] - lo[d]) / cw[d], nc[d]);
    for (PetscInt oz = (dim > 2 ? -1 : 0); oz <= (dim > 2 ? 1 : 0); oz++)
      for (PetscInt oy = (dim > 1 ? -1 : 0); oy <= (dim > 1 ? 1 : 0); oy++)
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
            PetscReal r2 = 0.0, w, dw, mw;
            for (PetscInt d = 0; d < dim; d++) r2 += PetscSqr(X[d] - x[j * nvar + d]);
            SpamKernelEvaluate(model->kernel, PetscSqrtReal(r2), &w, &dw);
            if (w == 0.0) continue;
            mw = model->type_mass[st->ptype[j]] * w;
            r_g += mw;
            for (PetscInt d = 0; d < dim; d++) m_g[d] += mw * x[j * nvar + SPAM_V(dim) + d];
          }
        }
    rho[g] = r_g;
    if (mom)
      for (PetscInt d = 0; d < dim; d++) mom[g * dim + d] = m_g[d];
  }
  PetscCall(PetscFree3(start, perm, cell));
  PetscFunctionReturn(0);
}
