/* Sweeps whose destinations are points, not particles (smoothed fields on grid nodes): each point gathers the
   particles of a stage within the weight function's range through linked cells (pairs/cells.c, as the Verlet
   lists are built), and knows nothing of ranks: the sequencer gives it the points this rank owns and a stage with ghosts. */
#include "kinds.h"

/* rho(X) = sum_j m_j w(|X - x_j|) and the momentum density sum_j m_j v_j w(|X - x_j|) at npts points (stride dim),
   over the stage's records, owned and ghosts. mom may be NULL. */
PetscErrorCode SpamPairsSweepPoints(const SpamModel *model, const SpamStage *st, PetscInt npts, const PetscReal pts[], PetscReal rho[], PetscReal mom[])
{
  const PetscInt   dim = model->dim, nvar = 2 * dim + 1, ntot = st->nown + st->nghost;
  const PetscReal *x = st->rec;
  SpamCells        cells;

  PetscFunctionBegin;
  PetscCall(SpamCellsBuild(dim, nvar, x, ntot, model->h, &cells));
  for (PetscInt g = 0; g < npts; g++) {
    const PetscReal *X = &pts[g * dim];
    PetscInt         stencil[27], ns = SpamCellStencil(&cells, SpamCellOf(&cells, X), stencil);
    PetscReal        r_g = 0.0, m_g[SPAM_MAX_DIM] = {0, 0, 0};
    for (PetscInt s = 0; s < ns; s++)
      for (PetscInt k = cells.start[stencil[s]]; k < cells.start[stencil[s] + 1]; k++) {
        PetscInt  j  = cells.perm[k];
        PetscReal r2 = 0.0, w, dw, mw;
        for (PetscInt d = 0; d < dim; d++) r2 += PetscSqr(X[d] - x[j * nvar + d]);
        SpamKernelEvaluate(model->kernel, PetscSqrtReal(r2), &w, &dw);
        if (w == 0.0) continue;
        mw = model->type_mass[st->ptype[j]] * w;
        r_g += mw;
        for (PetscInt d = 0; d < dim; d++) m_g[d] += mw * x[j * nvar + SPAM_V(dim) + d];
      }
    rho[g] = r_g;
    if (mom)
      for (PetscInt d = 0; d < dim; d++) mom[g * dim + d] = m_g[d];
  }
  PetscCall(SpamCellsDestroy(&cells));
  PetscFunctionReturn(0);
}
