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
  PetscReal loc = 0.0;

  PetscFunctionBegin;
  *total = 0.0;
  if (tr)
    for (PetscInt p = 0; p < sim->particles.nown; p++) tr[p] = 0.0;
  if (!sim->model.has_fluid) PetscFunctionReturn(0); /* MD: forces of the positions alone, tr J = 0 */
  PetscCall(SpamPipelineObserveDensityHalo(sim, u));
  PetscCall(SpamPairsSweepTrace(&sim->model, &sim->obs.stage, sim->obs.rho, tr, &loc));
  PetscCall(MPIU_Allreduce(&loc, total, 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscFunctionReturn(0);
}

/* The sweep against a centred difference of the RHS, sum over the particle's components c of
   (f_c(u + h e_c) - f_c(u - h e_c)) / 2h with h = 1e-5 (1 + |u_c|), at the state u; on one rank. The largest
   difference and the largest |tr_i| become figures. The base state's RHS is evaluated last. */
PetscErrorCode SpamLyapunovTraceCheck(SpamSim sim, PetscReal u[])
{
  const PetscInt n = sim->particles.nown, nv = sim->particles.nvar, bs = sim->particles.nstate;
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
