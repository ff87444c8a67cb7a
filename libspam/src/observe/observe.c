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
  PetscCall(SeriesPush(&sim->series, step, t, &en, sep));
  PetscCall(SpamWallsObserve(sim, step, t));
  if (sim->monitor_every > 0 && step % sim->monitor_every == 0) {
    PetscCall(PetscPrintf(PetscObjectComm((PetscObject)sim), "%6" PetscInt_FMT " t %10.4f  kinetic %.12e  internal %.12e  potential %.12e  total %.15e  |P| %.3e", step, (double)t, (double)en.kinetic, (double)en.internal, (double)en.potential, (double)en.total, (double)sim->series.pmax[sim->series.n - 1]));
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
      PetscInt  within  = s->step[n - 1];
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
