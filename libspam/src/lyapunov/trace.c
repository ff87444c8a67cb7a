/* The phase-space compression tr J (the divergence of the flow), per particle, from the equations and
   independently of the tangent vectors: one sweep over the Verlet lists on the observer's records at a state.

   dx_i/dt = v_i has no diagonal; the inviscid forces depend on positions (rho) and e, not on v_i; de_i/dt
   depends on e_i through P_i(rho_i, e_i) (continuum.h); with viscosity and conduction (transport.h) dv_i/dt
   depends on v_i through the velocity gradients of i and of its neighbours, de_i/dt on e_i through the
   temperature gradients (T(rho, e)); MD forces depend on positions alone. Walls contribute as partners (their
   gradients and stresses read the fluid's v and T) and have no components of their own: their state is
   prescribed. -spam_lyapunov_trace_check compares the sweep with a centred difference of the RHS, component by
   component, at the start. */
#include <spam/impl/simimpl.h>
#include "../pairs/kinds.h"

/* Why the sweep cannot form tr J for this run (empty: it can): the terms it knows by name. */
PetscErrorCode SpamLyapunovTraceAvailable(SpamSim sim, char why[], size_t len)
{
  PetscFunctionBegin;
  why[0] = 0;
  if (sim->model.has_atoms && sim->model.has_fluid) {
    PetscCall(PetscStrncpy(why, "a hybrid of atoms and smoothed particles (the atom-fluid pair rates have no trace here)", len));
    PetscFunctionReturn(0);
  }
  for (PetscInt t = 0; t < sim->model.nterms; t++) {
    PetscBool known = PETSC_FALSE;
    /* euler, md, gravity and walls: no v-dependence beyond the Euler form; transport: done below */
    for (PetscInt k = 0; k < 5 && !known; k++) PetscCall(PetscStrcmp(sim->model.terms[t]->name, (const char *[]){"euler", "gravity", "md", "walls", "transport"}[k], &known));
    if (!known) {
      PetscCall(PetscSNPrintf(why, len, "the term %s provides no trace of its Jacobian", sim->model.terms[t]->name));
      PetscFunctionReturn(0);
    }
  }
  PetscFunctionReturn(0);
}

/* tr J at the state u: each owned particle's diagonal sum into tr[] (may be NULL), the global sum into *total.
   Collective. */
PetscErrorCode SpamLyapunovTrace(SpamSim sim, const PetscReal u[], PetscReal tr[], PetscReal *total)
{
  SpamNeighbors   *nb  = &sim->lists.nbr;
  const PetscInt   dim = sim->model.dim, nvar = sim->nvar, n = sim->nown;
  const PetscInt  *type = sim->stage.ptype;
  const PetscReal *x, *rho;
  const PetscBool  transport = sim->model.transport;
  PetscReal        loc = 0.0, *A, *G, *S, *D, cv = SpamIactTransportTraceCoefficient(dim, sim->model.transport_params->eta, sim->model.transport_params->eta_v);

  PetscFunctionBegin;
  *total = 0.0;
  if (tr)
    for (PetscInt p = 0; p < n; p++) tr[p] = 0.0;
  if (!sim->model.has_fluid) PetscFunctionReturn(0); /* MD: forces of the positions alone, tr J = 0 */
  PetscCall(SpamPipelineObserveDensityHalo(sim, u));
  x   = sim->obs.rec;
  rho = sim->obs.rho;
  PetscCall(PetscCalloc4(n * dim, &A, n * dim, &G, n, &S, n, &D));
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    for (PetscInt i = 0; i < n; i++)
      for (PetscInt q = start[i]; q < start[i + 1]; q++) {
        PetscInt  j = nbr[q], ti = type[i], tj            = type[j];
        PetscReal dx[SPAM_MAX_DIM], dxm[SPAM_MAX_DIM], r2 = 0.0, w, dw, dwr, mi, mj, rhoij;
        PetscBool rates, grad;
        SpamPairKindTraceParts(&sim->model, type, i, j, &rates, &grad);
        if (!rates && !grad) continue;
        for (PetscInt d = 0; d < dim; d++) {
          dx[d]  = x[i * nvar + d] - x[j * nvar + d];
          dxm[d] = -dx[d];
          r2 += dx[d] * dx[d];
        }
        SpamKernelEvaluateClamped(sim->model.kernel, PetscSqrtReal(r2), &w, &dw); /* zero out of range */
        if (dw == 0.0) continue;
        dwr = dw / PetscSqrtReal(r2);
        mi  = sim->model.mass_typed ? sim->model.type_mass[ti] : sim->model.mass;
        mj  = sim->model.mass_typed ? sim->model.type_mass[tj] : sim->model.mass;
        if (rates) {
          PetscReal e = SpamIactEulerTraceE(dim, 1.0, dx, dwr, &x[i * nvar + SPAM_V(dim)], &x[j * nvar + SPAM_V(dim)]);
          D[i] += mj * e;
          if (!pass) D[j] += mi * e;
        }
        if (!transport) continue;
        /* A over the gradient pairs, G over the rate pairs, the neighbour term where j's gradient enters i's
           rates (both; the default rules give every continuum pair both) */
        rhoij = SpamIactPairDensity(sim->model.transport_params->rho_mean, rho[i], rho[j]);
        for (PetscInt side = 0; side < (pass ? 1 : 2); side++) {
          PetscInt  a                = side ? j : i;
          PetscReal Ap[SPAM_MAX_DIM] = {0}, Gp[SPAM_MAX_DIM] = {0};
          PetscReal nbt = side ? SpamIactTransportTracePair(dim, mj, mi, dxm, dwr, rhoij, rho[i], Ap, Gp) : SpamIactTransportTracePair(dim, mi, mj, dx, dwr, rhoij, rho[j], Ap, Gp);
          for (PetscInt d = 0; d < dim; d++) {
            if (grad) A[a * dim + d] += Ap[d];
            if (rates) G[a * dim + d] += Gp[d];
          }
          if (grad && rates) S[a] += nbt;
        }
      }
  }
  for (PetscInt i = 0; i < n; i++) {
    PetscReal e = x[i * nvar + SPAM_E(dim)], dPdrho, dPde, dTdrho, dTde, t, ag = 0.0;
    if (SpamTypeClass(sim, type[i]) != SPAM_TYPE_FLUID) continue;
    sim->model.eos->derivatives(sim->model.eos, rho[i], e, &dPdrho, &dPde, &dTdrho, &dTde);
    t = 0.5 * dPde / (rho[i] * rho[i]) * D[i];
    if (transport) {
      for (PetscInt d = 0; d < dim; d++) ag += A[i * dim + d] * G[i * dim + d];
      t += (cv + sim->model.transport_params->kappa * dTde) * (ag / (rho[i] * rho[i]) + S[i]);
    }
    if (tr) tr[i] = t;
    loc += t;
  }
  PetscCall(PetscFree4(A, G, S, D));
  PetscCall(MPIU_Allreduce(&loc, total, 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscFunctionReturn(0);
}

/* The sweep against a centred difference of the RHS, sum over the particle's components c of
   (f_c(u + h e_c) - f_c(u - h e_c)) / 2h with h = 1e-5 (1 + |u_c|), at the state u; on one rank. The largest
   difference and the largest |tr_i| become figures. The base state's RHS is evaluated last. */
PetscErrorCode SpamLyapunovTraceCheck(SpamSim sim, PetscReal u[])
{
  const PetscInt n = sim->nown, nv = sim->nvar, bs = sim->nstate;
  PetscReal     *tr, *fp, *fm, total, err = 0.0, scale = 0.0, fdsum = 0.0;
  PetscInt       nloc;

  PetscFunctionBegin; /* one rank: SpamLyapunovSetUp checked */
  PetscCall(VecGetLocalSize(sim->X, &nloc));
  PetscCall(PetscMalloc3(n, &tr, nloc, &fp, nloc, &fm));
  PetscCall(SpamLyapunovTrace(sim, u, tr, &total));
  for (PetscInt p = 0; p < n; p++) {
    PetscReal fd = 0.0;
    if (SpamTypeClass(sim, sim->stage.ptype[p]) != SPAM_TYPE_FLUID) continue;
    for (PetscInt c = 0; c < nv; c++) {
      PetscReal u0 = u[p * bs + c], h = 1e-5 * (1.0 + PetscAbsReal(u0));
      u[p * bs + c] = u0 + h;
      PetscCall(SpamPipelineRHS(sim, u, fp));
      u[p * bs + c] = u0 - h;
      PetscCall(SpamPipelineRHS(sim, u, fm));
      u[p * bs + c] = u0;
      fd += (fp[p * bs + c] - fm[p * bs + c]) / (2.0 * h);
    }
    err   = PetscMax(err, PetscAbsReal(fd - tr[p]));
    scale = PetscMax(scale, PetscAbsReal(tr[p]));
    fdsum += fd;
  }
  PetscCall(SpamPipelineRHS(sim, u, fp)); /* the base state last */
  PetscCall(SpamSimSetFigure(sim, "lyapunov_trace_check_err", err));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_trace_check_scale", scale));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_trace_check_total", total));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_trace_check_total_fd", fdsum));
  PetscCall(PetscFree3(tr, fp, fm));
  PetscFunctionReturn(0);
}
