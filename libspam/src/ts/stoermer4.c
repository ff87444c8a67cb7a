/* -ts_type stoermer4: the explicit fourth-order Stoermer-type scheme of the seed (section 2),

     [r(t+2dt) - r(t+dt) - r(t-dt) + r(t-2dt)] / (3 dt^2) = [5 a(t+dt) + 2 a(t) + 5 a(t-dt)] / 12,

   which with t + dt = t_n reads

     r_{n+1} = r_n + r_{n-2} - r_{n-3} + (dt^2/4) (5 a_n + 2 a_{n-1} + 5 a_{n-2}).

   Time-reversible, one force evaluation per step for MD, stable for omega dt < sqrt(2) (leapfrog: 2).
   Its characteristic polynomial (z - 1)^2 (z^2 + z + 1) has the spurious roots exp(+-2 pi i/3) on the unit
   circle: weakly stable, like all symmetric multistep methods.

   Velocities, which the positions do not need, are reported from positions and accelerations by

     v_n = (r_n - r_{n-1})/dt + dt (7 a_n + 6 a_{n-1} - a_{n-2}) / 24,

   exact for quartic trajectories: with r = r_n + v s + a s^2/2 + j s^3/6 + q s^4/24 about t_n,
   (r_n - r_{n-1})/dt = v - a dt/2 + j dt^2/6 - q dt^3/24, and the weights (c0, c1, c2) of a_n, a_{n-1}, a_{n-2}
   solve c0 + c1 + c2 = 1/2, c1 + 2 c2 = 1/6, c1/2 + 2 c2 = 1/24 (the a, j and q terms); the error is O(dt^4).
   The first-order part of the state (e, the ledgers) follows the fourth-order Adams-Moulton rule

     e_{n+1} = e_n + dt/24 (9 de_{n+1} + 19 de_n - 5 de_{n-1} + de_{n-2}),

   with de_{n+1} evaluated at (r_{n+1}, v_{n+1}). The wall ledgers follow it too; since the velocities are not
   a quadrature of the accelerations here, the walls' impulse balances the bulk momentum to the truncation
   error O(dt^4), not to rounding as with RK4 and leapfrog. RHS evaluations per step: 1 for pure MD, 2 with smoothed
   particles or ledgers (a(r_{n+1}), then the rates at (r_{n+1}, v_{n+1}), which are the next step's a_n, de_n);
   4 in each RK4 starting step, and 1 more in the first step after them.

   History: the scheme needs r_{n-1}, r_{n-2}, r_{n-3} and the rates (a, de) at n, n-1, n-2. Re-neighbouring
   happens every few steps (periodic36 at dt = 0.05: 24 rebuilds in 200 steps); it resets the TS, may migrate
   and reorder particles, and sets ts->steprestart. If that discarded the history, the scheme would run on
   its RK4 starter nearly all the time. So the history lives in the state itself, in per-particle slots after
   the ledger (the layout's history offset, asked for through "SpamTSGetStateSlots_C" before the swarm is laid out):
   migration carries it with its particle, the stale-list redo restores it with the state, and the RHS
   leaves it alone. Positions in the state are unwrapped, so the differences r_n - r_{n-j} are continuous.
   Even the rates at n (first same as last) are kept across re-neighbouring: the positions have not changed.
   The scheme (re)starts with classical RK4 steps, three of them, filling the history as it goes: at the
   first step, whenever dt changes, when the step number leaves the range the history was taken in, and at a
   ts->steprestart that no re-neighbouring explains (TSRestartStep() after the state was changed by hand).
   Which levels are valid follows from the step number alone, so a step redone from the saved state (stale
   neighbour lists) finds the history that belongs to that state. */
#include <spam/impl/layoutimpl.h>
#include <petsc/private/tsimpl.h>

#define NLEVEL 3 /* stored positions r_{n-1..n-3}; stored rates at n, n-1, n-2 */

typedef struct {
  Vec        Y, F, *K;              /* stage state, rates; the RK4 starter's four stage rates */
  PetscInt   start_step, last_step; /* the history began at start_step; the last step ended at last_step */
  PetscInt64 generation_seen;       /* the layout's re-neighbouring count at the end of the last step */
  PetscReal  hist_dt;               /* the step the history was taken with */
  PetscInt64 evals, steps, rk4_steps, starts;
} TS_Stoermer4;

/* The history slots of one particle, at u + the layout's history offset: positions r_{n-j} (j = 1..3, dim each),
   then rates at n - j (j = 0..2), each the state's rates from index dim on: a (dim), then the first-order
   slots 2 dim .. nvar + nledger. */
typedef struct {
  PetscInt dim, bs, nfo, m, hoff; /* nfo first-order slots; m = dim + nfo rates per level */
} Layout;

static inline PetscInt HistR(const Layout *L, PetscInt j)
{
  return L->hoff + (j - 1) * L->dim;
}
static inline PetscInt HistG(const Layout *L, PetscInt j)
{
  return L->hoff + NLEVEL * L->dim + j * L->m;
}

static PetscErrorCode GetLayout(TS ts, SpamLayout **sl, Layout *L)
{
  PetscFunctionBegin;
  PetscCall(SpamTSGetLayout(ts, sl));
  L->dim  = (*sl)->dim;
  L->bs   = (*sl)->nstate;
  L->nfo  = (*sl)->nrec + (*sl)->nledger - 2 * L->dim;
  L->m    = L->dim + L->nfo;
  L->hoff = (*sl)->history;
  PetscFunctionReturn(0);
}

static PetscErrorCode TSStoermer4GetStateSlots(TS ts, const SpamLayout *sl, PetscInt *nslots)
{
  PetscInt m = sl->nrec + sl->nledger - sl->dim;

  PetscFunctionBegin;
  (void)ts;
  *nslots = NLEVEL * sl->dim + NLEVEL * m;
  PetscFunctionReturn(0);
}

static PetscErrorCode Stoermer4RHS(TS ts, PetscReal t, Vec Y, Vec F, PetscInt stage)
{
  TS_Stoermer4 *st = (TS_Stoermer4 *)ts->data;

  PetscFunctionBegin;
  PetscCall(TSPreStage(ts, t));
  PetscCall(TSPostStage(ts, t, stage, &Y));
  PetscCall(TSComputeRHSFunction(ts, t, Y, F));
  st->evals++;
  PetscFunctionReturn(0);
}

/* History shift common to both kinds of step, from the old state x into the new state y:
   r_{n-3} <- r_{n-2} <- r_{n-1} <- r_n, and rates (n-2) <- (n-1) <- g1new, where g1new are the rates at n. */
static void ShiftHistory(const Layout *L, const PetscReal *xp, const PetscReal *g1new, PetscReal *yp)
{
  for (PetscInt d = 0; d < L->dim; d++) {
    yp[HistR(L, 3) + d] = xp[HistR(L, 2) + d];
    yp[HistR(L, 2) + d] = xp[HistR(L, 1) + d];
    yp[HistR(L, 1) + d] = xp[SPAM_X(L->dim) + d];
  }
  for (PetscInt c = 0; c < L->m; c++) {
    yp[HistG(L, 2) + c] = xp[HistG(L, 1) + c];
    yp[HistG(L, 1) + c] = g1new[c];
  }
}

/* One classical RK4 step of the whole state (the history slots have zero rates), then the history shift. */
static PetscErrorCode Stoermer4StepRK4(TS ts, const SpamLayout *sl, const Layout *L)
{
  TS_Stoermer4    *st = (TS_Stoermer4 *)ts->data;
  Vec              X = ts->vec_sol, *K = st->K;
  PetscReal        dt = ts->time_step, t = ts->ptime, *y;
  PetscScalar      w[4] = {dt / 6.0, dt / 3.0, dt / 3.0, dt / 6.0};
  const PetscReal *x, *k1;

  PetscFunctionBegin;
  PetscCall(Stoermer4RHS(ts, t, X, K[0], 0));
  PetscCall(VecWAXPY(st->Y, 0.5 * dt, K[0], X));
  PetscCall(Stoermer4RHS(ts, t + 0.5 * dt, st->Y, K[1], 1));
  PetscCall(VecWAXPY(st->Y, 0.5 * dt, K[1], X));
  PetscCall(Stoermer4RHS(ts, t + 0.5 * dt, st->Y, K[2], 2));
  PetscCall(VecWAXPY(st->Y, dt, K[2], X));
  PetscCall(Stoermer4RHS(ts, t + dt, st->Y, K[3], 3));
  PetscCall(VecCopy(X, st->Y));
  PetscCall(VecMAXPY(st->Y, 4, w, K));

  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArrayRead(K[0], &k1));
  PetscCall(VecGetArray(st->Y, &y));
  for (PetscInt p = 0; p < sl->nlocal; p++) ShiftHistory(L, &x[p * L->bs], &k1[p * L->bs + L->dim], &y[p * L->bs]);
  PetscCall(VecRestoreArray(st->Y, &y));
  PetscCall(VecRestoreArrayRead(K[0], &k1));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(VecCopy(st->Y, X)); /* the rates at the new state are not known yet */
  st->rk4_steps++;
  PetscFunctionReturn(0);
}

/* One step of the fourth-order scheme; fresh: the state came from an RK4 step, so its rates at n are missing. */
static PetscErrorCode Stoermer4StepMultistep(TS ts, const SpamLayout *sl, const Layout *L, PetscBool fresh)
{
  TS_Stoermer4    *st = (TS_Stoermer4 *)ts->data;
  Vec              X  = ts->vec_sol;
  PetscReal        dt = ts->time_step, t1 = ts->ptime + ts->time_step, *y, *xw;
  const PetscReal *x, *f;
  PetscInt         dim = L->dim, bs = L->bs, n = sl->nlocal;
  PetscBool        vrates = sl->velocity_rates;

  PetscFunctionBegin;
  if (fresh) { /* the rates at n, into the history slots of the state */
    PetscCall(Stoermer4RHS(ts, ts->ptime, X, st->F, 0));
    PetscCall(VecGetArray(X, &xw));
    PetscCall(VecGetArrayRead(st->F, &f));
    for (PetscInt p = 0; p < n; p++)
      for (PetscInt c = 0; c < L->m; c++) xw[p * bs + HistG(L, 0) + c] = f[p * bs + dim + c];
    PetscCall(VecRestoreArrayRead(st->F, &f));
    PetscCall(VecRestoreArray(X, &xw));
  }

  /* positions */
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArray(st->Y, &y));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *xp = &x[p * bs], *g0 = xp + HistG(L, 0), *g1 = xp + HistG(L, 1), *g2 = xp + HistG(L, 2);
    PetscReal       *yp = &y[p * bs];
    for (PetscInt d = 0; d < dim; d++) yp[SPAM_X(dim) + d] = xp[SPAM_X(dim) + d] + (xp[HistR(L, 2) + d] - xp[HistR(L, 3) + d]) + 0.25 * dt * dt * (5.0 * g0[d] + 2.0 * g1[d] + 5.0 * g2[d]);
    for (PetscInt k = dim; k < bs; k++) yp[k] = xp[k]; /* a(r_{n+1}) does not depend on them */
  }
  PetscCall(VecRestoreArray(st->Y, &y));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(Stoermer4RHS(ts, t1, st->Y, st->F, 0));

  /* velocities from positions and accelerations */
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArrayRead(st->F, &f));
  PetscCall(VecGetArray(st->Y, &y));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *xp = &x[p * bs], *g0 = xp + HistG(L, 0), *g1 = xp + HistG(L, 1), *fp = &f[p * bs];
    PetscReal       *yp = &y[p * bs];
    for (PetscInt d = 0; d < dim; d++) yp[SPAM_V(dim) + d] = (yp[SPAM_X(dim) + d] - xp[SPAM_X(dim) + d]) / dt + dt * (7.0 * fp[SPAM_V(dim) + d] + 6.0 * g0[d] - g1[d]) / 24.0;
  }
  PetscCall(VecRestoreArray(st->Y, &y));
  PetscCall(VecRestoreArrayRead(st->F, &f));
  PetscCall(VecRestoreArrayRead(X, &x));
  if (vrates) PetscCall(Stoermer4RHS(ts, t1, st->Y, st->F, 1)); /* de at (r_{n+1}, v_{n+1}) */

  /* Adams-Moulton for the first-order slots, then the history */
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArrayRead(st->F, &f));
  PetscCall(VecGetArray(st->Y, &y));
  for (PetscInt p = 0; p < n; p++) {
    const PetscReal *xp = &x[p * bs], *g0 = xp + HistG(L, 0), *g1 = xp + HistG(L, 1), *g2 = xp + HistG(L, 2), *fp = &f[p * bs];
    PetscReal       *yp = &y[p * bs];
    for (PetscInt c = dim; c < L->m; c++) yp[dim + c] = xp[dim + c] + dt * (9.0 * fp[dim + c] + 19.0 * g0[c] - 5.0 * g1[c] + g2[c]) / 24.0;
    ShiftHistory(L, xp, g0, yp);
    for (PetscInt c = 0; c < L->m; c++) yp[HistG(L, 0) + c] = fp[dim + c]; /* the rates at n+1: first same as last */
  }
  PetscCall(VecRestoreArray(st->Y, &y));
  PetscCall(VecRestoreArrayRead(st->F, &f));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(VecCopy(st->Y, X));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSStep_Stoermer4(TS ts)
{
  TS_Stoermer4 *st = (TS_Stoermer4 *)ts->data;
  SpamLayout   *sl;
  Layout        L = {0, 0, 0, 0, 0};
  PetscInt      levels;
  PetscBool     byhand;

  PetscFunctionBegin;
  PetscCall(GetLayout(ts, &sl, &L));
  /* the history in the state is that of steps start_step .. ts->steps, taken with hist_dt; a step redone
     from the saved state (a stale neighbour list) comes back with the state's own history and step number */
  byhand = (PetscBool)(ts->steprestart && sl->generation == st->generation_seen);
  if (st->last_step < 0 || byhand || ts->steps < st->start_step || ts->steps > st->last_step || ts->time_step != st->hist_dt) {
    if (st->last_step >= 0) PetscCall(PetscInfo(ts, "Restarting the Stoermer history with RK4 at step %" PetscInt_FMT " (dt %g, was %g)\n", ts->steps, (double)ts->time_step, (double)st->hist_dt));
    st->start_step = ts->steps;
    st->hist_dt    = ts->time_step;
    st->starts++;
  }
  levels = ts->steps - st->start_step;
  if (levels < NLEVEL) PetscCall(Stoermer4StepRK4(ts, sl, &L));
  else PetscCall(Stoermer4StepMultistep(ts, sl, &L, (PetscBool)(levels == NLEVEL)));
  st->last_step       = ts->steps + 1;
  st->generation_seen = sl->generation;
  st->steps++;
  ts->ptime += ts->time_step;
  PetscFunctionReturn(0);
}

static PetscErrorCode TSSetUp_Stoermer4(TS ts)
{
  TS_Stoermer4 *st = (TS_Stoermer4 *)ts->data;
  SpamLayout   *sl;
  PetscInt      need;

  PetscFunctionBegin;
  PetscCall(TSCheckImplicitTerm(ts));
  PetscCall(SpamTSGetLayout(ts, &sl));
  PetscCall(SpamTSCheckParticleSlots(ts, sl));
  PetscCall(SpamTSCheckPositionForces(ts, sl, NULL));
  PetscCall(TSStoermer4GetStateSlots(ts, sl, &need));
  PetscCheck(sl->nhistory == need && sl->history == sl->nrec + sl->nledger && sl->nstate == sl->history + need, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_WRONGSTATE, "-ts_type stoermer4 keeps %" PetscInt_FMT " history slots per particle in the state, which has %" PetscInt_FMT " (of %" PetscInt_FMT "): choose -ts_type stoermer4 before SpamSimSetUp()", need, sl->nhistory, sl->nstate);
  PetscCall(TSAdaptCandidatesClear(ts->adapt));
  PetscCall(VecDuplicate(ts->vec_sol, &st->Y));
  PetscCall(VecDuplicate(ts->vec_sol, &st->F));
  PetscCall(VecDuplicateVecs(ts->vec_sol, 4, &st->K));
  PetscFunctionReturn(0);
}

/* The step counters that say how much of the history in the state is valid, for a checkpoint
   ("SpamTSCheckpointGet_C", "SpamTSCheckpointSet_C"): with them a restart continues the multistep scheme
   instead of starting it anew with RK4 */
static PetscErrorCode TSStoermer4CheckpointGet(TS ts, PetscInt *n, PetscReal a[])
{
  TS_Stoermer4 *st = (TS_Stoermer4 *)ts->data;

  PetscFunctionBegin;
  *n   = 7;
  a[0] = (PetscReal)st->start_step;
  a[1] = (PetscReal)st->last_step;
  a[2] = st->hist_dt;
  a[3] = (PetscReal)st->evals;
  a[4] = (PetscReal)st->steps;
  a[5] = (PetscReal)st->rk4_steps;
  a[6] = (PetscReal)st->starts;
  PetscFunctionReturn(0);
}

/* ... and back, after the restart's re-neighbouring (the generation seen is then not the present one, as after
   any re-neighbouring) */
static PetscErrorCode TSStoermer4CheckpointSet(TS ts, PetscInt n, const PetscReal a[])
{
  TS_Stoermer4 *st = (TS_Stoermer4 *)ts->data;

  PetscFunctionBegin;
  PetscCheck(n == 7, PetscObjectComm((PetscObject)ts), PETSC_ERR_ARG_SIZ, "-ts_type stoermer4: the checkpoint holds %" PetscInt_FMT " values of the scheme's own state, not 7", n);
  st->start_step      = (PetscInt)a[0];
  st->last_step       = (PetscInt)a[1];
  st->hist_dt         = a[2];
  st->evals           = (PetscInt64)a[3];
  st->steps           = (PetscInt64)a[4];
  st->rk4_steps       = (PetscInt64)a[5];
  st->starts          = (PetscInt64)a[6];
  st->generation_seen = -1;
  PetscFunctionReturn(0);
}

/* Work vectors only: the history stays in the state, and the step counters that say how much of it is valid
   stay here (a reset comes with every re-neighbouring). */
static PetscErrorCode TSReset_Stoermer4(TS ts)
{
  TS_Stoermer4 *st = (TS_Stoermer4 *)ts->data;

  PetscFunctionBegin;
  PetscCall(VecDestroy(&st->Y));
  PetscCall(VecDestroy(&st->F));
  if (st->K) PetscCall(VecDestroyVecs(4, &st->K));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSDestroy_Stoermer4(TS ts)
{
  PetscFunctionBegin;
  PetscCall(TSReset_Stoermer4(ts));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "SpamTSGetStateSlots_C", NULL));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "SpamTSCheckpointGet_C", NULL));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "SpamTSCheckpointSet_C", NULL));
  PetscCall(PetscFree(ts->data));
  PetscFunctionReturn(0);
}

static PetscErrorCode TSView_Stoermer4(TS ts, PetscViewer viewer)
{
  TS_Stoermer4 *st = (TS_Stoermer4 *)ts->data;
  PetscBool     isascii;

  PetscFunctionBegin;
  PetscCall(PetscObjectTypeCompare((PetscObject)viewer, PETSCVIEWERASCII, &isascii));
  if (!isascii) PetscFunctionReturn(0);
  PetscCall(PetscViewerASCIIPrintf(viewer, "  fourth-order Stoermer r_{n+1} = r_n + r_{n-2} - r_{n-3} + dt^2 (5 a_n + 2 a_{n-1} + 5 a_{n-2})/4; e by Adams-Moulton 4; fixed step\n"));
  PetscCall(PetscViewerASCIIPrintf(viewer, "  started by %d RK4 steps; history in the state (survives re-neighbouring); RHS evaluations per step: 1 (MD), 2 with smoothed particles or ledgers; RK4: 4\n", NLEVEL));
  PetscCall(PetscViewerASCIIPrintf(viewer, "  so far: %lld steps (%lld RK4), %lld RHS evaluations, %lld starts\n", (long long)st->steps, (long long)st->rk4_steps, (long long)st->evals, (long long)st->starts));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTSCreate_Stoermer4(TS ts)
{
  TS_Stoermer4 *st;

  PetscFunctionBegin;
  PetscCall(PetscNew(&st));
  st->last_step          = -1;
  ts->data               = (void *)st;
  ts->ops->setup         = TSSetUp_Stoermer4;
  ts->ops->step          = TSStep_Stoermer4;
  ts->ops->reset         = TSReset_Stoermer4;
  ts->ops->destroy       = TSDestroy_Stoermer4;
  ts->ops->view          = TSView_Stoermer4;
  ts->usessnes           = PETSC_FALSE;
  ts->default_adapt_type = TSADAPTNONE;
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "SpamTSGetStateSlots_C", TSStoermer4GetStateSlots));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "SpamTSCheckpointGet_C", TSStoermer4CheckpointGet));
  PetscCall(PetscObjectComposeFunction((PetscObject)ts, "SpamTSCheckpointSet_C", TSStoermer4CheckpointSet));
  PetscFunctionReturn(0);
}
