/* The Lyapunov module: options, the tangent slots of the state, the initial vectors, re-orthonormalisation by
   CholeskyQR2 across ranks, the running sums and the figures (seed section 9). See lyapunovimpl.h. */
#include <spam/impl/simimpl.h>

static const char *const SpamLyapunovJVPs[] = {"fd", "exact", "SpamLyapunovJVP", "SPAM_LYAPUNOV_JVP_", NULL};

/* Reads -spam_lyapunov and its companions inside the simulation's options block. */
PetscErrorCode SpamLyapunovSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamLyapunov ly;
  MPI_Comm     comm = PetscObjectComm((PetscObject)sim);

  PetscFunctionBegin;
  if (!sim->lyap) {
    PetscCall(PetscNew(&sim->lyap));
    sim->lyap->every    = 1;
    sim->lyap->fd_eps   = 1e-6;
    sim->lyap->zero_tol = 0.02;
    sim->lyap->jvp      = SPAM_LYAPUNOV_JVP_EXACT;
  }
  ly = sim->lyap;
  PetscCall(PetscOptionsInt("-spam_lyapunov", "Tangent vectors integrated with the state for the Lyapunov exponents: 0 (off) to the phase-space dimension", "SpamLyapunovSetFromOptions", ly->K, &ly->K, NULL));
  PetscCall(PetscOptionsInt("-spam_lyapunov_every", "Steps between re-orthonormalisations of the tangent vectors", "SpamLyapunovSetFromOptions", ly->every, &ly->every, NULL));
  PetscCall(PetscOptionsReal("-spam_lyapunov_transient", "Time discarded before the sums of the exponents start", "SpamLyapunovSetFromOptions", ly->transient, &ly->transient, NULL));
  PetscCall(PetscOptionsEnum("-spam_lyapunov_jvp", "Product of the Jacobian with a tangent vector: exact (the linearised pair passes) or fd (centred directional difference of the RHS)", "SpamLyapunovSetFromOptions", SpamLyapunovJVPs, (PetscEnum)ly->jvp,
                             (PetscEnum *)&ly->jvp, NULL));
  PetscCall(PetscOptionsReal("-spam_lyapunov_fd_eps", "Relative step of the directional difference: eps sqrt(1 + |u|) / |delta|", "SpamLyapunovSetFromOptions", ly->fd_eps, &ly->fd_eps, NULL));
  PetscCall(PetscOptionsBool("-spam_lyapunov_jvp_check", "Test: compare the exact product with the centred difference (step -spam_lyapunov_fd_eps) at every RHS evaluation (figure lyapunov_jvp_check_err)", "SpamLyapunovSetFromOptions", ly->jvp_check, &ly->jvp_check, NULL));
  PetscCall(PetscOptionsBool("-spam_lyapunov_trace_check", "Compare the pair sweep's tr J with a centred difference of the RHS at the start (one rank; figures lyapunov_trace_check_*)", "SpamLyapunovSetFromOptions", ly->trace_check, &ly->trace_check, NULL));
  PetscCall(PetscOptionsReal("-spam_lyapunov_zero_tol", "An exponent with |lambda| < tol lambda_max counts as vanishing (figure lyapunov_near_zero)", "SpamLyapunovSetFromOptions", ly->zero_tol, &ly->zero_tol, NULL));
  if (sim->is_twin) ly->K = 0; /* the chaos twin runs without vectors */
  PetscCheck(ly->K >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_lyapunov takes 0 (off) or a number of tangent vectors from 1 to the phase-space dimension, got %" PetscInt_FMT, ly->K);
  PetscCheck(ly->every >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_lyapunov_every takes a step count >= 1, got %" PetscInt_FMT, ly->every);
  PetscCheck(ly->transient >= 0.0 && !PetscIsInfOrNanReal(ly->transient), comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_lyapunov_transient takes a time >= 0, got %g", (double)ly->transient);
  PetscCheck(ly->fd_eps > 0.0 && ly->fd_eps < 1.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_lyapunov_fd_eps takes a relative step in (0, 1), e.g. 1e-6, got %g", (double)ly->fd_eps);
  PetscCheck(ly->zero_tol > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_lyapunov_zero_tol must be positive, got %g", (double)ly->zero_tol);
  PetscFunctionReturn(0);
}

/* The tangent slots a particle's state needs, after the ledgers and the integrator's history; refuses the
   integrators that cannot carry them. Called by SpamSimSetUp once the TS has read its options. */
PetscErrorCode SpamLyapunovGetStateSlots(SpamSim sim, PetscInt *nslots)
{
  SpamLyapunov ly   = sim->lyap;
  MPI_Comm     comm = PetscObjectComm((PetscObject)sim);
  PetscBool    leap, st4, rk, none;
  TSType       type;
  TSAdapt      adapt;

  PetscFunctionBegin;
  *nslots              = 0;
  sim->layout.tangent  = sim->layout.history + sim->layout.nhistory;
  sim->layout.ntangent = 0;
  if (!ly || !ly->K) PetscFunctionReturn(0);
  PetscCall(TSGetType(sim->ts, &type));
  PetscCall(PetscStrcmp(type, "leapfrog", &leap));
  PetscCall(PetscStrcmp(type, "stoermer4", &st4));
  PetscCheck(!leap && !st4, comm, PETSC_ERR_ARG_INCOMP, "-spam_lyapunov integrates the tangent vectors with the state, which -ts_type %s (a splitting of positions and velocities) does not carry: use -ts_type rk (-ts_rk_type 4, or an adaptive pair such as 5dp)", type);
  PetscCall(PetscStrcmp(type, TSRK, &rk));
  PetscCheck(rk, comm, PETSC_ERR_ARG_INCOMP, "-spam_lyapunov integrates the tangent vectors by -ts_type rk only, got -ts_type %s", type);
  PetscCall(TSGetAdapt(sim->ts, &adapt));
  PetscCall(PetscObjectTypeCompare((PetscObject)adapt, TSADAPTNONE, &none));
  ly->adaptive         = (PetscBool)!none;
  ly->off              = sim->layout.tangent;
  sim->layout.ntangent = ly->K;
  *nslots              = ly->K * sim->layout.nrec;
  PetscFunctionReturn(0);
}

/* Once the particles and the terms exist: the phase-space dimension, the checks that need it, the tangent RHS
   and whether the compression rate tr J can be formed. Collective. */
PetscErrorCode SpamLyapunovSetUp(SpamSim sim)
{
  SpamLyapunov ly     = sim->lyap;
  MPI_Comm     comm   = PetscObjectComm((PetscObject)sim);
  PetscInt     loc[2] = {0, 0}, glob[2];
  PetscBool    ideal;

  PetscFunctionBegin;
  if (!ly || !ly->K) PetscFunctionReturn(0);
  PetscCheck(!sim->particles.nglobal_slots, comm, PETSC_ERR_SUP, "-spam_lyapunov: the run has %" PetscInt_FMT " global state slots (a term's quantity of no particle, e.g. a thermostat's friction), which the tangent vectors do not cover yet: switch that term off",
             sim->particles.nglobal_slots);
  {
    PetscInt n, *type;
    PetscCall(DMSwarmGetLocalSize(sim->particles.swarm, &n));
    PetscCall(DMSwarmGetField(sim->particles.swarm, "type", NULL, NULL, (void **)&type));
    for (PetscInt p = 0; p < n; p++) {
      if (SpamTypeClass(sim, type[p]) == SPAM_TYPE_FLUID) loc[0]++;
      if (SpamTypeClass(sim, type[p]) == SPAM_TYPE_ATOM) loc[1]++;
    }
    PetscCall(DMSwarmRestoreField(sim->particles.swarm, "type", NULL, NULL, (void **)&type));
  }
  PetscCall(MPIU_Allreduce(loc, glob, 2, MPIU_INT, MPI_SUM, comm));
  ly->nphase = glob[0] * (2 * sim->model.dim + 1) + glob[1] * 2 * sim->model.dim;
  PetscCheck(ly->K <= ly->nphase, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_lyapunov %" PetscInt_FMT " exceeds the phase-space dimension %" PetscInt_FMT " (2 dim + 1 per smoothed particle, 2 dim per atom, none for walls): use 1 to %" PetscInt_FMT, ly->K, ly->nphase, ly->nphase);
  if (ly->jvp == SPAM_LYAPUNOV_JVP_EXACT) PetscCall(SpamLyapunovJVPCheck(sim));
  PetscCall(TSSetRHSFunction(sim->ts, NULL, SpamLyapunovRHSFunction, sim));

  /* tr J, independently of the vectors. dx/dt = v has no trace, and inviscid forces do not depend on v. For
     the energy equation de_i/dt = (m/2) sum_j (a_i + a_j) w'_ij/r_ij v_ij . r_ij with a = P/rho^2 = g(rho) e,
     d(de_i/dt)/de_i = (1/2) g(rho_i) drho_i/dt, since drho_i/dt = m sum_j w'_ij/r_ij v_ij . r_ij for the
     summation density. The ideal gas has g = 1/rho: tr J = (1/2) d/dt sum_i ln rho_i; an energy-free pressure
     has g = 0. */
  ly->compress_why[0] = 0;
  ly->compress_factor = 0.0;
  PetscCall(PetscStrcmp(sim->model.eos_type, "ideal", &ideal));
  if (sim->model.transport || sim->model.artvisc_params->on) PetscCall(PetscStrncpy(ly->compress_why, "viscosity, heat conduction or artificial viscosity make the rates depend on v and e beyond the Euler form", sizeof(ly->compress_why)));
  else if (sim->model.has_atoms && sim->model.has_fluid) PetscCall(PetscStrncpy(ly->compress_why, "a hybrid of atoms and smoothed particles", sizeof(ly->compress_why)));
  else if (SpamTypeClassPresent(sim, SPAM_TYPE_WALL)) PetscCall(PetscStrncpy(ly->compress_why, "wall particles", sizeof(ly->compress_why)));
  else if (sim->model.has_fluid && sim->model.eos->energy_dependent && !ideal) PetscCall(PetscSNPrintf(ly->compress_why, sizeof(ly->compress_why), "-spam_eos %s (only the ideal gas and energy-free pressures are done)", sim->model.eos_type));
  for (PetscInt t = 0; t < sim->model.nterms && !ly->compress_why[0]; t++) {
    PetscBool known = PETSC_FALSE;
    for (PetscInt k = 0; k < 3 && !known; k++) PetscCall(PetscStrcmp(sim->model.terms[t]->name, (const char *[]){"euler", "gravity", "md"}[k], &known));
    if (!known) PetscCall(PetscSNPrintf(ly->compress_why, sizeof(ly->compress_why), "the term %s", sim->model.terms[t]->name));
  }
  if (sim->model.has_fluid && ideal) ly->compress_factor = 0.5;
  /* the general route: the diagonal of J per particle by a pair sweep (trace.c), integrated over the steps */
  PetscCall(SpamLyapunovTraceAvailable(sim, ly->trace_why, sizeof(ly->trace_why)));
  if (ly->trace_check) {
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(comm, &size));
    PetscCheck(!ly->trace_why[0], comm, PETSC_ERR_SUP, "-spam_lyapunov_trace_check: the sweep forms no tr J for this run: %s", ly->trace_why);
    PetscCheck(size == 1, comm, PETSC_ERR_SUP, "-spam_lyapunov_trace_check runs on one rank (it perturbs the particles one by one), got %d ranks", (int)size);
  }
  PetscFunctionReturn(0);
}

/* A reproducible number in [-1, 1) for (seed, particle id, vector, component), whatever the ranks. */
static PetscReal Hash01(PetscInt64 seed, PetscInt64 id, PetscInt64 k, PetscInt64 c)
{
  unsigned long long z = (unsigned long long)(((seed * 1000003LL + id) * 4099LL + k) * 64LL + c) + 0x9E3779B97F4A7C15ULL;

  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z = z ^ (z >> 31);
  return 2.0 * (PetscReal)(z >> 11) / 9007199254740992.0 - 1.0;
}

/* Orthonormalises the K tangent vectors of the state u (CholeskyQR2: G = D^T D by one reduction, G = R^T R,
   D <- D R^-1, twice) and adds ln R_kk of the product of both passes to logdiag[k]. Collective. */
PetscErrorCode SpamLyapunovOrthonormalize(SpamSim sim, PetscReal u[], PetscReal logdiag[])
{
  SpamLyapunov ly = sim->lyap;
  PetscInt     K = ly->K, nv = sim->particles.nvar, bs = sim->particles.nstate, off = ly->off;
  MPI_Comm     comm = PetscObjectComm((PetscObject)sim);

  PetscFunctionBegin;
  for (PetscInt pass = 0; pass < 2; pass++) {
    PetscReal *G = ly->G, *R = pass ? ly->R2 : ly->R1;
    PetscCall(PetscArrayzero(R, K * K));
    for (PetscInt p = 0; p < sim->particles.nown; p++)
      for (PetscInt c = 0; c < nv; c++) {
        const PetscReal *d = &u[p * bs + off + c];
        for (PetscInt a = 0; a < K; a++) {
          PetscReal da = d[a * nv];
          if (da == 0.0) continue;
          for (PetscInt b = a; b < K; b++) R[a * K + b] += da * d[b * nv];
        }
      }
    for (PetscInt a = 0; a < K; a++)
      for (PetscInt b = 0; b < a; b++) R[a * K + b] = R[b * K + a];
    PetscCall(MPIU_Allreduce(R, G, K * K, MPIU_REAL, MPIU_SUM, comm));
    /* Cholesky G = R^T R, R upper triangular; every rank has the same G, so the same verdict */
    PetscCall(PetscArrayzero(R, K * K));
    for (PetscInt j = 0; j < K; j++) {
      PetscReal s = G[j * K + j];
      for (PetscInt i = 0; i < j; i++) s -= R[i * K + j] * R[i * K + j];
      PetscCheck(s > 0.0 && !PetscIsInfOrNanReal(s), comm, PETSC_ERR_NOT_CONVERGED, "The re-orthonormalisation of the %" PetscInt_FMT " tangent vectors failed at vector %" PetscInt_FMT ": they became numerically dependent (or infinite) between re-orthonormalisations: lower -spam_lyapunov_every (now %" PetscInt_FMT ") or -ts_dt", K, j + 1, ly->every);
      R[j * K + j] = PetscSqrtReal(s);
      for (PetscInt l = j + 1; l < K; l++) {
        PetscReal t = G[j * K + l];
        for (PetscInt i = 0; i < j; i++) t -= R[i * K + j] * R[i * K + l];
        R[j * K + l] = t / R[j * K + j];
      }
    }
    /* each row of D (one component of one particle) solves x R = d */
    for (PetscInt p = 0; p < sim->particles.nown; p++)
      for (PetscInt c = 0; c < nv; c++) {
        PetscReal *d = &u[p * bs + off + c];
        for (PetscInt b = 0; b < K; b++) {
          PetscReal x = d[b * nv];
          for (PetscInt a = 0; a < b; a++) x -= d[a * nv] * R[a * K + b];
          d[b * nv] = x / R[b * K + b];
        }
      }
    for (PetscInt k = 0; k < K; k++) logdiag[k] += PetscLogReal(R[k * K + k]);
  }
  PetscFunctionReturn(0);
}

/* sum_i ln rho_i over the smoothed particles at the state u (the compression's integral, times 1/factor). */
static PetscErrorCode SumLogDensity(SpamSim sim, const PetscReal u[], PetscReal *S)
{
  PetscReal loc = 0.0;

  PetscFunctionBegin;
  *S = 0.0;
  if (sim->lyap->compress_why[0] || sim->lyap->compress_factor == 0.0) PetscFunctionReturn(0);
  PetscCall(SpamPipelineObserveDensity(sim, u));
  for (PetscInt p = 0; p < sim->particles.nown; p++)
    if (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_FLUID) loc += PetscLogReal(sim->obs.rho[p]);
  PetscCall(MPIU_Allreduce(&loc, S, 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscFunctionReturn(0);
}

static PetscErrorCode StartSums(SpamSim sim, const PetscReal u[], PetscReal t)
{
  SpamLyapunov     ly = sim->lyap;
  SpamStatsOptions opt;
  PetscReal        dt;

  PetscFunctionBegin;
  ly->started = PETSC_TRUE;
  ly->t_start = ly->t_last = t;
  PetscCall(SumLogDensity(sim, u, &ly->S_start));
  ly->S_last   = ly->S_start;
  ly->tr_t     = t;
  ly->tr_int   = 0.0;
  ly->tr_total = 0.0;
  ly->tr_prev  = 0.0;
  if (!ly->trace_why[0]) PetscCall(SpamLyapunovTrace(sim, u, NULL, &ly->tr_prev));
  ly->nrenorm = 0;
  PetscCall(PetscArrayzero(ly->sum, ly->K));
  PetscCall(TSGetTimeStep(sim->ts, &dt));
  PetscCall(SpamStatsOptionsDefault(&opt));
  opt.t0    = t;
  opt.t_min = t;
  opt.start = SPAM_STATS_START_FIXED;
  PetscCall(SpamStatsDestroy(&ly->first));
  PetscCall(SpamStatsDestroy(&ly->total));
  PetscCall(SpamStatsDestroy(&ly->compress));
  PetscCall(SpamStatsDestroy(&ly->trace));
  PetscCall(SpamStatsCreate(dt * ly->every, &opt, &ly->trace));
  PetscCall(SpamStatsCreate(dt * ly->every, &opt, &ly->first));
  PetscCall(SpamStatsCreate(dt * ly->every, &opt, &ly->total));
  PetscCall(SpamStatsCreate(dt * ly->every, &opt, &ly->compress));
  ly->nseries = 0;
  ly->stride  = 1;
  PetscFunctionReturn(0);
}

static PetscErrorCode LyapunovFinish(SpamMonitor, SpamSim);
static PetscErrorCode LyapunovJSON(SpamMonitor, SpamSim, FILE *);
static PetscErrorCode LyapunovMonitorDestroy(SpamMonitor mon)
{
  PetscFunctionBegin;
  mon->ctx = NULL; /* the module's object belongs to the simulation */
  PetscFunctionReturn(0);
}

/* For a checkpoint: a header, the sums, the series of running exponents, and the three statistics' records, each
   after its length (the tangent vectors themselves are in the state). */
enum {
  LH_K = 0,
  LH_STARTED,
  LH_T_START,
  LH_T_LAST,
  LH_S_START,
  LH_S_LAST,
  LH_NRENORM,
  LH_STEPS,
  LH_NSERIES,
  LH_STRIDE,
  LH_JVP,
  LH_TR_PREV,
  LH_TR_T,
  LH_TR_INT,
  LH_TR_TOTAL,
  LH_NHEAD
};

static PetscErrorCode LyapunovSave(SpamMonitor mon, SpamSim sim, PetscInt *n, PetscReal **buf)
{
  SpamLyapunov ly = sim->lyap;
  PetscInt     K = ly->K, ns = ly->nseries, m = LH_NHEAD + K + ns * (1 + K), k, len[4] = {0, 0, 0, 0};
  PetscReal   *b, *st[4] = {NULL, NULL, NULL, NULL};
  SpamStats    s[4] = {ly->first, ly->total, ly->compress, ly->trace};

  PetscFunctionBegin;
  (void)mon;
  for (PetscInt j = 0; j < 4; j++) {
    if (s[j]) PetscCall(SpamStatsSave(s[j], &len[j], &st[j]));
    m += 1 + len[j];
  }
  PetscCall(PetscMalloc1(m, &b));
  b[LH_K]        = (PetscReal)K;
  b[LH_STARTED]  = ly->started ? 1.0 : 0.0;
  b[LH_T_START]  = ly->t_start;
  b[LH_T_LAST]   = ly->t_last;
  b[LH_S_START]  = ly->S_start;
  b[LH_S_LAST]   = ly->S_last;
  b[LH_NRENORM]  = (PetscReal)ly->nrenorm;
  b[LH_STEPS]    = (PetscReal)ly->steps;
  b[LH_NSERIES]  = (PetscReal)ns;
  b[LH_STRIDE]   = (PetscReal)ly->stride;
  b[LH_JVP]      = (PetscReal)ly->jvp_evals;
  b[LH_TR_PREV]  = ly->tr_prev;
  b[LH_TR_T]     = ly->tr_t;
  b[LH_TR_INT]   = ly->tr_int;
  b[LH_TR_TOTAL] = ly->tr_total;
  k              = LH_NHEAD;
  PetscCall(PetscArraycpy(b + k, ly->sum, K));
  k += K;
  PetscCall(PetscArraycpy(b + k, ly->series_t, ns));
  k += ns;
  PetscCall(PetscArraycpy(b + k, ly->series, ns * K));
  k += ns * K;
  for (PetscInt j = 0; j < 4; j++) {
    b[k++] = s[j] ? (PetscReal)len[j] : -1.0;
    PetscCall(PetscArraycpy(b + k, st[j], len[j]));
    k += len[j];
    PetscCall(PetscFree(st[j]));
  }
  *n   = k;
  *buf = b;
  PetscFunctionReturn(0);
}

static PetscErrorCode LyapunovLoad(SpamMonitor mon, SpamSim sim, PetscInt n, const PetscReal b[])
{
  SpamLyapunov ly = sim->lyap;
  PetscInt     K = ly->K, ns, k = LH_NHEAD;
  SpamStats   *s[4];

  PetscFunctionBegin;
  (void)mon;
  s[0] = &ly->first;
  s[1] = &ly->total;
  s[2] = &ly->compress;
  s[3] = &ly->trace;
  PetscCheck(n >= LH_NHEAD && (PetscInt)b[LH_K] == K && (ns = (PetscInt)b[LH_NSERIES]) >= 0 && n >= LH_NHEAD + K + ns * (1 + K) + 4, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The Lyapunov module's record in the checkpoint does not fit this run's %" PetscInt_FMT " vectors", K);
  ly->started   = (PetscBool)(b[LH_STARTED] != 0.0);
  ly->t_start   = b[LH_T_START];
  ly->t_last    = b[LH_T_LAST];
  ly->S_start   = b[LH_S_START];
  ly->S_last    = b[LH_S_LAST];
  ly->nrenorm   = (PetscInt)b[LH_NRENORM];
  ly->steps     = (PetscInt)b[LH_STEPS];
  ly->stride    = (PetscInt)b[LH_STRIDE];
  ly->jvp_evals = (PetscInt64)b[LH_JVP];
  ly->tr_prev   = b[LH_TR_PREV];
  ly->tr_t      = b[LH_TR_T];
  ly->tr_int    = b[LH_TR_INT];
  ly->tr_total  = b[LH_TR_TOTAL];
  PetscCall(PetscArraycpy(ly->sum, b + k, K));
  k += K;
  if (ns > ly->cap_series) {
    ly->cap_series = ns;
    PetscCall(PetscRealloc(sizeof(PetscReal) * ly->cap_series, &ly->series_t));
    PetscCall(PetscRealloc(sizeof(PetscReal) * ly->cap_series * K, &ly->series));
  }
  ly->nseries = ns;
  PetscCall(PetscArraycpy(ly->series_t, b + k, ns));
  k += ns;
  PetscCall(PetscArraycpy(ly->series, b + k, ns * K));
  k += ns * K;
  for (PetscInt j = 0; j < 4; j++) {
    PetscInt len;
    PetscCheck(k < n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The Lyapunov module's record in the checkpoint is damaged");
    len = (PetscInt)b[k++];
    PetscCall(SpamStatsDestroy(s[j]));
    if (len < 0) continue;
    PetscCheck(k + len <= n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The Lyapunov module's record in the checkpoint is damaged");
    PetscCall(SpamStatsLoad(len, b + k, s[j]));
    k += len;
  }
  PetscFunctionReturn(0);
}

/* New vectors at the present state (set-up, or a new state by SpamSimSetState), the sums started anew when the
   transient is over, and the module's monitor. Called where the monitors start; collective. */
PetscErrorCode SpamLyapunovStart(SpamSim sim)
{
  SpamLyapunov    ly = sim->lyap;
  PetscInt        K, nv = sim->particles.nvar, bs = sim->particles.nstate;
  PetscReal      *u, t, *logdiag;
  const PetscInt *id;
  SpamMonitorOps  ops = {NULL, LyapunovFinish, LyapunovJSON, LyapunovMonitorDestroy, LyapunovSave, LyapunovLoad};

  PetscFunctionBegin;
  if (!ly || !ly->K) PetscFunctionReturn(0);
  K = ly->K;
  if (!ly->sum) {
    PetscCall(PetscCalloc4(K, &ly->sum, K * K, &ly->G, K * K, &ly->R1, K * K, &ly->R2));
    ly->cap_series = 0;
  }
  PetscCall(SpamSimGetParticleIds(sim, &id));
  PetscCall(VecGetArray(sim->X, &u));
  for (PetscInt p = 0; p < sim->particles.nown && !sim->keep_tangent; p++) /* a restart keeps the checkpoint's vectors */
    for (PetscInt k = 0; k < K; k++)
      for (PetscInt c = 0; c < nv; c++) {
        PetscBool out                    = (PetscBool)(SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_WALL || (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_ATOM && c == SPAM_E(sim->model.dim)));
        u[p * bs + ly->off + k * nv + c] = out ? 0.0 : Hash01(sim->scene.seed, id[p], k, c);
      }
  PetscCall(PetscMalloc1(K, &logdiag));
  PetscCall(PetscArrayzero(logdiag, K));
  if (!sim->keep_tangent) PetscCall(SpamLyapunovOrthonormalize(sim, u, logdiag));
  PetscCall(PetscFree(logdiag));
  if (ly->trace_check && !sim->keep_tangent) PetscCall(SpamLyapunovTraceCheck(sim, u));
  PetscCall(TSGetTime(sim->ts, &t));
  ly->started = PETSC_FALSE;
  ly->steps   = 0;
  if (t >= ly->transient * (1.0 - 1e-12)) PetscCall(StartSums(sim, u, t));
  PetscCall(VecRestoreArray(sim->X, &u));
  PetscCall(TSRestartStep(sim->ts)); /* the vectors changed: no first-same-as-last reuse */
  ly->generation = -1;
  PetscCall(SpamSimMonitorAdd(sim, "lyapunov", &ops, ly));
  PetscFunctionReturn(0);
}

/* Before a step: with an adaptive step, tolerance vectors that keep the tangent slots out of the error norm
   (PETSc's weighted norms skip a component whose absolute and relative tolerances are both 0), made anew after
   every rebuild (the state may have been resized and reordered). */
PetscErrorCode SpamLyapunovPreStep(SpamSim sim)
{
  SpamLyapunov ly = sim->lyap;
  PetscReal    atol, rtol, *va, *vr;
  Vec          vatol, vrtol;
  PetscInt     n, bs = sim->particles.nstate;

  PetscFunctionBegin;
  if (!ly || !ly->K || !ly->adaptive || ly->generation == sim->layout.generation) PetscFunctionReturn(0);
  PetscCall(TSGetTolerances(sim->ts, &atol, NULL, &rtol, NULL));
  PetscCall(VecDuplicate(sim->X, &vatol));
  PetscCall(VecDuplicate(sim->X, &vrtol));
  PetscCall(VecGetLocalSize(sim->X, &n));
  PetscCall(VecGetArray(vatol, &va));
  PetscCall(VecGetArray(vrtol, &vr));
  for (PetscInt i = 0; i < n; i++) {
    PetscBool tangent = (PetscBool)(i % bs >= ly->off);
    va[i]             = tangent ? 0.0 : atol;
    vr[i]             = tangent ? 0.0 : rtol;
  }
  PetscCall(VecRestoreArray(vrtol, &vr));
  PetscCall(VecRestoreArray(vatol, &va));
  PetscCall(TSSetTolerances(sim->ts, atol, vatol, rtol, vrtol));
  PetscCall(VecDestroy(&vatol));
  PetscCall(VecDestroy(&vrtol));
  ly->generation = sim->layout.generation;
  PetscFunctionReturn(0);
}

static PetscErrorCode SeriesAppend(SpamLyapunov ly, PetscReal t)
{
  PetscInt K = ly->K;

  PetscFunctionBegin;
  if (ly->nrenorm % ly->stride) PetscFunctionReturn(0);
  if (ly->nseries == 2048) { /* keep every other point, and take every other from now on */
    for (PetscInt i = 0; i < ly->nseries / 2; i++) {
      ly->series_t[i] = ly->series_t[2 * i];
      PetscCall(PetscArraycpy(&ly->series[i * K], &ly->series[2 * i * K], K));
    }
    ly->nseries /= 2;
    ly->stride *= 2;
    if (ly->nrenorm % ly->stride) PetscFunctionReturn(0);
  }
  if (ly->nseries == ly->cap_series) {
    ly->cap_series = PetscMax(64, 2 * ly->cap_series);
    PetscCall(PetscRealloc(sizeof(PetscReal) * ly->cap_series, &ly->series_t));
    PetscCall(PetscRealloc(sizeof(PetscReal) * ly->cap_series * K, &ly->series));
  }
  ly->series_t[ly->nseries] = t;
  for (PetscInt k = 0; k < K; k++) ly->series[ly->nseries * K + k] = ly->sum[k] / (t - ly->t_start);
  ly->nseries++;
  PetscFunctionReturn(0);
}

/* After a step: every -spam_lyapunov_every steps the vectors are re-orthonormalised and, past the transient,
   their growth summed. Collective. */
PetscErrorCode SpamLyapunovPostStep(SpamSim sim)
{
  SpamLyapunov ly = sim->lyap;
  PetscReal   *u, t, *logdiag;
  PetscInt     K;

  PetscFunctionBegin;
  if (!ly || !ly->K) PetscFunctionReturn(0);
  K = ly->K;
  PetscCall(TSGetTime(sim->ts, &t));
  if (ly->started && !ly->trace_why[0] && t > ly->tr_t) { /* tr J at every step, by the trapezoid rule */
    const PetscReal *uc;
    PetscReal        tr;
    PetscCall(VecGetArrayRead(sim->X, &uc));
    PetscCall(SpamLyapunovTrace(sim, uc, NULL, &tr));
    PetscCall(VecRestoreArrayRead(sim->X, &uc));
    ly->tr_int += 0.5 * (ly->tr_prev + tr) * (t - ly->tr_t);
    ly->tr_prev = tr;
    ly->tr_t    = t;
  }
  if (++ly->steps % ly->every) PetscFunctionReturn(0);
  PetscCall(PetscCalloc1(K, &logdiag));
  PetscCall(VecGetArray(sim->X, &u));
  PetscCall(SpamLyapunovOrthonormalize(sim, u, logdiag));
  if (!ly->started) {
    if (t >= ly->transient * (1.0 - 1e-12)) PetscCall(StartSums(sim, u, t));
  } else if (t > ly->t_last) {
    PetscReal dt = t - ly->t_last, tot = 0.0, S;
    for (PetscInt k = 0; k < K; k++) {
      ly->sum[k] += logdiag[k];
      tot += logdiag[k];
    }
    PetscCall(SpamStatsPush(ly->first, logdiag[0] / dt));
    PetscCall(SpamStatsPush(ly->total, tot / dt));
    PetscCall(SumLogDensity(sim, u, &S));
    PetscCall(SpamStatsPush(ly->compress, ly->compress_factor * (S - ly->S_last) / dt));
    ly->S_last = S;
    if (!ly->trace_why[0]) {
      PetscCall(SpamStatsPush(ly->trace, ly->tr_int / dt));
      ly->tr_total += ly->tr_int;
      ly->tr_int = 0.0;
    }
    ly->t_last = t;
    ly->nrenorm++;
    PetscCall(SeriesAppend(ly, t));
  }
  PetscCall(VecRestoreArray(sim->X, &u));
  PetscCall(PetscFree(logdiag));
  PetscCall(TSRestartStep(sim->ts)); /* the vectors changed: no first-same-as-last reuse */
  PetscFunctionReturn(0);
}

static int CompareDescending(const void *a, const void *b)
{
  PetscReal x = *(const PetscReal *)a, y = *(const PetscReal *)b;

  return x < y ? 1 : (x > y ? -1 : 0);
}

static PetscErrorCode StatsErr(SpamStats s, PetscReal *err)
{
  PetscInt64      n;
  SpamStatsResult r;

  PetscFunctionBegin;
  *err = PETSC_MAX_REAL;
  PetscCall(SpamStatsGetCount(s, &n));
  if (n < 4) PetscFunctionReturn(0);
  PetscCall(SpamStatsCompute(s, &r));
  *err = r.err;
  PetscFunctionReturn(0);
}

/* The figures: exponents (largest first), lambda_max with its error, their sum, the Kaplan-Yorke dimension, the
   Kolmogorov-Sinai entropy (Pesin: the sum of the positive exponents), the compression rate <tr J>. */
/* How far the exponents still move: the spectrum at the end (lam, sorted) less the spectrum half way through the
   averaging window (the series point at or just past its middle, sorted alike). The time averages converge like
   1/t, so the difference is about their remaining error. Exponents that moved more than 1% of the largest in the
   second half are counted and the figures that rest on them named (lyapunov_not_converged), so that a run too short
   for its headline says so. */
static PetscErrorCode Convergence(SpamSim sim, SpamLyapunov ly, const PetscReal lam[])
{
  const PetscInt K    = ly->K;
  PetscReal      tmid = ly->t_start + 0.5 * (ly->t_last - ly->t_start), *half, *drift, tol = 0.01 * PetscAbsReal(lam[0]);
  PetscInt       m = -1, nbad = 0, nbad_small = 0, nbad_positive = 0;
  char           why[512] = "";

  PetscFunctionBegin;
  for (PetscInt i = 0; i < ly->nseries && m < 0; i++)
    if (ly->series_t[i] >= tmid - 1e-9 * (1.0 + PetscAbsReal(tmid))) m = i;
  if (m < 0 || ly->series_t[m] >= ly->t_last) PetscFunctionReturn(0); /* no point inside the window's second half */
  PetscCall(PetscMalloc2(K, &half, K, &drift));
  PetscCall(PetscArraycpy(half, &ly->series[m * K], K));
  qsort(half, (size_t)K, sizeof(PetscReal), CompareDescending);
  for (PetscInt k = 0; k < K; k++) {
    drift[k] = lam[k] - half[k];
    if (PetscAbsReal(drift[k]) <= tol) continue;
    nbad++;
    if (PetscAbsReal(lam[k]) < ly->zero_tol * PetscAbsReal(lam[0])) nbad_small++;
    if (lam[k] > 0.0) nbad_positive++;
  }
  PetscCall(SpamSimSetFigure(sim, "lyapunov_half_time", ly->series_t[m]));
  PetscCall(SpamSimSetFigureList(sim, "exponents_drift", K, drift));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_unconverged", (PetscReal)nbad));
  if (nbad) {
    PetscCall(PetscSNPrintf(why, sizeof(why), "%" PetscInt_FMT " of %" PetscInt_FMT " exponents moved more than 1%% of lyapunov_max between t = %g and t = %g (exponents_drift): lyapunov_sum%s%s%s not converged; run longer", nbad, K, (double)ly->series_t[m],
                            (double)ly->t_last, nbad_small ? ", lyapunov_near_zero, kaplan_yorke_dimension" : "", nbad_positive ? ", ks_entropy" : "", drift[0] > tol || drift[0] < -tol ? ", lyapunov_max" : ""));
    PetscCall(SpamSimSetFigureString(sim, "lyapunov_not_converged", why));
  }
  PetscCall(PetscFree2(half, drift));
  PetscFunctionReturn(0);
}

static PetscErrorCode LyapunovFinish(SpamMonitor mon, SpamSim sim)
{
  SpamLyapunov ly = (SpamLyapunov)mon->ctx;
  PetscInt     K = ly->K, nzero = 0, j;
  PetscReal    T = ly->started ? ly->t_last - ly->t_start : 0.0, *lam, sum = 0.0, ks = 0.0, acc, dky, err;

  PetscFunctionBegin;
  PetscCall(SpamSimSetFigure(sim, "lyapunov_vectors", (PetscReal)K));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_phase_dimension", (PetscReal)ly->nphase));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_time", T));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_renormalizations", (PetscReal)ly->nrenorm));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_jvp_evaluations", (PetscReal)ly->jvp_evals));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_jvp_exact", ly->jvp == SPAM_LYAPUNOV_JVP_EXACT ? 1.0 : 0.0));
  if (ly->jvp_check) PetscCall(SpamSimSetFigure(sim, "lyapunov_jvp_check_err", ly->jvp_check_err));
  {
    PetscReal s;
    PetscCall(MPIU_Allreduce(&ly->jvp_seconds, &s, 1, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sim)));
    PetscCall(SpamSimSetFigure(sim, "lyapunov_jvp_seconds", s)); /* the products alone, the slowest rank's */
  }
  if (T <= 0.0) PetscFunctionReturn(0);
  PetscCall(PetscMalloc1(K, &lam));
  for (PetscInt k = 0; k < K; k++) {
    lam[k] = ly->sum[k] / T;
    sum += lam[k];
    if (lam[k] > 0.0) ks += lam[k];
  }
  PetscCall(SpamSimSetFigure(sim, "lyapunov_max", lam[0])); /* the first vector's: the largest, in the limit */
  PetscCall(StatsErr(ly->first, &err));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_max_err", err));
  qsort(lam, (size_t)K, sizeof(PetscReal), CompareDescending);
  PetscCall(SpamSimSetFigureList(sim, "exponents", K, lam));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_sum", sum));
  PetscCall(StatsErr(ly->total, &err));
  PetscCall(SpamSimSetFigure(sim, "lyapunov_sum_err", err));
  PetscCall(SpamSimSetFigure(sim, "ks_entropy", ks));
  for (PetscInt k = 0; k < K; k++)
    if (PetscAbsReal(lam[k]) < ly->zero_tol * PetscAbsReal(lam[0])) nzero++;
  PetscCall(SpamSimSetFigure(sim, "lyapunov_near_zero", (PetscReal)nzero));
  PetscCall(Convergence(sim, ly, lam));
  /* Kaplan-Yorke: j the largest count whose partial sum is >= 0; D = j + sum_{i<=j} lambda_i / |lambda_{j+1}| (K
     when every partial sum is >= 0: then a lower bound) */
  acc = 0.0;
  for (j = 0; j < K && acc + lam[j] >= 0.0; j++) acc += lam[j];
  dky = j < K ? j + acc / PetscAbsReal(lam[j]) : (PetscReal)K;
  PetscCall(SpamSimSetFigure(sim, "kaplan_yorke_dimension", dky));
  /* the ln rho route where it applies (exact in time: a difference of sums), else the sweep's trapezoid sum */
  if (!ly->compress_why[0]) {
    PetscCall(SpamSimSetFigure(sim, "compression_rate", ly->compress_factor * (ly->S_last - ly->S_start) / T));
    PetscCall(StatsErr(ly->compress, &err));
    PetscCall(SpamSimSetFigure(sim, "compression_rate_err", err));
  } else if (!ly->trace_why[0]) {
    PetscCall(SpamSimSetFigure(sim, "compression_rate", ly->tr_total / T));
    PetscCall(StatsErr(ly->trace, &err));
    PetscCall(SpamSimSetFigure(sim, "compression_rate_err", err));
  } else {
    char why[300];
    PetscCall(PetscSNPrintf(why, sizeof(why), "not available: %s", ly->trace_why));
    PetscCall(SpamSimSetFigureString(sim, "compression_rate", why));
  }
  if (!ly->trace_why[0]) { /* the sweep's figure always, beside the other route's */
    PetscCall(SpamSimSetFigure(sim, "compression_rate_sweep", ly->tr_total / T));
    PetscCall(StatsErr(ly->trace, &err));
    PetscCall(SpamSimSetFigure(sim, "compression_rate_sweep_err", err));
  }
  PetscCall(PetscFree(lam));
  PetscFunctionReturn(0);
}

static void JSONNumber(FILE *fp, PetscReal v)
{
  if (PetscIsInfOrNanReal(v)) fprintf(fp, "null");
  else fprintf(fp, "%.17g", (double)v);
}

/* The running exponents (in vector order) at the re-orthonormalisations, thinned to at most 2048 points. */
static PetscErrorCode LyapunovJSON(SpamMonitor mon, SpamSim sim, FILE *fp)
{
  SpamLyapunov ly = (SpamLyapunov)mon->ctx;

  PetscFunctionBegin;
  (void)sim;
  if (!fp) PetscFunctionReturn(0);
  fprintf(fp, ",\n  \"lyapunov\": {\n    \"t_start\": ");
  JSONNumber(fp, ly->started ? ly->t_start : 0.0);
  fprintf(fp, ",\n    \"t\": [");
  for (PetscInt i = 0; i < ly->nseries; i++) {
    fprintf(fp, "%s", i ? ", " : "");
    JSONNumber(fp, ly->series_t[i]);
  }
  fprintf(fp, "],\n    \"exponents\": [");
  for (PetscInt i = 0; i < ly->nseries; i++) {
    fprintf(fp, "%s[", i ? ",\n      " : "");
    for (PetscInt k = 0; k < ly->K; k++) {
      fprintf(fp, "%s", k ? ", " : "");
      JSONNumber(fp, ly->series[i * ly->K + k]);
    }
    fprintf(fp, "]");
  }
  fprintf(fp, "]\n  }");
  PetscFunctionReturn(0);
}

PetscErrorCode SpamLyapunovDestroy(SpamLyapunov *lyp)
{
  SpamLyapunov ly;

  PetscFunctionBegin;
  if (!lyp || !*lyp) PetscFunctionReturn(0);
  ly = *lyp;
  PetscCall(PetscFree4(ly->sum, ly->G, ly->R1, ly->R2));
  PetscCall(PetscFree(ly->series_t));
  PetscCall(PetscFree(ly->series));
  PetscCall(PetscFree4(ly->up, ly->fp, ly->fm, ly->rate));
  PetscCall(PetscFree4(ly->tan, ly->dd, ly->dgrad, ly->dflux));
  PetscCall(SpamStatsDestroy(&ly->first));
  PetscCall(SpamStatsDestroy(&ly->total));
  PetscCall(SpamStatsDestroy(&ly->compress));
  PetscCall(SpamStatsDestroy(&ly->trace));
  PetscCall(PetscFree(*lyp));
  PetscFunctionReturn(0);
}
