/* Observers: the energy and momentum series of a run, the monitor, the twin separation, and the
   figures computed from them at the end. */
#include <spam/impl/simimpl.h>

static PetscErrorCode SeriesPush(SpamSeries *s, PetscInt step, PetscReal t, const SpamEnergies *en, PetscReal sep)
{
  PetscFunctionBegin;
  if (s->n == s->cap) {
    s->cap = PetscMax(2 * s->cap, 256);
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->t));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->kinetic));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->internal));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->potential));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->total));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->pmax));
    PetscCall(PetscRealloc(sizeof(PetscReal) * s->cap, &s->twin_sep));
    PetscCall(PetscRealloc(sizeof(PetscInt) * s->cap, &s->step));
  }
  s->step[s->n]      = step;
  s->t[s->n]         = t;
  s->kinetic[s->n]   = en->kinetic;
  s->internal[s->n]  = en->internal;
  s->potential[s->n] = en->potential;
  s->total[s->n]     = en->total;
  s->pmax[s->n]      = PetscMax(PetscAbsReal(en->momentum[0]), PetscMax(PetscAbsReal(en->momentum[1]), PetscAbsReal(en->momentum[2])));
  s->twin_sep[s->n]  = sep;
  s->n++;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSeriesDestroy(SpamSeries *s)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(s->t));
  PetscCall(PetscFree(s->kinetic));
  PetscCall(PetscFree(s->internal));
  PetscCall(PetscFree(s->potential));
  PetscCall(PetscFree(s->total));
  PetscCall(PetscFree(s->pmax));
  PetscCall(PetscFree(s->twin_sep));
  PetscCall(PetscFree(s->step));
  s->n = s->cap = 0;
  PetscFunctionReturn(0);
}

/* Separation of two runs of the same particles: Euclidean distance in configuration space and the largest
   coordinate difference, matched by particle id (positions are unwrapped, so no minimum image). */
PetscErrorCode SpamSimCompare(SpamSim a, SpamSim b, PetscReal *dist, PetscReal *maxdiff)
{
  MPI_Comm         comm = PetscObjectComm((PetscObject)a);
  PetscInt         dim = a->dim, N = a->nglobal;
  PetscReal       *xa, *xb, *ga, *gb, d2 = 0.0, mx = 0.0;
  const PetscReal *u;
  const PetscInt  *id;
  SpamSim          sims[2] = {a, b};

  PetscFunctionBegin;
  PetscCheck(a->nglobal == b->nglobal && a->dim == b->dim, comm, PETSC_ERR_ARG_INCOMP, "Twin runs must have the same particles");
  PetscCall(PetscCalloc4(N * dim, &xa, N * dim, &xb, N * dim, &ga, N * dim, &gb));
  for (PetscInt s = 0; s < 2; s++) {
    PetscReal *x = s ? xb : xa;
    PetscCall(SpamSimGetParticleIds(sims[s], &id));
    PetscCall(VecGetArrayRead(sims[s]->X, &u));
    for (PetscInt p = 0; p < sims[s]->nown; p++)
      for (PetscInt d = 0; d < dim; d++) x[id[p] * dim + d] = u[p * sims[s]->nstate + d];
    PetscCall(VecRestoreArrayRead(sims[s]->X, &u));
  }
  PetscCall(MPIU_Allreduce(xa, ga, N * dim, MPIU_REAL, MPIU_SUM, comm));
  PetscCall(MPIU_Allreduce(xb, gb, N * dim, MPIU_REAL, MPIU_SUM, comm));
  for (PetscInt k = 0; k < N * dim; k++) {
    PetscReal dd = ga[k] - gb[k];
    d2 += dd * dd;
    mx = PetscMax(mx, PetscAbsReal(dd));
  }
  PetscCall(PetscFree4(xa, xb, ga, gb));
  if (dist) *dist = PetscSqrtReal(d2);
  if (maxdiff) *maxdiff = mx;
  PetscFunctionReturn(0);
}

/* Time-step estimates from the last pass 1 and the present speeds: sound (CFL 0.25 h / (c + |v|)) and the
   diffusion limits of viscosity (0.125 rho h^2 / eta) and conduction (0.125 rho h^2 / (m kappa)), h the range. */
static PetscErrorCode ObserveTimeStep(SpamSim sim, const PetscReal u[])
{
  PetscReal loc[3] = {sim->stage_c2max, 0.0, -sim->stage_rhomin}, glob[3], h = sim->h, c, dt;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < sim->nown; p++) {
    PetscReal v2 = 0.0;
    if (sim->ptype[p] == SPAM_TYPE_WALL) continue;
    for (PetscInt d = 0; d < sim->dim; d++) v2 += PetscSqr(u[p * sim->nstate + SPAM_V(sim->dim) + d]);
    loc[1] = PetscMax(loc[1], v2);
  }
  PetscCall(MPIU_Allreduce(loc, glob, 3, MPIU_REAL, MPIU_MAX, PetscObjectComm((PetscObject)sim)));
  sim->vmax2 = glob[1];                                                      /* for the step control's cap on adaptive steps */
  if (!sim->has_fluid || -glob[2] >= PETSC_MAX_REAL) PetscFunctionReturn(0); /* no pass 1 yet */
  c = PetscSqrtReal(glob[0]) + PetscSqrtReal(glob[1]);
  if (c > 0.0) sim->dt_sound = PetscMin(sim->dt_sound, 0.25 * h / c);
  if (sim->eta > 0.0) sim->dt_viscous = PetscMin(sim->dt_viscous, 0.125 * (-glob[2]) * h * h / sim->eta);
  if (sim->kappa > 0.0) sim->dt_conductive = PetscMin(sim->dt_conductive, 0.125 * (-glob[2]) * h * h / (sim->mass * sim->kappa));
  PetscCall(TSGetTimeStep(sim->ts, &dt));
  if (!sim->dt_warned && dt > PetscMin(sim->dt_sound, PetscMin(sim->dt_viscous, sim->dt_conductive))) {
    sim->dt_warned = PETSC_TRUE;
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "WARNING: -ts_dt %g exceeds the time-step estimate %g (sound %g, viscous %g, conductive %g)\n", (double)dt, (double)PetscMin(sim->dt_sound, PetscMin(sim->dt_viscous, sim->dt_conductive)),
                          (double)sim->dt_sound, (double)sim->dt_viscous, (double)sim->dt_conductive));
  }
  PetscFunctionReturn(0);
}

/* Instability, detected by the run itself: energy growth past -spam_blowup_energy, a NaN, or a particle
   leaving the box across a wall-bounded (non-periodic) side. The run then stops cleanly and says why. */
static PetscErrorCode ObserveStability(SpamSim sim, PetscInt step, const SpamEnergies *en, const PetscReal u[])
{
  PetscInt loc = 0, glob;

  PetscFunctionBegin;
  if (sim->unstable) PetscFunctionReturn(0);
  if (PetscIsInfOrNanReal(en->total)) loc = 2;
  else if (sim->has_walls) { /* walls do work and take heat: judge the energy balance instead */ PetscReal res, scale;
    PetscCall(SpamWallsEnergyResidual(sim, &res, &scale));
    if (PetscIsInfOrNanReal(res)) loc = 2;
    else if (PetscAbsReal(res) > sim->blowup_energy * scale) loc = 1;
  } else if (sim->series.n && PetscAbsReal(en->total - sim->series.total[0]) > sim->blowup_energy * PetscAbsReal(sim->series.total[0])) loc = 1;
  if (!loc && sim->stage_eos_invalid) loc = 5; /* the last pass 1 met a state its EOS cannot hold */
  for (PetscInt p = 0; p < sim->nown && !loc; p++)
    for (PetscInt d = 0; d < sim->dim; d++) {
      PetscReal x = u[p * sim->nstate + d];
      if (PetscIsInfOrNanReal(x)) loc = 2;
      else if (!sim->periodic[d] && (x < sim->box_lo[d] - sim->rlist || x > sim->box_hi[d] + sim->rlist)) loc = 3;
    }
  PetscCall(MPIU_Allreduce(&loc, &glob, 1, MPIU_INT, MPI_MAX, PetscObjectComm((PetscObject)sim)));
  if (glob) {
    const char *why[]    = {"", "energy growth past -spam_blowup_energy", "a NaN in the state", "a particle left the box", "a particle jumped past the skin", "a density and energy outside the range of the equation of state -spam_eos"};
    sim->unstable        = PETSC_TRUE;
    sim->unstable_step   = step;
    sim->unstable_reason = glob;
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "UNSTABLE at step %" PetscInt_FMT ": %s; the run stops here\n", step, why[glob]));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamObserve(SpamSim sim, PetscInt step, PetscReal t)
{
  SpamEnergies en;
  PetscReal    sep = 0.0, maxdiff = 0.0;

  PetscFunctionBegin;
  if (sim->series.n && sim->series.step[sim->series.n - 1] >= step) PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(SPAM_Observe, 0, 0, 0, 0));
  PetscCall(SpamSimGetEnergies(sim, &en));
  if (sim->twin) {
    PetscBool iso;
    PetscCall(SpamSimCompare(sim, sim->twin, &sep, &maxdiff));
    PetscCall(PetscStrcmp(sim->twin_type, "isomorph", &iso));
    if (iso) sep = maxdiff; /* the isomorph is judged by its largest coordinate difference */
  }
  PetscCall(SpamWallsObserve(sim, step, t));
  {
    const PetscReal *u;
    PetscCall(VecGetArrayRead(sim->X, &u));
    PetscCall(ObserveStability(sim, step, &en, u));
    PetscCall(ObserveTimeStep(sim, u));
    PetscCall(VecRestoreArrayRead(sim->X, &u));
  }
  PetscCall(SeriesPush(&sim->series, step, t, &en, sep));
  if (sim->monitor_every > 0 && step % sim->monitor_every == 0) {
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "%6" PetscInt_FMT " t %10.4f  kinetic %.12e  internal %.12e  potential %.12e  total %.15e  |P| %.3e", step, (double)t, (double)en.kinetic, (double)en.internal, (double)en.potential,
                          (double)en.total, (double)sim->series.pmax[sim->series.n - 1]));
    if (sim->twin) PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "  twin %.3e", (double)sep));
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "\n"));
  }
  PetscCall(PetscLogEventEnd(SPAM_Observe, 0, 0, 0, 0));
  if (sim->output && (step == 0 || (sim->output_every > 0 && step % sim->output_every == 0))) {
    PetscCall(SpamOutputWrite(sim));
    sim->output_last_step = step;
  }
  PetscFunctionReturn(0);
}

/* Figures of the whole run from the series. */
PetscErrorCode SpamObserveFinish(SpamSim sim)
{
  SpamSeries *s = &sim->series;
  PetscReal   e0, drift = 0.0, pmax = 0.0, umean = 0.0, uvar = 0.0, tmean = 0.0, stt = 0.0, stu = 0.0;
  PetscInt    n = s->n, k0 = 0, nav;

  PetscFunctionBegin;
  if (!n) PetscFunctionReturn(0);
  e0 = s->total[0];
  while (k0 < n - 1 && s->t[k0] < sim->average_after) k0++;
  nav = n - k0;
  for (PetscInt k = 0; k < n; k++) {
    drift = PetscMax(drift, PetscAbsReal(s->total[k] - e0));
    pmax  = PetscMax(pmax, s->pmax[k]);
  }
  for (PetscInt k = k0; k < n; k++) {
    umean += s->internal[k] / nav;
    tmean += s->t[k] / nav;
  }
  for (PetscInt k = k0; k < n; k++) {
    uvar += PetscSqr(s->internal[k] - umean) / nav;
    stt += PetscSqr(s->t[k] - tmean);
    stu += (s->t[k] - tmean) * (s->internal[k] - umean);
  }
  PetscCall(SpamSimSetFigure(sim, "steps", (PetscReal)s->step[n - 1]));
  PetscCall(SpamSimSetFigure(sim, "time", s->t[n - 1]));
  PetscCall(SpamSimSetFigure(sim, "energy_total_initial", e0));
  PetscCall(SpamSimSetFigure(sim, "energy_drift_rel", e0 != 0.0 ? drift / PetscAbsReal(e0) : drift));
  PetscCall(SpamSimSetFigure(sim, "energy_final_rel", e0 != 0.0 ? (s->total[n - 1] - e0) / PetscAbsReal(e0) : s->total[n - 1]));
  PetscCall(SpamSimSetFigure(sim, "momentum_max", pmax));
  PetscCall(SpamSimSetFigure(sim, "unstable", sim->unstable ? 1.0 : 0.0));
  if (sim->unstable) {
    PetscCall(SpamSimSetFigure(sim, "unstable_step", (PetscReal)sim->unstable_step));
    PetscCall(SpamSimSetFigure(sim, "unstable_reason", (PetscReal)sim->unstable_reason));
  }
  {
    PetscReal dt, est = PetscMin(sim->dt_sound, PetscMin(sim->dt_viscous, sim->dt_conductive));
    PetscCall(TSGetTimeStep(sim->ts, &dt));
    PetscCall(SpamSimSetFigure(sim, "dt", dt));
    if (est < PETSC_MAX_REAL) {
      PetscCall(SpamSimSetFigure(sim, "dt_estimate", est));
      PetscCall(SpamSimSetFigure(sim, "dt_over_estimate", dt / est));
      if (sim->dt_sound < PETSC_MAX_REAL) PetscCall(SpamSimSetFigure(sim, "dt_estimate_sound", sim->dt_sound));
      if (sim->dt_viscous < PETSC_MAX_REAL) PetscCall(SpamSimSetFigure(sim, "dt_estimate_viscous", sim->dt_viscous));
      if (sim->dt_conductive < PETSC_MAX_REAL) PetscCall(SpamSimSetFigure(sim, "dt_estimate_conductive", sim->dt_conductive));
    }
  }
  if (sim->has_fluid && umean != 0.0) {
    PetscReal slope = stt > 0.0 ? stu / stt : 0.0;
    PetscCall(SpamSimSetFigure(sim, "internal_energy_mean", umean));
    PetscCall(SpamSimSetFigure(sim, "internal_energy_rms_rel", PetscSqrtReal(uvar) / PetscAbsReal(umean)));
    PetscCall(SpamSimSetFigure(sim, "internal_energy_slope", slope));
    /* the drift a linear fit gives over the whole run, relative to the mean */
    PetscCall(SpamSimSetFigure(sim, "internal_energy_drift_rel", slope * (s->t[n - 1] - s->t[k0]) / PetscAbsReal(umean)));
    PetscCall(SpamSimSetFigure(sim, "average_from_time", s->t[k0]));
  }
  PetscCall(SpamWallsFinish(sim));
  if (sim->twin) {
    PetscBool iso;
    PetscCall(PetscStrcmp(sim->twin_type, "isomorph", &iso));
    if (iso) {
      PetscReal maxdiff = 0.0, maxdiff200 = 0.0;
      PetscInt  within = s->step[n - 1];
      for (PetscInt k = 0; k < n; k++) {
        maxdiff = PetscMax(maxdiff, s->twin_sep[k]);
        if (s->step[k] <= 200) maxdiff200 = PetscMax(maxdiff200, s->twin_sep[k]);
        if (s->twin_sep[k] > sim->twin_tol && within == s->step[n - 1]) within = s->step[k] - 1;
      }
      PetscCall(SpamSimSetFigure(sim, "isomorph_max_position_diff", maxdiff200));
      PetscCall(SpamSimSetFigure(sim, "isomorph_max_position_diff_run", maxdiff));
      PetscCall(SpamSimSetFigure(sim, "isomorph_steps_within_tol", (PetscReal)within));
      PetscCall(SpamSimSetFigure(sim, "isomorph_tol", sim->twin_tol));
    } else {
      PetscReal unity = -1.0;
      for (PetscInt k = 0; k < n; k++)
        if (s->twin_sep[k] >= 1.0) {
          unity = (PetscReal)s->step[k];
          break;
        }
      PetscCall(SpamSimSetFigure(sim, "chaos_initial_offset", sim->twin_offset));
      PetscCall(SpamSimSetFigure(sim, "chaos_steps_to_unity", unity));
      PetscCall(SpamSimSetFigure(sim, "chaos_separation_final", s->twin_sep[n - 1]));
    }
  }
  PetscFunctionReturn(0);
}
