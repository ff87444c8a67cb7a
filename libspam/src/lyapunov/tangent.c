/* The tangent RHS: the TS integrates [u, delta_1 .. delta_K] together. For each vector a centred directional
   difference of the model's RHS,
     J(u) delta_k ~ (f(u + eps_k delta_k) - f(u - eps_k delta_k)) / (2 eps_k),  eps_k = fd_eps sqrt(1 + |u|) / |delta_k|
   (|u| over the particles' records x, v, e), on perturbed copies of the state; the base state's RHS comes last, so
   that the records, densities, pair table and stage scales the RHS leaves behind are the base state's. The
   perturbed evaluations read only the lists built for the base state. Components outside phase space (walls,
   an atom's e) get no rate and stay zero. */
#include <spam/impl/simimpl.h>

PetscErrorCode SpamLyapunovRHSFunction(TS ts, PetscReal t, Vec X, Vec F, void *ctx)
{
  SpamSim          sim = (SpamSim)ctx;
  SpamLyapunov     ly  = sim->lyap;
  const PetscReal *u;
  PetscReal       *f, *norms, *gnorms;
  PetscInt         K = ly->K, nv = sim->nvar, bs = sim->nstate, off = ly->off, n = sim->nown, nloc;

  PetscFunctionBegin;
  (void)ts;
  (void)t;
  PetscCall(PetscLogEventBegin(SPAM_RHSEval, 0, 0, 0, 0));
  sim->rhs_evals++;
  PetscCall(VecGetLocalSize(X, &nloc));
  if (ly->cap < nloc) {
    PetscCall(PetscFree4(ly->up, ly->fp, ly->fm, ly->rate));
    ly->cap = nloc + nloc / 4 + 1;
    PetscCall(PetscMalloc4(ly->cap, &ly->up, ly->cap, &ly->fp, ly->cap, &ly->fm, ly->cap, &ly->rate));
  }
  PetscCall(VecGetArrayRead(X, &u));
  PetscCall(VecGetArray(F, &f));
  PetscCall(PetscCalloc2(K + 1, &norms, K + 1, &gnorms));
  for (PetscInt p = 0; p < n; p++) {
    if (SpamTypeClass(sim, sim->ptype[p]) == SPAM_TYPE_WALL) continue;
    for (PetscInt c = 0; c < nv; c++) norms[0] += u[p * bs + c] * u[p * bs + c];
    for (PetscInt k = 0; k < K; k++)
      for (PetscInt c = 0; c < nv; c++) norms[1 + k] += u[p * bs + off + k * nv + c] * u[p * bs + off + k * nv + c];
  }
  PetscCall(MPIU_Allreduce(norms, gnorms, K + 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(PetscArraycpy(ly->up, u, nloc));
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
        PetscBool out                  = (PetscBool)(SpamTypeClass(sim, sim->ptype[p]) == SPAM_TYPE_WALL || (SpamTypeClass(sim, sim->ptype[p]) == SPAM_TYPE_ATOM && c == SPAM_E(sim->dim)));
        ly->rate[(p * K + k) * nv + c] = out ? 0.0 : (ly->fp[p * bs + c] - ly->fm[p * bs + c]) / (2.0 * eps);
      }
    ly->jvp_evals += 2;
  }
  PetscCall(PetscFree2(norms, gnorms));
  PetscCall(SpamPipelineRHS(sim, u, f)); /* the base state last */
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = 0; k < K; k++)
      for (PetscInt c = 0; c < nv; c++) f[p * bs + off + k * nv + c] = ly->rate[(p * K + k) * nv + c];
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(X, &u));
  PetscCall(PetscLogEventEnd(SPAM_RHSEval, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
