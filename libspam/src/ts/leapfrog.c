/* -ts_type leapfrog: Stoermer's leapfrog (seed section 2) in its velocity, kick-drift-kick form,

     v_{1/2} = v_0 + dt/2 a(x_0),   x_1 = x_0 + dt v_{1/2},   v_1 = v_{1/2} + dt/2 a(x_1),

   second order, time-reversible and symplectic for the motion of MD atoms and of smoothed particles whose
   pressure depends on density alone (-spam_eos isentropic). The first-order part of the state (the specific
   internal energy e, the wall ledgers, any further slots) follows the trapezoid rule

     e_1 = e_0 + dt/2 (de_0 + de_1),

   with de_1 taken at (x_1, v_1). RHS evaluations per step: 1 for pure MD (the rates of a(x_1) are the next
   step's a(x_0), first same as last); 2 with smoothed particles or ledgers, whose rates de depend on the
   velocities: a(x_1) first, then the rates at (x_1, v_1), which also serve as the next step's start. After a
   restart (ts->steprestart: every re-neighbouring, which may reorder particles) the start is evaluated again,
   one evaluation more. Fixed step only.

   -ts_leapfrog_extrapolate: for forces that depend on velocities or e as well (an energy-dependent pressure,
   viscosity, conduction), the scheme of LAMMPS's fix sph. The end rates are taken once, at x_1 with the
   velocities and first-order slots extrapolated by a full Euler step,

     a_1, de_1 = rates(x_1, v_0 + dt a_0, e_0 + dt de_0),   v_1 = v_0 + dt/2 (a_0 + a_1),   e_1 = e_0 + dt/2 (de_0 + de_1),

   and serve as the next step's start. The extrapolation is off by O(dt^2), so the rates by O(dt^2) and each
   step by O(dt^3): second order, one RHS evaluation per step, but neither symplectic nor reversible (the
   energy error is O(dt^2) and may drift). Without the option such scenes are refused. */
#include <spam/impl/layoutimpl.h>
#include <petsc/private/tsimpl.h>

typedef struct {
  Vec        Y, F0, F1;   /* stage state; rates at the start and at the end of the step */
  PetscBool  fsal;        /* F0 holds the rates at ts->vec_sol */
  PetscBool  extrapolate; /* -ts_leapfrog_extrapolate: one evaluation at extrapolated v and e */
  PetscInt64 evals, steps, restarts;
} TS_Leapfrog;

static PetscErrorCode LeapfrogRHS(TS ts, PetscReal t, Vec Y, Vec F, PetscInt stage)
{
  TS_Leapfrog *lf = (TS_Leapfrog *)ts->data;

  PetscFunctionBegin;
  PetscCall(TSPreStage(ts, t));
  PetscCall(TSPostStage(ts, t, stage, &Y));
  PetscCall(TSComputeRHSFunction(ts, t, Y, F));
  lf->evals++;
  PetscFunctionReturn(0);
}

/* Y is the new state; the end's rates are the next start's. */
static PetscErrorCode FinishStep(TS ts, TS_Leapfrog *lf)
{
  Vec tmp = lf->F0;

  PetscFunctionBegin;
  PetscCall(VecCopy(lf->Y, ts->vec_sol));
  lf->F0   = lf->F1;
  lf->F1   = tmp;
  lf->fsal = PETSC_TRUE;
  lf->steps++;
  ts->ptime += ts->time_step;
  PetscFunctionReturn(0);
}

/* Y[k] = X[k] + dt/2 (F0[k] + F1[k]) for the slots k >= k0 of every particle. */
static PetscErrorCode Trapezoid(TS ts, TS_Leapfrog *lf, PetscInt n, PetscInt bs, PetscInt k0)
{
  PetscReal        dt = ts->time_step, *y;
  const PetscReal *x, *f0, *f1;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(ts->vec_sol, &x));
  PetscCall(VecGetArrayRead(lf->F0, &f0));
  PetscCall(VecGetArrayRead(lf->F1, &f1));
  PetscCall(VecGetArray(lf->Y, &y));
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt k = k0; k < bs; k++) y[p * bs + k] = x[p * bs + k] + 0.5 * dt * (f0[p * bs + k] + f1[p * bs + k]);
  PetscCall(VecRestoreArray(lf->Y, &y));
  PetscCall(VecRestoreArrayRead(lf->F1, &f1));
  PetscCall(VecRestoreArrayRead(lf->F0, &f0));
  PetscCall(VecRestoreArrayRead(ts->vec_sol, &x));
  PetscFunctionReturn(0);
}

/* The step of -ts_leapfrog_extrapolate, after the start's rates are in F0. */
static PetscErrorCode StepExtrapolated(TS ts, TS_Leapfrog *lf, const SpamLayout *L)
{
  Vec              X  = ts->vec_sol;
  PetscReal        dt = ts->time_step, t1 = ts->ptime + ts->time_step, *y;
  const PetscReal *x, *f0;
  PetscInt         dim = L->dim, bs = L->nstate, n = L->nlocal;

  PetscFunctionBegin;
  /* drift with the half-kicked velocities; velocities and first-order slots extrapolated to the end */
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArrayRead(lf->F0, &f0));
  PetscCall(VecGetArray(lf->Y, &y));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *xp = &x[p * bs], *fp = &f0[p * bs];
    PetscReal       *yp = &y[p * bs];
    for (PetscInt d = 0; d < dim; d++) {
      yp[SPAM_X(dim) + d] = xp[SPAM_X(dim) + d] + dt * (xp[SPAM_V(dim) + d] + 0.5 * dt * fp[SPAM_V(dim) + d]);
      yp[SPAM_V(dim) + d] = xp[SPAM_V(dim) + d] + dt * fp[SPAM_V(dim) + d];
    }
    for (PetscInt k = 2 * dim; k < bs; k++) yp[k] = xp[k] + dt * fp[k];
  }
  PetscCall(VecRestoreArray(lf->Y, &y));
  PetscCall(VecRestoreArrayRead(lf->F0, &f0));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(LeapfrogRHS(ts, t1, lf->Y, lf->F1, 0));

  PetscCall(Trapezoid(ts, lf, n, bs, SPAM_V(dim))); /* everything but the positions */
  PetscCall(FinishStep(ts, lf));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSStep_Leapfrog(TS ts)
{
  TS_Leapfrog     *lf = (TS_Leapfrog *)ts->data;
  SpamLayout      *L;
  Vec              X  = ts->vec_sol;
  PetscReal        dt = ts->time_step, t0 = ts->ptime, t1 = ts->ptime + ts->time_step, *y;
  const PetscReal *x, *f0, *f1;
  PetscInt         dim, bs, n;
  PetscBool        vrates;

  PetscFunctionBegin;
  PetscCall(SpamTSGetLayout(ts, &L));
  dim    = L->dim;
  bs     = L->nstate;
  n      = L->nlocal;
  vrates = L->velocity_rates; /* some first-order rate depends on the velocities */
  if (ts->steprestart || !lf->fsal) {
    if (lf->steps) lf->restarts++;
    PetscCall(TSComputeRHSFunction(ts, t0, X, lf->F0));
    lf->evals++;
  }
  if (lf->extrapolate) {
    PetscCall(StepExtrapolated(ts, lf, L));
    PetscFunctionReturn(0);
  }
  /* kick, drift */
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArrayRead(lf->F0, &f0));
  PetscCall(VecGetArray(lf->Y, &y));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *xp = &x[p * bs], *fp = &f0[p * bs];
    PetscReal       *yp = &y[p * bs];
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal vh        = xp[SPAM_V(dim) + d] + 0.5 * dt * fp[SPAM_V(dim) + d];
      yp[SPAM_X(dim) + d] = xp[SPAM_X(dim) + d] + dt * vh;
      yp[SPAM_V(dim) + d] = vh;
    }
    for (PetscInt k = 2 * dim; k < bs; k++) yp[k] = xp[k]; /* a(x_1) does not depend on them */
  }
  PetscCall(VecRestoreArray(lf->Y, &y));
  PetscCall(VecRestoreArrayRead(lf->F0, &f0));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(LeapfrogRHS(ts, t1, lf->Y, lf->F1, 0));

  /* kick */
  PetscCall(VecGetArrayRead(lf->F1, &f1));
  PetscCall(VecGetArray(lf->Y, &y));
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt d = 0; d < dim; d++) y[p * bs + SPAM_V(dim) + d] += 0.5 * dt * f1[p * bs + SPAM_V(dim) + d];
  PetscCall(VecRestoreArray(lf->Y, &y));
  PetscCall(VecRestoreArrayRead(lf->F1, &f1));
  if (vrates) PetscCall(LeapfrogRHS(ts, t1, lf->Y, lf->F1, 1)); /* de at (x_1, v_1) */

  PetscCall(Trapezoid(ts, lf, n, bs, 2 * dim)); /* e, the ledgers and any further first-order slots */
  PetscCall(FinishStep(ts, lf));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSSetUp_Leapfrog(TS ts)
{
  TS_Leapfrog *lf = (TS_Leapfrog *)ts->data;
  SpamLayout  *L;

  PetscFunctionBegin;
  PetscCall(TSCheckImplicitTerm(ts));
  PetscCall(SpamTSGetLayout(ts, &L));
  PetscCall(SpamTSCheckParticleSlots(ts, L));
  if (lf->extrapolate) PetscCall(SpamTSCheckFixedStep(ts));
  else PetscCall(SpamTSCheckPositionForces(ts, L, ", or -ts_leapfrog_extrapolate (second order, one evaluation a step, not symplectic)"));
  PetscCall(TSAdaptCandidatesClear(ts->adapt));
  PetscCall(VecDuplicate(ts->vec_sol, &lf->Y));
  PetscCall(VecDuplicate(ts->vec_sol, &lf->F0));
  PetscCall(VecDuplicate(ts->vec_sol, &lf->F1));
  lf->fsal = PETSC_FALSE;
  PetscFunctionReturn(0);
}

static PetscErrorCode TSSetFromOptions_Leapfrog(TS ts, PetscOptionItems *PetscOptionsObject)
{
  TS_Leapfrog *lf = (TS_Leapfrog *)ts->data;

  PetscFunctionBegin;
  PetscOptionsHeadBegin(PetscOptionsObject, "Leapfrog options");
  PetscCall(PetscOptionsBool("-ts_leapfrog_extrapolate", "End rates at extrapolated velocities and e (velocity- or energy-dependent forces; fix sph's scheme)", "TSLEAPFROG", lf->extrapolate, &lf->extrapolate, NULL));
  PetscOptionsHeadEnd();
  PetscFunctionReturn(0);
}

static PetscErrorCode TSReset_Leapfrog(TS ts)
{
  TS_Leapfrog *lf = (TS_Leapfrog *)ts->data;

  PetscFunctionBegin;
  PetscCall(VecDestroy(&lf->Y));
  PetscCall(VecDestroy(&lf->F0));
  PetscCall(VecDestroy(&lf->F1));
  lf->fsal = PETSC_FALSE;
  PetscFunctionReturn(0);
}

static PetscErrorCode TSDestroy_Leapfrog(TS ts)
{
  PetscFunctionBegin;
  PetscCall(TSReset_Leapfrog(ts));
  PetscCall(PetscFree(ts->data));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSView_Leapfrog(TS ts, PetscViewer viewer)
{
  TS_Leapfrog *lf = (TS_Leapfrog *)ts->data;
  PetscBool    isascii;

  PetscFunctionBegin;
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &isascii));
  if (!isascii) PetscFunctionReturn(0);
  if (lf->extrapolate) {
    PetscCall(PetscViewerASCIIPrintf(viewer, "  Leapfrog with extrapolated end rates (-ts_leapfrog_extrapolate): second order, not symplectic; fixed step\n"));
    PetscCall(PetscViewerASCIIPrintf(viewer, "  RHS evaluations per step: 1, +1 after each restart\n"));
  } else {
    PetscCall(PetscViewerASCIIPrintf(viewer, "  Stoermer leapfrog, kick-drift-kick; e and ledgers by the trapezoid rule; fixed step\n"));
    PetscCall(PetscViewerASCIIPrintf(viewer, "  RHS evaluations per step: 1 (MD), 2 with smoothed particles or ledgers, +1 after each restart\n"));
  }
  PetscCall(PetscViewerASCIIPrintf(viewer, "  so far: %lld steps, %lld RHS evaluations, %lld restarts\n", (long long)lf->steps, (long long)lf->evals, (long long)lf->restarts));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTSCreate_Leapfrog(TS ts)
{
  TS_Leapfrog *lf;

  PetscFunctionBegin;
  PetscCall(PetscNew(&lf));
  ts->data                = (void *)lf;
  ts->ops->setup          = TSSetUp_Leapfrog;
  ts->ops->step           = TSStep_Leapfrog;
  ts->ops->reset          = TSReset_Leapfrog;
  ts->ops->destroy        = TSDestroy_Leapfrog;
  ts->ops->view           = TSView_Leapfrog;
  ts->ops->setfromoptions = TSSetFromOptions_Leapfrog;
  ts->usessnes            = PETSC_FALSE;
  ts->default_adapt_type  = TSADAPTNONE;
  PetscFunctionReturn(0);
}
