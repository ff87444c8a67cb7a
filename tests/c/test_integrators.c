/* spam's TS types against RK4: convergence orders of the positions and the energy behaviour.

     test_integrators -options_file share/scenes/periodic36.opts -spam_model md -spam_potential kernel
                      [-t 10] [-dts 0.05,0.025,0.0125] [-ref_factor 16] [-order_tol 0.3] [-energy_dt 0.1 -energy_steps 10000]

   Orders: each method runs the scene given on the command line to t = -t at each step of -dts; the largest
   position error against RK4 with the smallest step / -ref_factor (whose own error is below 1e-11) is fitted, log error against log dt, by least
   squares. leapfrog must show 2, stoermer4 and RK4 4, within -order_tol. (With Lucy's weight as the pair
   potential the force is only C^1 at r = h, w''' jumps there, so for dt below ~0.01 the fourth-order schemes
   fall to order 3 at t = 10; the default steps stay above that. -spam_potential quartic is smooth.)
   Energy (-energy_steps > 0): leapfrog is symplectic, its energy error oscillates without drift; RK4's
   drifts. Over -energy_steps steps of -energy_dt the linear trend of (E - E0)/|E0| times the run's length
   must stay below 5% of leapfrog's largest excursion and exceed 50% of RK4's. Runs on any number of ranks:
   the positions are gathered by particle id, so migration between ranks is part of what is tested.
   For MD scenes stoermer4 must also take one RHS evaluation a step after its start (steps + 10 in all): its
   history survives re-neighbouring (every ~8 steps at dt = 0.05) instead of restarting with RK4, which
   would still converge at order 4 and so would go unnoticed by the fit. */
#include <spam.h>

static const char help[] = "Convergence orders and energy behaviour of -ts_type leapfrog, stoermer4 and rk.\n";

/* A simulation with the command line's options plus the given ones, in a database of its own. */
static PetscErrorCode CreateRun(const char extra[], SpamSim *sim, PetscOptions *opts)
{
  char *all;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsCreate(opts));
  PetscCall(PetscOptionsGetAll(NULL, &all));
  PetscCall(PetscOptionsInsertString(*opts, all));
  PetscCall(PetscFree(all));
  PetscCall(PetscOptionsInsertString(*opts, extra));
  PetscCall(PetscOptionsClearValue(*opts, "-spam_summary"));
  PetscCall(PetscOptionsClearValue(*opts, "-spam_output"));
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, sim));
  PetscCall(PetscObjectSetOptions((PetscObject)*sim, *opts));
  PetscCall(SpamSimSetFromOptions(*sim));
  PetscCall(SpamSimSetUp(*sim));
  PetscFunctionReturn(0);
}

static PetscErrorCode DestroyRun(SpamSim *sim, PetscOptions *opts)
{
  PetscFunctionBeginUser;
  PetscCall(SpamSimDestroy(sim));
  PetscCall(PetscOptionsDestroy(opts));
  PetscFunctionReturn(0);
}

/* Unwrapped positions of all particles by id (N x dim), on every rank. */
static PetscErrorCode GatherPositions(SpamSim sim, PetscReal **x)
{
  PetscInt         n, N, dim, stride;
  const PetscReal *u;
  const PetscInt  *id;
  PetscReal       *loc;

  PetscFunctionBeginUser;
  PetscCall(SpamSimGetLocalSize(sim, &n));
  PetscCall(SpamSimGetGlobalSize(sim, &N));
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCall(SpamSimGetParticleIds(sim, &id));
  PetscCall(PetscCalloc1(N * dim, &loc));
  PetscCall(PetscMalloc1(N * dim, x));
  PetscCall(SpamSimGetStateArray(sim, &u, &stride));
  for (PetscInt p = 0; p < n; p++)
    for (PetscInt d = 0; d < dim; d++) loc[id[p] * dim + d] = u[p * stride + d];
  PetscCall(SpamSimRestoreStateArray(sim, &u));
  PetscCall(MPIU_Allreduce(loc, *x, N * dim, MPIU_REAL, MPIU_SUM, PETSC_COMM_WORLD));
  PetscCall(PetscFree(loc));
  PetscFunctionReturn(0);
}

static PetscErrorCode FinalPositions(const char ts[], PetscReal dt, PetscReal T, PetscReal **x, PetscInt *len, PetscInt64 *evals)
{
  SpamSim      sim;
  PetscOptions opts;
  char         extra[256];
  PetscInt     nsteps = (PetscInt)(T / dt + 0.5), N, dim;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(extra, sizeof(extra), "%s -ts_dt %.17g -ts_max_steps %" PetscInt_FMT "", ts, (double)dt, nsteps));
  PetscCall(CreateRun(extra, &sim, &opts));
  PetscCall(SpamSimStep(sim, nsteps));
  PetscCall(GatherPositions(sim, x));
  PetscCall(SpamSimGetGlobalSize(sim, &N));
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCall(SpamSimGetCost(sim, NULL, evals, NULL));
  *len = N * dim;
  PetscCall(DestroyRun(&sim, &opts));
  PetscFunctionReturn(0);
}

/* Least-squares slope of log y against log x. */
static PetscReal LogLogSlope(PetscInt n, const PetscReal x[], const PetscReal y[])
{
  PetscReal mx = 0, my = 0, sxx = 0, sxy = 0;

  for (PetscInt i = 0; i < n; i++) {
    mx += PetscLogReal(x[i]) / n;
    my += PetscLogReal(y[i]) / n;
  }
  for (PetscInt i = 0; i < n; i++) {
    sxx += PetscSqr(PetscLogReal(x[i]) - mx);
    sxy += (PetscLogReal(x[i]) - mx) * (PetscLogReal(y[i]) - my);
  }
  return sxy / sxx;
}

/* The energy record of a run: the largest |E - E0|/|E0| and the linear trend over the run times its length. */
static PetscErrorCode EnergyTrend(const char ts[], PetscReal dt, PetscInt nsteps, PetscReal *maxdev, PetscReal *trend)
{
  SpamSim      sim;
  PetscOptions opts;
  SpamEnergies en;
  char         extra[256];
  PetscReal    E0, st = 0, se = 0, stt = 0, ste = 0, T = dt * nsteps;
  PetscInt     every = 10, n = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(extra, sizeof(extra), "%s -ts_dt %.17g -ts_max_steps %" PetscInt_FMT "", ts, (double)dt, nsteps));
  PetscCall(CreateRun(extra, &sim, &opts));
  PetscCall(SpamSimGetEnergies(sim, &en));
  E0      = en.total;
  *maxdev = 0.0;
  for (PetscInt k = 0; k <= nsteps; k += every) {
    PetscReal t = k * dt, r;
    if (k) PetscCall(SpamSimStep(sim, every));
    PetscCall(SpamSimGetEnergies(sim, &en));
    r       = (en.total - E0) / PetscAbsReal(E0);
    *maxdev = PetscMax(*maxdev, PetscAbsReal(r));
    st += t;
    se += r;
    stt += t * t;
    ste += t * r;
    n++;
  }
  *trend = (ste - st * se / n) / (stt - st * st / n) * T;
  PetscCall(DestroyRun(&sim, &opts));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  const char        *position_methods[] = {"-ts_type leapfrog", "-ts_type stoermer4", "-ts_type rk -ts_rk_type 4"};
  const char        *extrap_methods[]   = {"-ts_type leapfrog -ts_leapfrog_extrapolate", "-ts_type rk -ts_rk_type 4"};
  const char *const *methods;
  PetscReal          position_expect[] = {2.0, 4.0, 4.0}, extrap_expect[] = {2.0, 4.0}, *expect;
  PetscReal          dts[8] = {0.05, 0.025, 0.0125}, T = 10.0, tol = 0.3, edt = 0.1, reff = 16, *xref, err[8];
  PetscInt           ndt = 8, esteps = 10000, len, nfail = 0, nm, rk;
  PetscInt64         evals;
  PetscBool          flg, extrapolate = PETSC_FALSE;

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  /* -extrapolate: scenes whose forces depend on v or e too (an ideal gas, viscosity): the extrapolated
     leapfrog must be second order at one RHS evaluation a step (plus one after each re-neighbouring) */
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-extrapolate", &extrapolate, NULL));
  methods = extrapolate ? extrap_methods : position_methods;
  expect  = extrapolate ? extrap_expect : position_expect;
  nm      = extrapolate ? 1 : 3; /* with the extrapolated leapfrog, RK4 is the reference only: on the fluid its
                                    order at these steps is cut by the kernel's cutoff (the MD tests show its 4) */
  rk      = extrapolate ? 1 : 2;
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-t", &T, NULL));
  PetscCall(PetscOptionsGetRealArray(NULL, NULL, "-dts", dts, &ndt, &flg));
  if (!flg) ndt = 3;
  PetscCheck(ndt >= 2, PETSC_COMM_WORLD, PETSC_ERR_USER, "-dts needs at least two steps");
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-ref_factor", &reff, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-order_tol", &tol, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-energy_dt", &edt, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-energy_steps", &esteps, NULL));

  {
    PetscReal dtmin = dts[0];
    for (PetscInt i = 1; i < ndt; i++) dtmin = PetscMin(dtmin, dts[i]);
    PetscCall(FinalPositions(methods[rk], dtmin / reff, T, &xref, &len, &evals));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "reference: RK4, dt %g to t = %g, %lld RHS evaluations\n", (double)(dtmin / reff), (double)T, (long long)evals));
  }
  for (PetscInt m = 0; m < nm; m++) {
    PetscReal order;
    PetscBool ok;
    for (PetscInt i = 0; i < ndt; i++) {
      PetscReal *x;
      PetscInt   l;
      PetscCall(FinalPositions(methods[m], dts[i], T, &x, &l, &evals));
      err[i] = 0.0;
      for (PetscInt k = 0; k < len; k++) err[i] = PetscMax(err[i], PetscAbsReal(x[k] - xref[k]));
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  %-28s dt %-9g position error %.3e  (%lld RHS evaluations)\n", methods[m], (double)dts[i], (double)err[i], (long long)evals));
      if (extrapolate && m == 0) {
        PetscInt64 nsteps = (PetscInt64)(T / dts[i] + 0.5);
        if (evals > 1.5 * nsteps) {
          PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  FAILED: the extrapolated leapfrog took %lld RHS evaluations in %lld steps, more than 1.5 a step\n", (long long)evals, (long long)nsteps));
          nfail++;
        }
      }
      if (!extrapolate && m == 1) { /* MD: 3 RK4 starting steps of 4 evaluations, 2 in the first Stoermer step, then 1 a step */
        PetscInt64 nsteps = (PetscInt64)(T / dts[i] + 0.5);
        if (evals > nsteps + 10) {
          PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  FAILED: stoermer4 took %lld RHS evaluations in %lld steps, more than steps + 10: it restarted\n", (long long)evals, (long long)nsteps));
          nfail++;
        }
      }
      PetscCall(PetscFree(x));
    }
    order = LogLogSlope(ndt, dts, err);
    ok    = (PetscBool)(PetscAbsReal(order - expect[m]) <= tol);
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%-28s order %.3f, expected %g +- %g: %s\n", methods[m], (double)order, (double)expect[m], (double)tol, ok ? "ok" : "FAILED"));
    if (!ok) nfail++;
  }
  PetscCall(PetscFree(xref));

  if (esteps > 0 && !extrapolate) {
    PetscReal dev[2], trend[2];
    PetscBool ok[2];
    PetscCall(EnergyTrend(methods[0], edt, esteps, &dev[0], &trend[0]));
    PetscCall(EnergyTrend(methods[2], edt, esteps, &dev[1], &trend[1]));
    ok[0] = (PetscBool)(PetscAbsReal(trend[0]) <= 0.05 * dev[0]);
    ok[1] = (PetscBool)(PetscAbsReal(trend[1]) >= 0.5 * dev[1]);
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "energy over %" PetscInt_FMT " steps of %g: leapfrog max |dE/E| %.3e, trend %.3e (<= 5%%: %s); RK4 max %.3e, trend %.3e (>= 50%%: %s)\n", esteps, (double)edt, (double)dev[0], (double)trend[0], ok[0] ? "ok" : "FAILED", (double)dev[1], (double)trend[1], ok[1] ? "ok" : "FAILED"));
    nfail += !ok[0] + !ok[1];
  }
  PetscCheck(!nfail, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "%" PetscInt_FMT " integrator checks failed", nfail);
  PetscCall(PetscFinalize());
  return 0;
}
