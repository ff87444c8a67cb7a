/* Wall measures (seed section 6.2): heat into each wall, momentum and work exchanged with it, the bulk
   sigma_xy, their time averages with block errors and fluctuations, the energy and momentum balances, and
   time-averaged profiles across the channel. Everything comes from the ledgers the TS integrates, so the
   balances hold to rounding. */
#include <spam/impl/simimpl.h>
#include "../interact/body.h"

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
  w->n = w->cap = 0;
  PetscFunctionReturn(0);
}

/* Temperature, x velocity and density of the bulk binned across the channel. */
static PetscErrorCode WallsProfile(SpamSim sim, const PetscReal u[])
{
  SpamWallSeries *w = &sim->walls;
  PetscInt        B = w->profile_bins, dim = sim->dim, bs = sim->nstate, dir = w->profile_dir;
  PetscReal       lo = sim->box_lo[dir], hi = sim->box_hi[dir];

  PetscFunctionBegin;
  if (!w->prof_count) { PetscCall(PetscCalloc4(B, &w->prof_count, B, &w->prof_T, B, &w->prof_vx, B, &w->prof_rho)); }
  PetscCall(SpamPipelineObserveDensity(sim, u));
  for (PetscInt p = 0; p < sim->nown; p++) {
    PetscReal y = u[p * bs + dir] + sim->offset[p * dim + dir];
    PetscInt  b = (PetscInt)PetscFloorReal((y - lo) / (hi - lo) * B);
    if (sim->ptype[p] != SPAM_TYPE_FLUID || b < 0 || b >= B) continue;
    w->prof_count[b] += 1.0;
    w->prof_T[b] += sim->obs.T[p];
    w->prof_vx[b] += u[p * bs + SPAM_V(dim)];
    w->prof_rho[b] += sim->obs.rho[p];
  }
  w->profile_samples++;
  PetscFunctionReturn(0);
}

static PetscErrorCode WallsEnergyResidual(SpamSim, PetscReal *, PetscReal *);

static PetscErrorCode WallsObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  SpamWallSeries  *w   = &sim->walls;
  PetscInt         dim = sim->dim, bs = sim->nstate, G = w->ngroups, nv = 2 * G + G * dim + 2 + dim, step = o->step;
  PetscReal        loc[2 * SPAM_MAX_WALL_GROUPS + SPAM_MAX_WALL_GROUPS * SPAM_MAX_DIM + 2 + SPAM_MAX_DIM], glob[2 * SPAM_MAX_WALL_GROUPS + SPAM_MAX_WALL_GROUPS * SPAM_MAX_DIM + 2 + SPAM_MAX_DIM], m = sim->mass, t = o->t;
  const PetscReal *u     = o->u;
  PetscInt         nbulk = 0;

  PetscFunctionBegin;
  (void)mon;
  PetscCall(PetscArrayzero(loc, nv));
  for (PetscInt p = 0; p < sim->nown; p++) {
    const PetscReal *up = &u[p * bs], *lp = &u[p * bs + sim->nvar];
    if (sim->ptype[p] == SPAM_TYPE_WALL) {
      PetscInt g = sim->pgroup[p] - 1;
      if (g < 0 || g >= G) continue;
      loc[g] += lp[SPAM_LEDGER_HEAT(dim)];
      for (PetscInt d = 0; d < dim; d++) {
        loc[G + g] += up[SPAM_V(dim) + d] * lp[SPAM_LEDGER_IMPULSE(dim) + d]; /* the wall's velocity is constant */
        loc[2 * G + g * dim + d] += lp[SPAM_LEDGER_IMPULSE(dim) + d];
      }
    } else {
      PetscReal v2 = 0.0;
      nbulk++;
      loc[2 * G + G * dim] += lp[SPAM_LEDGER_SXY(dim)];
      for (PetscInt d = 0; d < dim; d++) {
        v2 += up[SPAM_V(dim) + d] * up[SPAM_V(dim) + d];
        loc[2 * G + G * dim + 2 + d] += m * up[SPAM_V(dim) + d];
      }
      loc[2 * G + G * dim + 1] += m * (0.5 * v2 + (sim->ptype[p] == SPAM_TYPE_FLUID ? up[SPAM_E(dim)] : 0.0));
      if (sim->has_gravity) loc[2 * G + G * dim + 1] += SpamIactBodyPotential(dim, m, sim->gravity, &up[SPAM_X(dim)]);
    }
  }
  PetscCall(MPIU_Allreduce(loc, glob, nv, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(MPIU_Allreduce(&nbulk, &w->nbulk, 1, MPIU_INT, MPI_SUM, PetscObjectComm((PetscObject)sim)));
  PetscCall(WallsPush(w, dim, t, glob));
  if (w->profile_bins > 0 && t >= sim->average_after && step % w->profile_every == 0) PetscCall(WallsProfile(sim, u));
  /* for the stability monitor: the balance's residual, whose growth tells an integration blowing up */
  o->has_balance = PETSC_TRUE;
  PetscCall(WallsEnergyResidual(sim, &o->balance_residual, &o->balance_scale));
  PetscFunctionReturn(0);
}

/* Mean rate of a ledger over [k0, n-1], the standard error from nblock block means, and the relative rms
   fluctuation of its averages over intervals of length tau. */
static void RateStats(const SpamWallSeries *w, const PetscReal *x, PetscInt stride, PetscInt k0, PetscReal tau, PetscReal *mean, PetscReal *err, PetscReal *fluct)
{
  PetscInt  n = w->n, nblock = 10, nint = 0;
  PetscReal T = w->t[n - 1] - w->t[k0], s = 0.0, s2 = 0.0, f = 0.0, f2 = 0.0;

  *mean = T > 0.0 ? (x[(n - 1) * stride] - x[k0 * stride]) / T : 0.0;
  for (PetscInt b = 0; b < nblock; b++) {
    PetscInt a = k0 + (n - 1 - k0) * b / nblock, e = k0 + (n - 1 - k0) * (b + 1) / nblock;
    if (e <= a) continue;
    PetscReal r = (x[e * stride] - x[a * stride]) / (w->t[e] - w->t[a]);
    s += r;
    s2 += r * r;
  }
  *err = nblock > 1 ? PetscSqrtReal(PetscMax(0.0, (s2 / nblock - PetscSqr(s / nblock)) / (nblock - 1))) : 0.0;
  for (PetscInt a = k0, e = k0; e < n; e++) {
    if (w->t[e] - w->t[a] >= tau * (1.0 - 1e-9) && tau > 0.0) {
      PetscReal r = (x[e * stride] - x[a * stride]) / (w->t[e] - w->t[a]);
      f += r;
      f2 += r * r;
      nint++;
      a = e;
    }
  }
  *fluct = (nint > 1 && f != 0.0) ? PetscSqrtReal(PetscMax(0.0, f2 / nint - PetscSqr(f / nint))) / PetscAbsReal(f / nint) : 0.0;
}

static PetscErrorCode WallsFinish(SpamMonitor mon, SpamSim sim)
{
  SpamWallSeries *w   = &sim->walls;
  PetscInt        dim = sim->dim, G = w->ngroups, n = w->n, k0 = 0;
  PetscReal       mean[2], err[2], fl[2], imean[2], ierr[2], ifl[2], wmean[2], werr[2], wfl[2], smean, serr, sfl;
  PetscReal      *diff, dE, dW = 0.0, dH = 0.0, pbal = 0.0;

  PetscFunctionBegin;
  (void)mon;
  if (n < 2 || G != 2) PetscFunctionReturn(0);
  while (k0 < n - 2 && w->t[k0] < sim->average_after) k0++;
  for (PetscInt g = 0; g < 2; g++) {
    RateStats(w, &w->heat[g], G, k0, sim->flux_interval, &mean[g], &err[g], &fl[g]);
    RateStats(w, &w->impulse[g * dim], G * dim, k0, sim->flux_interval, &imean[g], &ierr[g], &ifl[g]);
    RateStats(w, &w->work[g], G, k0, sim->flux_interval, &wmean[g], &werr[g], &wfl[g]);
  }
  /* heat flux: the mean of what the top wall takes in and the bottom wall gives out */
  PetscCall(PetscMalloc1(n, &diff));
  for (PetscInt k = 0; k < n; k++) diff[k] = 0.5 * (w->heat[k * G + 1] - w->heat[k * G + 0]);
  {
    PetscReal m_, e_, f_;
    RateStats(w, diff, 1, k0, sim->flux_interval, &m_, &e_, &f_);
    PetscCall(SpamSimSetFigure(sim, "heat_flux", m_));
    PetscCall(SpamSimSetFigure(sim, "heat_flux_err", e_));
    PetscCall(SpamSimSetFigure(sim, "heat_flux_fluct_rel", f_));
    for (PetscInt k = 0; k < n; k++) diff[k] = 0.5 * (w->impulse[(k * G + 0) * dim] - w->impulse[(k * G + 1) * dim]);
    RateStats(w, diff, 1, k0, sim->flux_interval, &m_, &e_, &f_);
    PetscCall(SpamSimSetFigure(sim, "wall_momentum_transfer", m_));
    PetscCall(SpamSimSetFigure(sim, "wall_momentum_transfer_err", e_));
    PetscCall(SpamSimSetFigure(sim, "wall_momentum_transfer_fluct_rel", f_));
    for (PetscInt k = 0; k < n; k++) diff[k] = w->heat[k * G + 0] + w->heat[k * G + 1];
    RateStats(w, diff, 1, k0, sim->flux_interval, &m_, &e_, &f_);
    PetscCall(SpamSimSetFigure(sim, "heat_extracted", m_));
    PetscCall(SpamSimSetFigure(sim, "heat_extracted_err", e_));
    for (PetscInt k = 0; k < n; k++) diff[k] = -(w->work[k * G + 0] + w->work[k * G + 1]);
    RateStats(w, diff, 1, k0, sim->flux_interval, &m_, &e_, &f_);
    PetscCall(SpamSimSetFigure(sim, "wall_work", m_));
    PetscCall(SpamSimSetFigure(sim, "wall_work_err", e_));
    if (m_ != 0.0) {
      PetscReal heat, found;
      PetscBool has;
      PetscCall(SpamSimGetFigure(sim, "heat_extracted", &heat, &has));
      found = heat / m_;
      PetscCall(SpamSimSetFigure(sim, "heat_extracted_over_work", found));
    }
  }
  PetscCall(PetscFree(diff));
  PetscCall(SpamSimSetFigure(sim, "heat_into_bottom_wall", mean[0]));
  PetscCall(SpamSimSetFigure(sim, "heat_into_top_wall", mean[1]));
  PetscCall(SpamSimSetFigure(sim, "force_x_on_bottom_wall", imean[0]));
  PetscCall(SpamSimSetFigure(sim, "force_x_on_top_wall", imean[1]));
  PetscCall(SpamSimSetFigure(sim, "force_x_on_bottom_wall_fluct_rel", ifl[0]));
  PetscCall(SpamSimSetFigure(sim, "heat_into_top_wall_fluct_rel", fl[1]));
  PetscCall(SpamSimSetFigure(sim, "heat_into_top_wall_err", err[1]));
  PetscCall(SpamSimSetFigure(sim, "heat_into_bottom_wall_err", err[0]));
  PetscCall(SpamSimSetFigure(sim, "heat_imbalance", mean[0] + mean[1])); /* zero in a steady state without work */
  if (w->nbulk > 0) {
    RateStats(w, w->sxy, 1, k0, sim->flux_interval, &smean, &serr, &sfl);
    PetscCall(SpamSimSetFigure(sim, "bulk_sigma_xy", smean / w->nbulk));
    PetscCall(SpamSimSetFigure(sim, "bulk_sigma_xy_err", serr / w->nbulk));
    PetscCall(SpamSimSetFigure(sim, "bulk_sigma_xy_fluct_rel", sfl));
  }
  PetscCall(SpamSimSetFigure(sim, "average_from_time", w->t[k0]));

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
    bal -= w->nbulk * sim->mass * sim->gravity[d] * (w->t[n - 1] - w->t[0]); /* gravity's impulse on the bulk */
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
  SpamWallSeries *w = &sim->walls;
  PetscInt        B = w->profile_bins;
  PetscReal      *c, *T, *vx, *rho, lo = sim->box_lo[w->profile_dir], hi = sim->box_hi[w->profile_dir];
  const char     *names[4] = {"T", "vx", "rho", "count"};

  PetscFunctionBegin;
  (void)mon;
  if (fp && w->n) { /* the ledgers' series, thinned to ~2000 points: heat into, force on and work on each wall */
    PetscInt    every = w->n > 2000 ? (w->n + 1999) / 2000 : 1, G = w->ngroups, dim = sim->dim;
    const char *wall[2] = {"bottom", "top"};
    fprintf(fp, ",\n  \"wall_series\": {\n    \"t\": [");
    for (PetscInt k = 0; k < w->n; k += every) fprintf(fp, "%s%.10g", k ? ", " : "", (double)w->t[k]);
    fprintf(fp, "]");
    for (PetscInt g = 0; g < G && g < 2; g++) {
      fprintf(fp, ",\n    \"heat_%s\": [", wall[g]);
      for (PetscInt k = 0; k < w->n; k += every) fprintf(fp, "%s%.12g", k ? ", " : "", (double)w->heat[k * G + g]);
      fprintf(fp, "],\n    \"impulse_x_%s\": [", wall[g]);
      for (PetscInt k = 0; k < w->n; k += every) fprintf(fp, "%s%.12g", k ? ", " : "", (double)w->impulse[(k * G + g) * dim]);
      fprintf(fp, "],\n    \"work_%s\": [", wall[g]);
      for (PetscInt k = 0; k < w->n; k += every) fprintf(fp, "%s%.12g", k ? ", " : "", (double)w->work[k * G + g]);
      fprintf(fp, "]");
    }
    fprintf(fp, ",\n    \"sigma_xy_bulk_integral\": [");
    for (PetscInt k = 0; k < w->n; k += every) fprintf(fp, "%s%.12g", k ? ", " : "", (double)w->sxy[k]);
    fprintf(fp, "],\n    \"bulk_energy\": [");
    for (PetscInt k = 0; k < w->n; k += every) fprintf(fp, "%s%.12g", k ? ", " : "", (double)w->ebulk[k]);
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
    for (PetscInt b = 0; b < B; b++) fprintf(fp, "%s%.10g", b ? ", " : "", (double)(lo + (b + 0.5) * (hi - lo) / B));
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
  SpamWallSeries *w = &sim->walls;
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

PetscErrorCode SpamMonitorAddWalls(SpamSim sim)
{
  SpamMonitorOps ops = {WallsObserve, WallsFinish, WallsJSON, NULL};

  PetscFunctionBegin;
  if (!sim->has_walls) PetscFunctionReturn(0);
  PetscCall(SpamSimMonitorAdd(sim, "walls", &ops, NULL));
  PetscFunctionReturn(0);
}
