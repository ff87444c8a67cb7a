/* Wall measures (seed section 6.2): heat into each wall, momentum and work exchanged with it, the bulk
   sigma_xy, their time averages with block errors and fluctuations, the energy and momentum balances, and
   time-averaged profiles across the channel. Everything comes from the ledgers the TS integrates, so the
   balances hold to rounding. */
#include <spam/impl/simimpl.h>
#include "../interact/body.h"

/* One element of a JSON list: null for what JSON cannot hold (an unstable run's inf or NaN). */
static void JSONItem(FILE *fp, PetscInt k, PetscReal v, int digits)
{
  if (k) fprintf(fp, ", ");
  if (PetscIsInfOrNanReal(v)) fprintf(fp, "null");
  else fprintf(fp, "%.*g", digits, (double)v);
}

static PetscErrorCode WallsPush(SpamWallSeries *w, PetscInt dim, PetscReal t, const PetscReal *vals)
{
  PetscInt G = w->ngroups;

  PetscFunctionBegin;
  if (w->n == w->cap) {
    w->cap = PetscMax(2 * w->cap, 256);
    PetscCall(PetscRealloc(sizeof(PetscReal) * w->cap, &w->t));
    PetscCall(PetscRealloc(sizeof(PetscReal) * w->cap * G, &w->heat));
    PetscCall(PetscRealloc(sizeof(PetscReal) * w->cap * G * dim, &w->impulse));
    PetscCall(PetscRealloc(sizeof(PetscReal) * w->cap * G, &w->work));
    PetscCall(PetscRealloc(sizeof(PetscReal) * w->cap, &w->sxy));
    PetscCall(PetscRealloc(sizeof(PetscReal) * w->cap, &w->ebulk));
    PetscCall(PetscRealloc(sizeof(PetscReal) * w->cap * dim, &w->pbulk));
  }
  w->t[w->n] = t;
  for (PetscInt g = 0; g < G; g++) {
    w->heat[w->n * G + g] = vals[g];
    w->work[w->n * G + g] = vals[G + g];
    for (PetscInt d = 0; d < dim; d++) w->impulse[(w->n * G + g) * dim + d] = vals[2 * G + g * dim + d];
  }
  w->sxy[w->n]   = vals[2 * G + G * dim];
  w->ebulk[w->n] = vals[2 * G + G * dim + 1];
  for (PetscInt d = 0; d < dim; d++) w->pbulk[w->n * dim + d] = vals[2 * G + G * dim + 2 + d];
  w->n++;
  PetscFunctionReturn(0);
}

/* A scene's walls, for the walls monitor: the wall groups, and the profiles across the channel (bins, 0: none;
   the direction across; every how many steps). */
PetscErrorCode SpamWallsSetGroups(SpamSim sim, PetscInt ngroups)
{
  PetscFunctionBegin;
  sim->mon.walls.ngroups = ngroups;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamWallsSetProfiles(SpamSim sim, PetscInt bins, PetscInt dir, PetscInt every)
{
  PetscFunctionBegin;
  PetscCheck(bins >= 0 && every >= 1, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_profile_bins must be >= 0 and -spam_profile_every >= 1");
  sim->mon.walls.profile_bins  = bins;
  sim->mon.walls.profile_dir   = dir;
  sim->mon.walls.profile_every = every;
  PetscFunctionReturn(0);
}

/* A channel scene's geometry and walls, for the continuum's values of its figures (monitor/theory.c). */
PetscErrorCode SpamWallsSetChannel(SpamSim sim, const SpamChannelWalls *channel)
{
  PetscFunctionBegin;
  sim->mon.walls.channel     = *channel;
  sim->mon.walls.has_channel = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* found: the scene is a channel, which set its walls */
PetscErrorCode SpamWallsGetChannel(SpamSim sim, SpamChannelWalls *channel, PetscBool *found)
{
  PetscFunctionBegin;
  *found = sim->mon.walls.has_channel;
  if (*found) *channel = sim->mon.walls.channel;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamWallsDestroy(SpamWallSeries *w)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(w->t));
  PetscCall(PetscFree(w->heat));
  PetscCall(PetscFree(w->impulse));
  PetscCall(PetscFree(w->work));
  PetscCall(PetscFree(w->sxy));
  PetscCall(PetscFree(w->ebulk));
  PetscCall(PetscFree(w->pbulk));
  PetscCall(PetscFree4(w->prof_count, w->prof_T, w->prof_vx, w->prof_rho));
  for (PetscInt r = 0; r < SPAM_WALL_NRATES; r++) PetscCall(SpamStatsDestroy(&w->rate[r]));
  w->rate_started = PETSC_FALSE;
  w->n = w->cap = 0;
  PetscFunctionReturn(0);
}

/* Temperature, x velocity and density of the bulk binned across the channel. */
static PetscErrorCode WallsProfile(SpamSim sim, const PetscReal u[])
{
  SpamWallSeries *w = &sim->mon.walls;
  PetscInt        B = w->profile_bins, dim = sim->model.dim, bs = sim->particles.nstate, dir = w->profile_dir;
  PetscReal       lo = sim->particles.box_lo[dir], hi = sim->particles.box_hi[dir];

  PetscFunctionBegin;
  if (!w->prof_count) { PetscCall(PetscCalloc4(B, &w->prof_count, B, &w->prof_T, B, &w->prof_vx, B, &w->prof_rho)); }
  PetscCall(SpamPipelineObserveDensity(sim, u));
  for (PetscInt p = 0; p < sim->particles.nown; p++) {
    PetscReal y = u[p * bs + dir] + sim->particles.offset[p * dim + dir];
    PetscInt  b = (PetscInt)PetscFloorReal((y - lo) / (hi - lo) * B);
    if (SpamTypeClass(sim, sim->stage.ptype[p]) != SPAM_TYPE_FLUID || b < 0 || b >= B) continue;
    w->prof_count[b] += 1.0;
    w->prof_T[b] += sim->obs.T[p];
    w->prof_vx[b] += u[p * bs + SPAM_V(dim)];
    w->prof_rho[b] += sim->obs.rho[p];
  }
  w->profile_samples++;
  PetscFunctionReturn(0);
}

static PetscErrorCode WallsEnergyResidual(SpamSim, PetscReal *, PetscReal *);

/* The two-wall channel's figures as running integrals at the last observation: the mean of the heat the top wall
   takes and the bottom wall gives (heat flux), the mean of the x impulses (momentum transfer), the heat extracted,
   the walls' work, each wall's heat and x force, and the bulk's sigma_xy per particle. Their rates over successive
   intervals go to the statistics module. */
static const char *const WallRateNames[SPAM_WALL_NRATES] = {"heat_flux", "wall_momentum_transfer", "heat_extracted", "wall_work", "heat_into_bottom_wall", "heat_into_top_wall", "force_x_on_bottom_wall", "force_x_on_top_wall", "bulk_sigma_xy"};

static void WallIntegrals(const SpamWallSeries *w, PetscInt dim, PetscInt k, PetscReal c[])
{
  const PetscInt G = w->ngroups;

  c[0] = 0.5 * (w->heat[k * G + 1] - w->heat[k * G + 0]);
  c[1] = 0.5 * (w->impulse[(k * G + 0) * dim] - w->impulse[(k * G + 1) * dim]);
  c[2] = w->heat[k * G + 0] + w->heat[k * G + 1];
  c[3] = -(w->work[k * G + 0] + w->work[k * G + 1]);
  c[4] = w->heat[k * G + 0];
  c[5] = w->heat[k * G + 1];
  c[6] = w->impulse[(k * G + 0) * dim];
  c[7] = w->impulse[(k * G + 1) * dim];
  c[8] = w->nbulk > 0 ? w->sxy[k] / w->nbulk : 0.0;
}

/* One sample of every rate per -spam_flux_interval (every observation if it is 0). */
static PetscErrorCode WallsPushRates(SpamSim sim, PetscReal t)
{
  SpamWallSeries *w = &sim->mon.walls;
  PetscReal       c[SPAM_WALL_NRATES];

  PetscFunctionBegin;
  WallIntegrals(w, sim->model.dim, w->n - 1, c);
  if (!w->rate_started) {
    SpamStatsOptions opt;
    PetscReal        dt;
    PetscCall(SpamMonitorStatsOptions(sim, t, SPAM_STATS_START_MSER, &opt, &dt));
    for (PetscInt r = 0; r < SPAM_WALL_NRATES; r++) {
      PetscCall(SpamStatsCreate(sim->mon.flux_interval > 0.0 ? sim->mon.flux_interval : dt, &opt, &w->rate[r]));
      w->rate_last[r] = c[r];
    }
    w->rate_last_t  = t;
    w->rate_started = PETSC_TRUE;
    PetscFunctionReturn(0);
  }
  if (t - w->rate_last_t < sim->mon.flux_interval * (1.0 - 1e-9) || t <= w->rate_last_t) PetscFunctionReturn(0);
  for (PetscInt r = 0; r < SPAM_WALL_NRATES; r++) {
    PetscCall(SpamStatsPush(w->rate[r], (c[r] - w->rate_last[r]) / (t - w->rate_last_t)));
    w->rate_last[r] = c[r];
  }
  w->rate_last_t = t;
  PetscFunctionReturn(0);
}

static PetscErrorCode WallsObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  SpamWallSeries  *w   = &sim->mon.walls;
  PetscInt         dim = sim->model.dim, bs = sim->particles.nstate, G = w->ngroups, nv = 2 * G + G * dim + 2 + dim, step = o->step;
  PetscReal        loc[2 * SPAM_MAX_WALL_GROUPS + SPAM_MAX_WALL_GROUPS * SPAM_MAX_DIM + 2 + SPAM_MAX_DIM], glob[2 * SPAM_MAX_WALL_GROUPS + SPAM_MAX_WALL_GROUPS * SPAM_MAX_DIM + 2 + SPAM_MAX_DIM], mbulk = 0.0, t = o->t;
  const PetscReal *u     = o->u;
  PetscInt         nbulk = 0;

  PetscFunctionBegin;
  (void)mon;
  PetscCall(PetscArrayzero(loc, nv));
  for (PetscInt p = 0; p < sim->particles.nown; p++) {
    const PetscReal *up = &u[p * bs], *lp = &u[p * bs + sim->particles.nvar];
    if (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_WALL) {
      PetscInt g = sim->stage.pgroup[p] - 1;
      if (g < 0 || g >= G) continue;
      loc[g] += lp[SPAM_LEDGER_HEAT(dim)];
      for (PetscInt d = 0; d < dim; d++) {
        loc[G + g] += up[SPAM_V(dim) + d] * lp[SPAM_LEDGER_IMPULSE(dim) + d]; /* the wall's velocity is constant */
        loc[2 * G + g * dim + d] += lp[SPAM_LEDGER_IMPULSE(dim) + d];
      }
    } else {
      PetscReal v2 = 0.0, m = sim->model.mass_typed ? sim->model.type_mass[sim->stage.ptype[p]] : sim->model.mass;
      nbulk++;
      mbulk += m;
      loc[2 * G + G * dim] += lp[SPAM_LEDGER_SXY(dim)];
      for (PetscInt d = 0; d < dim; d++) {
        v2 += up[SPAM_V(dim) + d] * up[SPAM_V(dim) + d];
        loc[2 * G + G * dim + 2 + d] += m * up[SPAM_V(dim) + d];
      }
      loc[2 * G + G * dim + 1] += m * (0.5 * v2 + (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_FLUID ? up[SPAM_E(dim)] : 0.0));
      if (sim->model.gravity_params->on) loc[2 * G + G * dim + 1] += SpamIactBodyPotential(dim, m, sim->model.gravity_params->g, &up[SPAM_X(dim)]);
    }
  }
  for (PetscInt k = 0; k < sim->particles.nglobal_slots && sim->particles.ncarrier_local; k++) { /* a thermostat's reservoir, the heat its friction took, counts with the bulk */
    PetscBool same;
    PetscCall(PetscStrcmp(sim->particles.global_names[k], "thermostat_reservoir", &same));
    if (same) loc[2 * G + G * dim + 1] += u[sim->particles.nown * bs + k];
  }
  PetscCall(MPIU_Allreduce(loc, glob, nv, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  if (sim->model.has_atoms) { /* the bulk's energy holds the pair potential, of atom-wall pairs too (walls book no share) */
    PetscReal epair, eterms;
    PetscCall(SpamPipelineObservePotential(sim, u, &epair, &eterms));
    glob[2 * G + G * dim + 1] += epair;
  }
  PetscCall(MPIU_Allreduce(&nbulk, &w->nbulk, 1, MPIU_INT, MPI_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(MPIU_Allreduce(&mbulk, &w->mbulk, 1, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(WallsPush(w, dim, t, glob));
  if (w->profile_bins > 0 && t >= sim->mon.average_after && step % w->profile_every == 0) PetscCall(WallsProfile(sim, u));
  if (G == 2) PetscCall(WallsPushRates(sim, t));
  /* for the stability monitor: the balance's residual, whose growth tells an integration blowing up */
  o->has_balance = PETSC_TRUE;
  PetscCall(WallsEnergyResidual(sim, &o->balance_residual, &o->balance_scale));
  PetscFunctionReturn(0);
}

/* The rates' time averages: the start chosen by MSER on the heat flux and on the momentum transfer (the later of
   the two, at or after -spam_average_after), every rate averaged from there, its error from its integrated
   autocorrelation time (<figure>_err, <figure>_tau), its relative fluctuation over -spam_flux_interval, and the
   ratio of heat to work with the error of a ratio of correlated means. */
static PetscErrorCode WallsFinish(SpamMonitor mon, SpamSim sim)
{
  SpamWallSeries *w   = &sim->mon.walls;
  PetscInt        dim = sim->model.dim, G = w->ngroups, n = w->n;
  PetscReal       dE, dW = 0.0, dH = 0.0, pbal = 0.0, start = sim->mon.average_after;
  SpamStatsResult res[SPAM_WALL_NRATES];
  PetscBool       short_run = PETSC_FALSE;
  PetscInt64      count;
  const char     *rule;

  PetscFunctionBegin;
  (void)mon;
  if (n < 2 || G != 2 || !w->rate_started) PetscFunctionReturn(0);
  PetscCall(SpamStatsGetCount(w->rate[0], &count));
  if (count < 2) PetscFunctionReturn(0);
  if (w->rate_last_t - sim->mon.flux_interval <= sim->mon.average_after) {
    /* the run ended before -spam_average_after: every interval is averaged, and the errors are only lower bounds */
    start     = PETSC_MIN_REAL;
    short_run = PETSC_TRUE;
  } else {
    for (PetscInt r = 0; r < 2; r++) {
      PetscCall(SpamStatsCompute(w->rate[r], &res[r]));
      start = PetscMax(start, res[r].average_from_time);
    }
  }
  /* one start for every rate, so that ratios and balances compare the same interval */
  rule = start == PETSC_MIN_REAL ? "all (the run ended before -spam_average_after)" : (start > sim->mon.average_after ? "mser (the later of the heat flux's and the momentum transfer's MSER-5 starts)" : "fixed (-spam_average_after)");
  for (PetscInt r = 0; r < SPAM_WALL_NRATES; r++) {
    char name[SPAM_NAME_LEN];
    PetscCall(SpamStatsSetStart(w->rate[r], SPAM_STATS_START_FIXED, start));
    PetscCall(SpamStatsCompute(w->rate[r], &res[r]));
    if (res[r].too_short) short_run = PETSC_TRUE;
    if (r == 8 && w->nbulk <= 0) continue;
    PetscCall(SpamSimSetFigure(sim, WallRateNames[r], res[r].mean));
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_err", WallRateNames[r]));
    PetscCall(SpamSimSetFigure(sim, name, res[r].err));
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_tau", WallRateNames[r]));
    PetscCall(SpamSimSetFigure(sim, name, res[r].tau));
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_fluct_rel", WallRateNames[r]));
    PetscCall(SpamSimSetFigure(sim, name, res[r].mean != 0.0 ? PetscSqrtReal(res[r].var) / PetscAbsReal(res[r].mean) : 0.0));
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_average_from_time", WallRateNames[r]));
    PetscCall(SpamSimSetFigure(sim, name, res[r].average_from_time));
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_average_rule", WallRateNames[r]));
    PetscCall(SpamSimSetFigureString(sim, name, rule));
  }
  if (res[3].mean != 0.0) {
    PetscReal cov, q, qerr;
    PetscCall(SpamStatsCovariance(w->rate[2], w->rate[3], &cov));
    PetscCall(SpamStatsRatio(&res[2], &res[3], cov, &q, &qerr));
    PetscCall(SpamSimSetFigure(sim, "heat_extracted_over_work", q));
    PetscCall(SpamSimSetFigure(sim, "heat_extracted_over_work_err", qerr));
  }
  PetscCall(SpamSimSetFigure(sim, "heat_imbalance", res[4].mean + res[5].mean)); /* zero in a steady state without work */
  PetscCall(SpamSimSetFigure(sim, "average_from_time", res[0].average_from_time));
  PetscCall(SpamSimSetFigureString(sim, "average_rule", rule));
  PetscCall(SpamSimSetFigure(sim, "average_err_lower_bound", short_run ? 1.0 : 0.0));

  /* balances over the whole run: the bulk's energy changes by the walls' work minus the heat they take,
     and its momentum by minus their impulse */
  dE = w->ebulk[n - 1] - w->ebulk[0];
  for (PetscInt g = 0; g < G; g++) {
    dW += -(w->work[(n - 1) * G + g] - w->work[g]);
    dH += w->heat[(n - 1) * G + g] - w->heat[g];
  }
  for (PetscInt d = 0; d < dim; d++) {
    PetscReal bal = w->pbulk[(n - 1) * dim + d] - w->pbulk[d];
    for (PetscInt g = 0; g < G; g++) bal += w->impulse[((n - 1) * G + g) * dim + d] - w->impulse[g * dim + d];
    bal -= (sim->model.mass_typed ? w->mbulk : w->nbulk * sim->model.mass) * sim->model.gravity_params->g[d] * (w->t[n - 1] - w->t[0]); /* gravity's impulse on the bulk */
    pbal = PetscMax(pbal, PetscAbsReal(bal));
  }
  PetscCall(SpamSimSetFigure(sim, "bulk_energy_change", dE));
  /* kinetic energy is quadratic in the state, so this balance holds to integrator accuracy (the momentum
     balance, linear, to rounding); relative to the bulk's energy, like the energy drift */
  PetscCall(SpamSimSetFigure(sim, "energy_accounting_error", dE - (dW - dH)));
  PetscCall(SpamSimSetFigure(sim, "energy_accounting_error_rel", PetscAbsReal(dE - (dW - dH)) / PetscAbsReal(w->ebulk[0])));
  PetscCall(SpamSimSetFigure(sim, "momentum_balance_error", pbal));
  PetscFunctionReturn(0);
}

/* The ledgers' series and the time-averaged profiles, as JSON members. */
static PetscErrorCode WallsJSON(SpamMonitor mon, SpamSim sim, FILE *fp)
{
  SpamWallSeries *w = &sim->mon.walls;
  PetscInt        B = w->profile_bins;
  PetscReal      *c, *T, *vx, *rho, lo = sim->particles.box_lo[w->profile_dir], hi = sim->particles.box_hi[w->profile_dir];
  const char     *names[4] = {"T", "vx", "rho", "count"};

  PetscFunctionBegin;
  (void)mon;
  if (fp && w->n) { /* the ledgers' series, thinned to ~2000 points: heat into, force on and work on each wall */
    PetscInt    every = w->n > 2000 ? (w->n + 1999) / 2000 : 1, G = w->ngroups, dim = sim->model.dim;
    const char *wall[2] = {"bottom", "top"};
    fprintf(fp, ",\n  \"wall_series\": {\n    \"t\": [");
    for (PetscInt k = 0; k < w->n; k += every) JSONItem(fp, k, w->t[k], 10);
    fprintf(fp, "]");
    for (PetscInt g = 0; g < G && g < 2; g++) {
      fprintf(fp, ",\n    \"heat_%s\": [", wall[g]);
      for (PetscInt k = 0; k < w->n; k += every) JSONItem(fp, k, w->heat[k * G + g], 12);
      fprintf(fp, "],\n    \"impulse_x_%s\": [", wall[g]);
      for (PetscInt k = 0; k < w->n; k += every) JSONItem(fp, k, w->impulse[(k * G + g) * dim], 12);
      fprintf(fp, "],\n    \"work_%s\": [", wall[g]);
      for (PetscInt k = 0; k < w->n; k += every) JSONItem(fp, k, w->work[k * G + g], 12);
      fprintf(fp, "]");
    }
    fprintf(fp, ",\n    \"sigma_xy_bulk_integral\": [");
    for (PetscInt k = 0; k < w->n; k += every) JSONItem(fp, k, w->sxy[k], 12);
    fprintf(fp, "],\n    \"bulk_energy\": [");
    for (PetscInt k = 0; k < w->n; k += every) JSONItem(fp, k, w->ebulk[k], 12);
    fprintf(fp, "]\n  }");
  }
  if (!w->prof_count || !w->profile_samples) PetscFunctionReturn(0);
  PetscCall(PetscMalloc4(B, &c, B, &T, B, &vx, B, &rho));
  PetscCall(MPIU_Allreduce(w->prof_count, c, B, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(MPIU_Allreduce(w->prof_T, T, B, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(MPIU_Allreduce(w->prof_vx, vx, B, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(MPIU_Allreduce(w->prof_rho, rho, B, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  if (fp) {
    PetscReal *cols[4] = {T, vx, rho, c};
    fprintf(fp, ",\n  \"profiles\": {\n    \"samples\": %d,\n    \"y\": [", (int)w->profile_samples);
    for (PetscInt b = 0; b < B; b++) JSONItem(fp, b, (lo + (b + 0.5) * (hi - lo) / B), 10);
    fprintf(fp, "]");
    for (PetscInt q = 0; q < 4; q++) {
      fprintf(fp, ",\n    \"%s\": [", names[q]);
      for (PetscInt b = 0; b < B; b++) {
        PetscReal v = q == 3 ? c[b] / w->profile_samples : (c[b] > 0 ? cols[q][b] / c[b] : 0.0);
        fprintf(fp, "%s", b ? ", " : "");
        if (q < 3 && c[b] == 0) fprintf(fp, "null");
        else fprintf(fp, "%.10g", (double)v);
      }
      fprintf(fp, "]");
    }
    fprintf(fp, "\n  }");
  }
  PetscCall(PetscFree4(c, T, vx, rho));
  PetscFunctionReturn(0);
}

/* The energy balance's residual at the last observation: bulk energy change minus (wall work - heat); its
   growth, not the bulk energy's (which driven flows change), tells an integration blowing up. */
static PetscErrorCode WallsEnergyResidual(SpamSim sim, PetscReal *res, PetscReal *scale)
{
  SpamWallSeries *w = &sim->mon.walls;
  PetscInt        G = w->ngroups, n = w->n;
  PetscReal       dW = 0.0, dH = 0.0;

  PetscFunctionBegin;
  *res   = 0.0;
  *scale = n ? PetscAbsReal(w->ebulk[0]) : 1.0;
  if (n < 2) PetscFunctionReturn(0);
  for (PetscInt g = 0; g < G; g++) {
    dW += -(w->work[(n - 1) * G + g] - w->work[g]);
    dH += w->heat[(n - 1) * G + g] - w->heat[g];
  }
  *res = w->ebulk[n - 1] - w->ebulk[0] - (dW - dH);
  PetscFunctionReturn(0);
}

/* For a checkpoint: a header (groups, series length, bulk count, profile samples and bins, rates started, the
   rates' last time and integrals), the series, the profiles summed over the ranks, the rates' statistics, each
   record after its length. Collective (the profiles are this rank's sums until the summary adds them). */
enum {
  WH_G = 0,
  WH_N,
  WH_NBULK,
  WH_PSAMPLES,
  WH_PBINS,
  WH_RSTARTED,
  WH_RLAST_T,
  WH_RLAST,
  WH_NHEAD = WH_RLAST + SPAM_WALL_NRATES
};

static PetscErrorCode WallsSave(SpamMonitor mon, SpamSim sim, PetscInt *n, PetscReal **buf)
{
  SpamWallSeries *w   = &sim->mon.walls;
  PetscInt        dim = sim->model.dim, G = w->ngroups, N = w->n, B = w->prof_count ? w->profile_bins : 0, m, k, ns[SPAM_WALL_NRATES] = {0};
  PetscReal      *b, *st[SPAM_WALL_NRATES] = {NULL};

  PetscFunctionBegin;
  (void)mon;
  m = WH_NHEAD + N * (3 + 2 * G + G * dim + dim) + 4 * B;
  for (PetscInt r = 0; r < SPAM_WALL_NRATES && w->rate_started; r++) {
    PetscCall(SpamStatsSave(w->rate[r], &ns[r], &st[r]));
    m += 1 + ns[r];
  }
  PetscCall(PetscMalloc1(m, &b));
  b[WH_G]        = (PetscReal)G;
  b[WH_N]        = (PetscReal)N;
  b[WH_NBULK]    = (PetscReal)w->nbulk;
  b[WH_PSAMPLES] = (PetscReal)w->profile_samples;
  b[WH_PBINS]    = (PetscReal)B;
  b[WH_RSTARTED] = w->rate_started ? 1.0 : 0.0;
  b[WH_RLAST_T]  = w->rate_last_t;
  for (PetscInt r = 0; r < SPAM_WALL_NRATES; r++) b[WH_RLAST + r] = w->rate_last[r];
  k = WH_NHEAD;
  PetscCall(PetscArraycpy(b + k, w->t, N));
  k += N;
  PetscCall(PetscArraycpy(b + k, w->heat, N * G));
  k += N * G;
  PetscCall(PetscArraycpy(b + k, w->impulse, N * G * dim));
  k += N * G * dim;
  PetscCall(PetscArraycpy(b + k, w->work, N * G));
  k += N * G;
  PetscCall(PetscArraycpy(b + k, w->sxy, N));
  k += N;
  PetscCall(PetscArraycpy(b + k, w->ebulk, N));
  k += N;
  PetscCall(PetscArraycpy(b + k, w->pbulk, N * dim));
  k += N * dim;
  if (B) {
    PetscCall(PetscArraycpy(b + k, w->prof_count, B));
    PetscCall(PetscArraycpy(b + k + B, w->prof_T, B));
    PetscCall(PetscArraycpy(b + k + 2 * B, w->prof_vx, B));
    PetscCall(PetscArraycpy(b + k + 3 * B, w->prof_rho, B));
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, b + k, 4 * B, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
    k += 4 * B;
  }
  for (PetscInt r = 0; r < SPAM_WALL_NRATES && w->rate_started; r++) {
    b[k++] = (PetscReal)ns[r];
    PetscCall(PetscArraycpy(b + k, st[r], ns[r]));
    k += ns[r];
    PetscCall(PetscFree(st[r]));
  }
  *n   = k;
  *buf = b;
  PetscFunctionReturn(0);
}

/* ... and back: rank 0 holds the profiles' sums, the others start theirs from zero */
static PetscErrorCode WallsLoad(SpamMonitor mon, SpamSim sim, PetscInt n, const PetscReal b[])
{
  SpamWallSeries *w   = &sim->mon.walls;
  PetscInt        dim = sim->model.dim, G, N, B, k = WH_NHEAD;
  PetscMPIInt     rank;

  PetscFunctionBegin;
  (void)mon;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)sim), &rank));
  PetscCheck(n >= WH_NHEAD, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The walls monitor's record in the checkpoint is damaged");
  G = (PetscInt)b[WH_G];
  N = (PetscInt)b[WH_N];
  B = (PetscInt)b[WH_PBINS];
  PetscCheck(G == w->ngroups && N >= 0 && (B == 0 || B == w->profile_bins) && n >= WH_NHEAD + N * (3 + 2 * G + G * dim + dim) + 4 * B, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The walls monitor's record in the checkpoint does not fit this run's %" PetscInt_FMT " walls and %" PetscInt_FMT " profile bins", w->ngroups, w->profile_bins);
  w->nbulk           = (PetscInt)b[WH_NBULK];
  w->profile_samples = (PetscInt)b[WH_PSAMPLES];
  w->rate_last_t     = b[WH_RLAST_T];
  for (PetscInt r = 0; r < SPAM_WALL_NRATES; r++) w->rate_last[r] = b[WH_RLAST + r];
  w->n = w->cap = N;
  PetscCall(PetscMalloc1(N * G + 1, &w->heat));
  PetscCall(PetscMalloc1(N * G * dim + 1, &w->impulse));
  PetscCall(PetscMalloc1(N * G + 1, &w->work));
  PetscCall(PetscMalloc1(N + 1, &w->t));
  PetscCall(PetscMalloc1(N + 1, &w->sxy));
  PetscCall(PetscMalloc1(N + 1, &w->ebulk));
  PetscCall(PetscMalloc1(N * dim + 1, &w->pbulk));
  PetscCall(PetscArraycpy(w->t, b + k, N));
  k += N;
  PetscCall(PetscArraycpy(w->heat, b + k, N * G));
  k += N * G;
  PetscCall(PetscArraycpy(w->impulse, b + k, N * G * dim));
  k += N * G * dim;
  PetscCall(PetscArraycpy(w->work, b + k, N * G));
  k += N * G;
  PetscCall(PetscArraycpy(w->sxy, b + k, N));
  k += N;
  PetscCall(PetscArraycpy(w->ebulk, b + k, N));
  k += N;
  PetscCall(PetscArraycpy(w->pbulk, b + k, N * dim));
  k += N * dim;
  if (B) {
    PetscCall(PetscCalloc4(B, &w->prof_count, B, &w->prof_T, B, &w->prof_vx, B, &w->prof_rho));
    if (!rank) {
      PetscCall(PetscArraycpy(w->prof_count, b + k, B));
      PetscCall(PetscArraycpy(w->prof_T, b + k + B, B));
      PetscCall(PetscArraycpy(w->prof_vx, b + k + 2 * B, B));
      PetscCall(PetscArraycpy(w->prof_rho, b + k + 3 * B, B));
    }
    k += 4 * B;
  }
  w->rate_started = (PetscBool)(b[WH_RSTARTED] != 0.0);
  for (PetscInt r = 0; r < SPAM_WALL_NRATES && w->rate_started; r++) {
    PetscInt ns;
    PetscCheck(k < n && (ns = (PetscInt)b[k]) >= 0 && k + 1 + ns <= n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The walls monitor's record in the checkpoint is damaged");
    PetscCall(SpamStatsLoad(ns, b + k + 1, &w->rate[r]));
    k += 1 + ns;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddWalls(SpamSim sim)
{
  SpamMonitorOps ops = {WallsObserve, WallsFinish, WallsJSON, NULL, WallsSave, WallsLoad};

  PetscFunctionBegin;
  if (!sim->model.has_walls) PetscFunctionReturn(0);
  PetscCall(SpamSimMonitorAdd(sim, "walls", &ops, NULL));
  PetscFunctionReturn(0);
}
