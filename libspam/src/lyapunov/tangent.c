/* The tangent RHS: the TS integrates [u, delta_1 .. delta_K] together. With -spam_lyapunov_jvp exact (the
   default) the base state's RHS first, then the linearised pair passes on its tables (jvp.c). With fd, for each
   vector a centred directional difference of the model's RHS,
     J(u) delta_k ~ (f(u + eps_k delta_k) - f(u - eps_k delta_k)) / (2 eps_k),  eps_k = fd_eps sqrt(1 + |u|) / |delta_k|
   (|u| over the particles' records x, v, e), on perturbed copies of the state; the base state's RHS comes last, so
   that the records, densities, pair table and stage scales the RHS leaves behind are the base state's. The
   perturbed evaluations read only the lists built for the base state. Components outside phase space (walls,
   an atom's e) get no rate and stay zero. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

/* The fd rates of the K vectors into ly->rate, and the base state's RHS into f, last. Collective. */
static PetscErrorCode DirectionalDifference(SpamSim sim, const PetscReal u[], PetscReal f[], PetscInt nloc)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamStage     *stage     = SpamSimStage(sim);
  SpamLyapunov   ly        = SpamSimLyapunov(sim);
  PetscReal     *norms, *gnorms;
  PetscInt       K = ly->K, nv = particles->nvar, bs = particles->nstate, off = ly->off, n = particles->nown;
  PetscLogDouble t0, t1;

  PetscFunctionBegin;
  PetscCall(PetscCalloc2(K + 1, &norms, K + 1, &gnorms));
  for (PetscInt p = 0; p < n; p++) {
    if (SpamModelTypeClass(model, stage->ptype[p]) == SPAM_TYPE_WALL) continue;
    for (PetscInt c = 0; c < nv; c++) norms[0] += u[p * bs + c] * u[p * bs + c];
    for (PetscInt k = 0; k < K; k++)
      for (PetscInt c = 0; c < nv; c++) norms[1 + k] += u[p * bs + off + k * nv + c] * u[p * bs + off + k * nv + c];
  }
  PetscCall(MPIU_Allreduce(norms, gnorms, K + 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(PetscArraycpy(ly->up, u, nloc));
  PetscCall(PetscTime(&t0));
  for (PetscInt k = 0; k < K; k++) {
    PetscReal eps;
    if (gnorms[1 + k] == 0.0) { /* the same on every rank */
      for (PetscInt p = 0; p < n; p++)
        for (PetscInt c = 0; c < nv; c++) ly->rate[(p * K + k) * nv + c] = 0.0;
      continue;
    }
    eps = ly->fd_eps * PetscSqrtReal(1.0 + PetscSqrtReal(gnorms[0])) / PetscSqrtReal(gnorms[1 + k]);
    for (PetscInt s = 0; s < 2; s++) {
      PetscReal sign = s ? -1.0 : 1.0;
      for (PetscInt p = 0; p < n; p++)
        for (PetscInt c = 0; c < nv; c++) ly->up[p * bs + c] = u[p * bs + c] + sign * eps * u[p * bs + off + k * nv + c];
      PetscCall(SpamPipelineRHS(sim, ly->up, s ? ly->fm : ly->fp));
    }
    for (PetscInt p = 0; p < n; p++)
      for (PetscInt c = 0; c < nv; c++) {
        PetscBool out                  = (PetscBool)(SpamModelTypeClass(model, stage->ptype[p]) == SPAM_TYPE_WALL || (SpamModelTypeClass(model, stage->ptype[p]) == SPAM_TYPE_ATOM && c == SPAM_E(model->dim)));
        ly->rate[(p * K + k) * nv + c] = out ? 0.0 : (ly->fp[p * bs + c] - ly->fm[p * bs + c]) / (2.0 * eps);
      }
    ly->jvp_evals += 2;
  }
  PetscCall(PetscTime(&t1));
  ly->jvp_seconds += (PetscReal)(t1 - t0);
  PetscCall(SpamPipelineRHS(sim, u, f)); /* the base state last */
  PetscCall(PetscFree2(norms, gnorms));
  PetscFunctionReturn(0);
}

/* The test hook -spam_lyapunov_jvp_check: the centred difference, then the exact product (the base state's RHS
   last in both, so f and the tables are the base state's); the largest relative difference over the vectors is
   kept. Collective. */
static PetscErrorCode CheckExact(SpamSim sim, const PetscReal u[], PetscReal f[], PetscInt nloc)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamLyapunov   ly        = SpamSimLyapunov(sim);
  PetscInt       K = ly->K, nv = particles->nvar, n = particles->nown;
  PetscReal     *fd, *loc, *glob;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(n * K * nv, &fd));
  PetscCall(PetscCalloc2(2 * K, &loc, 2 * K, &glob));
  PetscCall(DirectionalDifference(sim, u, f, nloc));
  PetscCall(PetscArraycpy(fd, ly->rate, n * K * nv));
  PetscCall(SpamLyapunovJVPExact(sim, u, ly->rate));
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = 0; k < K; k++)
      for (PetscInt c = 0; c < nv; c++) {
        PetscReal a = ly->rate[(p * K + k) * nv + c], b = fd[(p * K + k) * nv + c];
        loc[2 * k] += (a - b) * (a - b);
        loc[2 * k + 1] += a * a;
      }
  PetscCall(MPIU_Allreduce(loc, glob, 2 * K, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  for (PetscInt k = 0; k < K; k++)
    if (glob[2 * k + 1] > 0.0) ly->jvp_check_err = PetscMax(ly->jvp_check_err, PetscSqrtReal(glob[2 * k] / glob[2 * k + 1]));
  PetscCall(PetscFree2(loc, glob));
  PetscCall(PetscFree(fd));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLyapunovRHSFunction(TS ts, PetscReal t, Vec X, Vec F, void *ctx)
{
  SpamSim          sim       = (SpamSim)ctx;
  SpamParticles   *particles = SpamSimParticles(sim);
  SpamLyapunov     ly        = SpamSimLyapunov(sim);
  const PetscReal *u;
  PetscReal       *f;
  PetscInt         K = ly->K, nv = particles->nvar, bs = particles->nstate, off = ly->off, n = particles->nown, nloc;

  PetscFunctionBegin;
  (void)ts;
  (void)t;
  PetscCall(PetscLogEventBegin(SPAM_RHSEval, 0, 0, 0, 0));
  SpamPipelineCountRHS(sim);
  PetscCall(VecGetLocalSize(X, &nloc));
  if (ly->cap < nloc) {
    PetscCall(PetscFree4(ly->up, ly->fp, ly->fm, ly->rate));
    ly->cap = nloc + nloc / 4 + 1;
    PetscCall(PetscMalloc4(ly->cap, &ly->up, ly->cap, &ly->fp, ly->cap, &ly->fm, ly->cap, &ly->rate));
  }
  PetscCall(VecGetArrayRead(X, &u));
  PetscCall(VecGetArray(F, &f));
  if (ly->jvp == SPAM_LYAPUNOV_JVP_EXACT && ly->jvp_check) PetscCall(CheckExact(sim, u, f, nloc));
  else if (ly->jvp == SPAM_LYAPUNOV_JVP_EXACT) {
    PetscLogDouble t0, t1;
    PetscCall(SpamPipelineRHS(sim, u, f));
    PetscCall(PetscTime(&t0));
    PetscCall(SpamLyapunovJVPExact(sim, u, ly->rate));
    PetscCall(PetscTime(&t1));
    ly->jvp_seconds += (PetscReal)(t1 - t0);
  } else PetscCall(DirectionalDifference(sim, u, f, nloc));
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = 0; k < K; k++)
      for (PetscInt c = 0; c < nv; c++) f[p * bs + off + k * nv + c] = ly->rate[(p * K + k) * nv + c];
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(X, &u));
  PetscCall(PetscLogEventEnd(SPAM_RHSEval, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
