/* The twin monitor: a second run in lockstep (the chaos offset or the MD isomorph), its separation from the
   main run after every step, and the figures of the chaos and isomorphism experiments (seed section 5). */
#include <spam/impl/simimpl.h>

typedef struct {
  PetscInt   n, cap;
  PetscInt  *step;
  PetscReal *sep;
  PetscBool  isomorph;
} Twin;

/*@C
  SpamSimCompare - Measures the separation of two runs of the same particles, matched by id (positions are
  unwrapped, so no minimum image)

  Collective

  Input Parameters:
+ a - one simulation
- b - the other

  Output Parameters:
+ dist - the Euclidean distance in configuration space
- maxdiff - the largest coordinate difference

  Level: intermediate

.seealso: SpamSimSolve()
@*/
PetscErrorCode SpamSimCompare(SpamSim a, SpamSim b, PetscReal *dist, PetscReal *maxdiff)
{
  MPI_Comm         comm = PetscObjectComm((PetscObject)a);
  PetscInt         dim = a->model.dim, N = a->particles.nglobal;
  PetscReal       *xa, *xb, *ga, *gb, d2 = 0.0, mx = 0.0;
  const PetscReal *u;
  const PetscInt  *id;
  SpamSim          sims[2] = {a, b};

  PetscFunctionBegin;
  PetscCheck(a->particles.nglobal == b->particles.nglobal && a->model.dim == b->model.dim, comm, PETSC_ERR_ARG_INCOMP, "Twin runs must have the same particles");
  PetscCall(PetscCalloc4(N * dim, &xa, N * dim, &xb, N * dim, &ga, N * dim, &gb));
  for (PetscInt s = 0; s < 2; s++) {
    PetscReal *x = s ? xb : xa;
    PetscCall(SpamSimGetParticleIds(sims[s], &id));
    PetscCall(VecGetArrayRead(sims[s]->X, &u));
    for (PetscInt p = 0; p < sims[s]->particles.nown; p++)
      for (PetscInt d = 0; d < dim; d++) x[id[p] * dim + d] = u[p * sims[s]->particles.nstate + d];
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

static PetscErrorCode TwinObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  Twin     *tw = (Twin *)mon->ctx;
  PetscReal sep, maxdiff;

  PetscFunctionBegin;
  PetscCall(SpamSimCompare(sim, sim->twin, &sep, &maxdiff));
  o->twin_separation = tw->isomorph ? maxdiff : sep; /* the isomorph is judged by its largest coordinate difference */
  if (tw->n == tw->cap) {
    tw->cap = PetscMax(2 * tw->cap, 256);
    PetscCall(PetscRealloc(sizeof(PetscInt) * tw->cap, &tw->step));
    PetscCall(PetscRealloc(sizeof(PetscReal) * tw->cap, &tw->sep));
  }
  tw->step[tw->n] = o->step;
  tw->sep[tw->n]  = o->twin_separation;
  tw->n++;
  PetscFunctionReturn(0);
}

static PetscErrorCode TwinFinish(SpamMonitor mon, SpamSim sim)
{
  Twin    *tw = (Twin *)mon->ctx;
  PetscInt n  = tw->n;

  PetscFunctionBegin;
  if (!n) PetscFunctionReturn(0);
  if (tw->isomorph) {
    PetscReal maxdiff = 0.0, maxdiff200 = 0.0;
    PetscInt  within = tw->step[n - 1];
    for (PetscInt k = 0; k < n; k++) {
      maxdiff = PetscMax(maxdiff, tw->sep[k]);
      if (tw->step[k] <= 200) maxdiff200 = PetscMax(maxdiff200, tw->sep[k]);
      if (tw->sep[k] > sim->twin_tol && within == tw->step[n - 1]) within = tw->step[k] - 1;
    }
    PetscCall(SpamSimSetFigure(sim, "isomorph_max_position_diff", maxdiff200));
    PetscCall(SpamSimSetFigure(sim, "isomorph_max_position_diff_run", maxdiff));
    PetscCall(SpamSimSetFigure(sim, "isomorph_steps_within_tol", (PetscReal)within));
    PetscCall(SpamSimSetFigure(sim, "isomorph_tol", sim->twin_tol));
  } else {
    PetscReal unity = -1.0;
    for (PetscInt k = 0; k < n; k++)
      if (tw->sep[k] >= 1.0) {
        unity = (PetscReal)tw->step[k];
        break;
      }
    PetscCall(SpamSimSetFigure(sim, "chaos_initial_offset", sim->twin_offset));
    PetscCall(SpamSimSetFigure(sim, "chaos_steps_to_unity", unity));
    PetscCall(SpamSimSetFigure(sim, "chaos_separation_final", tw->sep[n - 1]));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode TwinDestroy(SpamMonitor mon)
{
  Twin *tw = (Twin *)mon->ctx;

  PetscFunctionBegin;
  PetscCall(PetscFree(tw->step));
  PetscCall(PetscFree(tw->sep));
  PetscCall(PetscFree(mon->ctx));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamMonitorAddTwin(SpamSim sim)
{
  Twin          *tw;
  SpamMonitorOps ops = {TwinObserve, TwinFinish, NULL, TwinDestroy, NULL, NULL};

  PetscFunctionBegin;
  if (!sim->twin) PetscFunctionReturn(0);
  PetscCall(PetscNew(&tw));
  PetscCall(PetscStrcmp(sim->twin_type, "isomorph", &tw->isomorph));
  PetscCall(SpamSimMonitorAdd(sim, "twin", &ops, tw));
  PetscFunctionReturn(0);
}
