/* A term as the next ones will be written (surface tension's energy form): one file and one registration line,
   with its own interaction range 2h, a vector summed at 2h and refreshed on the ghosts, and a second pair sum at
   2h that reads it. Here the vector is Brookshaw's delta_i = sum_j W(r_ij) r_ij, with W the model's weight
   function stretched to 2h, and the term is the energy U = (c/2) sum_i |delta_i|^2, whose force is
     F_i = -dU/dx_i = -c sum_j M_ij (delta_i - delta_j),   M_ij = W I + (W'/r) r_ij r_ij^T,
   antisymmetric pair by pair. The program registers it (SpamTermRegister), runs the scene on the command line
   with -spam_widetest_c C, and asserts what could fail: E = kinetic + internal + U is conserved to -max_drift (a
   wrong force, a missing or stale ghost delta breaks it), the momentum to rounding, U is not small (the term
   acts); -write FILE / -compare FILE -rtol R (state_compare.h) check 2 ranks against 1. */
#include <spam/impl/simimpl.h>
#include "state_compare.h"

typedef struct {
  PetscReal c;
  PetscInt  slot; /* the first of dim registered ghost fields: delta */
} WideTest;

/* W and W' of the weight function stretched to range 2h: w_2h(r) = w_h(r/2) / 2^d */
static inline void Wide(const SpamModel *model, PetscReal r, PetscReal *W, PetscReal *dW)
{
  PetscReal w, dw, s = 1.0;
  for (PetscInt d = 0; d < model->dim; d++) s *= 0.5;
  SpamKernelEvaluate(model->kernel, 0.5 * r, &w, &dw);
  *W  = s * w;
  *dW = 0.5 * s * dw;
}

/* delta of the owned particles over the lists of range 2h, into out (stride nout, from slot) */
static void Delta(const SpamModel *model, const SpamStage *st, const PetscReal x[], PetscReal out[], PetscInt nout, PetscInt slot)
{
  const PetscInt       dim = model->dim, nvar = 2 * dim + 1;
  const SpamNeighbors *nb = st->nbr_wide;

  for (PetscInt i = 0; i < st->nown; i++)
    for (PetscInt d = 0; d < dim; d++) out[i * nout + slot + d] = 0.0;
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    for (PetscInt i = 0; i < st->nown; i++)
      for (PetscInt q = start[i]; q < start[i + 1]; q++) {
        PetscInt  j = nbr[q];
        PetscReal dx[SPAM_MAX_DIM], r2 = 0.0, W, dW;
        for (PetscInt d = 0; d < dim; d++) {
          dx[d] = x[i * nvar + d] - x[j * nvar + d];
          r2 += dx[d] * dx[d];
        }
        Wide(model, PetscSqrtReal(r2), &W, &dW);
        for (PetscInt d = 0; d < dim; d++) {
          out[i * nout + slot + d] += W * dx[d];
          if (!pass) out[j * nout + slot + d] -= W * dx[d];
        }
      }
  }
}

static PetscErrorCode WideSetFromOptions(SpamTerm term, SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  WideTest *wt = (WideTest *)term->data;

  PetscFunctionBegin;
  (void)sim;
  PetscCall(PetscOptionsReal("-spam_widetest_c", "Test term: the coefficient c of U = (c/2) sum |delta|^2 (0: off)", "test_term_wide", wt->c, &wt->c, NULL));
  PetscFunctionReturn(0);
}

static PetscErrorCode WideSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  WideTest  *wt           = (WideTest *)term->data;
  const char names[3][16] = {"delta_x", "delta_y", "delta_z"};

  PetscFunctionBegin;
  *active = (PetscBool)(wt->c != 0.0 && sim->model.has_fluid);
  if (!*active) PetscFunctionReturn(0);
  term->range = 2.0 * sim->model.h;
  for (PetscInt d = 0; d < sim->model.dim; d++) {
    PetscInt slot;
    PetscCall(SpamSimRegisterGhostField(sim, names[d], &slot));
    if (!d) wt->slot = slot;
    PetscCheck(slot == wt->slot + d, PETSC_COMM_SELF, PETSC_ERR_PLIB, "delta's ghost fields are not contiguous");
  }
  PetscFunctionReturn(0);
}

/* the first pass at 2h, after pass 1: delta into the registered fields, which the sequencer then refreshes */
static PetscErrorCode WideDensity(SpamTerm term, const SpamModel *model, SpamStage *st)
{
  PetscFunctionBegin;
  Delta(model, st, st->rec, st->xaux, model->nxaux, ((WideTest *)term->data)->slot);
  PetscFunctionReturn(0);
}

/* the second pass at 2h, after the pair rates: the force, reading delta of owned particles and ghosts */
static PetscErrorCode WideParticle(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscReal F[])
{
  const WideTest      *wt  = (const WideTest *)term->data;
  const SpamNeighbors *nb  = st->nbr_wide;
  const PetscInt       dim = model->dim, nvar = 2 * dim + 1, nx = model->nxaux, bs = st->nstate;
  const PetscReal     *x = st->rec, *dl = st->xaux;

  PetscFunctionBegin;
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscInt *start = pass ? nb->one_start : nb->sym_start, *nbr = pass ? nb->one_nbr : nb->sym_nbr;
    for (PetscInt i = 0; i < st->nown; i++)
      for (PetscInt q = start[i]; q < start[i + 1]; q++) {
        PetscInt  j = nbr[q];
        PetscReal dx[SPAM_MAX_DIM], dd[SPAM_MAX_DIM], r2 = 0.0, r, W, dW, proj = 0.0;
        for (PetscInt d = 0; d < dim; d++) {
          dx[d] = x[i * nvar + d] - x[j * nvar + d];
          dd[d] = dl[i * nx + wt->slot + d] - dl[j * nx + wt->slot + d];
          r2 += dx[d] * dx[d];
        }
        r = PetscSqrtReal(r2);
        Wide(model, r, &W, &dW);
        if (W == 0.0 && dW == 0.0) continue;
        for (PetscInt d = 0; d < dim; d++) proj += dx[d] * dd[d];
        for (PetscInt d = 0; d < dim; d++) {
          PetscReal f = -wt->c * (W * dd[d] + dW / r * dx[d] * proj); /* on i; -f on j */
          F[i * bs + SPAM_V(dim) + d] += f / model->type_mass[st->ptype[i]];
          if (!pass) F[j * bs + SPAM_V(dim) + d] -= f / model->type_mass[st->ptype[j]];
        }
      }
  }
  PetscFunctionReturn(0);
}

/* this rank's share of U at the observed state (the observers' records, loaded by the sequencer) */
static PetscErrorCode WideEnergy(SpamTerm term, const SpamModel *model, const SpamStage *ost, const PetscReal u[], PetscReal *energy)
{
  const WideTest *wt  = (const WideTest *)term->data;
  const PetscInt  dim = model->dim, n = ost->nown;
  PetscReal      *dl, U               = 0.0;

  PetscFunctionBegin;
  (void)u;
  PetscCall(PetscMalloc1(dim * (n + ost->nghost) + 1, &dl));
  Delta(model, ost, ost->rec, dl, dim, 0);
  for (PetscInt i = 0; i < n; i++)
    for (PetscInt d = 0; d < dim; d++) U += 0.5 * wt->c * dl[i * dim + d] * dl[i * dim + d];
  PetscCall(PetscFree(dl));
  *energy = U;
  PetscFunctionReturn(0);
}

static PetscErrorCode SpamTermCreate_WideTest(SpamTerm term)
{
  WideTest *wt;

  PetscFunctionBegin;
  PetscCall(PetscNew(&wt));
  term->data               = wt;
  term->pair               = SPAM_PAIR_NONE;
  term->ops.setfromoptions = WideSetFromOptions;
  term->ops.setup          = WideSetUp;
  term->ops.density        = WideDensity;
  term->ops.particle       = WideParticle;
  term->ops.energy         = WideEnergy;
  PetscFunctionReturn(0);
}

static const char help[] = "A term of range 2h with a ghost field between two pair sums: energy, momentum, ranks.\n";

int main(int argc, char **argv)
{
  SpamSim      sim;
  SpamEnergies en;
  PetscReal    drift, pmax, rtol = 0.0, max_drift = 1e-8, min_U = 1e-3;
  PetscBool    found;
  PetscInt     steps                     = 0;
  char         wfile[PETSC_MAX_PATH_LEN] = "", cfile[PETSC_MAX_PATH_LEN] = "";

  PetscCall(SpamInitialize(&argc, &argv, NULL, help));
  PetscCall(SpamTermRegister("widetest", SpamTermCreate_WideTest)); /* the one registration line */
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-rtol", &rtol, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-max_drift", &max_drift, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-min_U", &min_U, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-ts_max_steps", &steps, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-write", wfile, sizeof(wfile), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-compare", cfile, sizeof(cfile), NULL));
  PetscCall(SpamSimCreate(PETSC_COMM_WORLD, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSolve(sim));
  PetscCall(SpamSimGetEnergies(sim, &en));
  PetscCall(SpamSimGetFigure(sim, "energy_drift_rel", &drift, &found));
  PetscCheck(found, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "no energy_drift_rel");
  PetscCall(SpamSimGetFigure(sim, "momentum_max", &pmax, &found));
  PetscCheck(found, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "no momentum_max");
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "widetest: U = %.6e (bound >= %.1e), energy drift %.3e (bound %.1e), momentum %.3e\n", (double)en.potential, (double)min_U, (double)drift, (double)max_drift, (double)pmax));
  PetscCheck(PetscAbsReal(drift) <= max_drift, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "energy drift %g beyond %g: the force is not -grad U", (double)drift, (double)max_drift);
  PetscCheck(pmax <= 1e-12, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "momentum %g: the pair force is not antisymmetric", (double)pmax);
  PetscCheck(en.potential >= min_U, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "U = %g: the term does not act", (double)en.potential);
  if (wfile[0]) PetscCall(StateWrite(sim, steps, wfile));
  if (cfile[0]) PetscCall(StateCompare(sim, steps, cfile, rtol, PETSC_FALSE));
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
