/* Walls: particles of prescribed velocity and energy. Their pair rates are not applied but booked in the
   ledger slots of the state (heat and impulse they would receive), so that the integrator's own quadrature
   accumulates them and the balances hold to rounding; smoothed particles book sigma_xy there. Runs after the
   pair sums and before any body force, which walls do not feel. */
#include <spam/impl/termimpl.h>

static PetscErrorCode WallsSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  SpamModel *model = SpamTermModel(sim);

  PetscFunctionBegin;
  (void)term;
  *active = (PetscBool)(model->has_walls || SpamModelTypeClassPresent(model, SPAM_TYPE_WALL));
  PetscFunctionReturn(0);
}

static PetscErrorCode WallsParticle(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscReal F[])
{
  const PetscInt   n = st->nown, nvar = (2 * model->dim + 1), bs = st->nstate, dim = model->dim, nf = model->nflux;
  const PetscInt  *type = st->ptype;
  const PetscReal *aux  = st->aux;

  PetscFunctionBegin;
  (void)term;
  for (PetscInt i = 0; i < n; i++) {
    PetscReal *fi = &F[i * bs], *li = &F[i * bs + nvar];
    if (model->nledger) {
      for (PetscInt c = 0; c < model->nledger; c++) li[c] = 0.0;
      if (SpamModelTypeClass(model, type[i]) == SPAM_TYPE_WALL) {
        PetscReal m               = model->type_mass[type[i]];
        li[SPAM_LEDGER_HEAT(dim)] = m * fi[SPAM_E(dim)];
        for (PetscInt d = 0; d < dim; d++) li[SPAM_LEDGER_IMPULSE(dim) + d] = m * fi[SPAM_V(dim) + d];
      } else if (SpamModelTypeClass(model, type[i]) == SPAM_TYPE_FLUID && dim > 1) {
        li[SPAM_LEDGER_SXY(dim)] = model->transport ? st->flux[i * nf + SpamSymIndex(dim, 0, 1)] * PetscSqr(aux[i * SPAM_NAUX + SPAM_AUX_RHO]) : 0.0;
      }
    }
    if (SpamModelTypeClass(model, type[i]) == SPAM_TYPE_WALL) {
      for (PetscInt d = 0; d < dim; d++) fi[SPAM_V(dim) + d] = 0.0;
      fi[SPAM_E(dim)] = 0.0;
    }
  }
  PetscFunctionReturn(0);
}

/* Linearised: a wall's state is prescribed, so it has no tangent rate (the ledgers lie outside phase space); its
   partners' rates keep the wall as a neighbour of fixed state (the linearised pair passes). */
static PetscErrorCode WallsJVP(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscInt K, const PetscReal dtan[], PetscReal drate[])
{
  const PetscInt nv = (2 * model->dim + 1);

  PetscFunctionBegin;
  (void)term;
  (void)dtan;
  for (PetscInt i = 0; i < st->nown; i++)
    if (SpamModelTypeClass(model, st->ptype[i]) == SPAM_TYPE_WALL)
      for (PetscInt c = 0; c < K * nv; c++) drate[i * K * nv + c] = 0.0;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_Walls(SpamTerm term)
{
  PetscFunctionBegin;
  term->pair         = SPAM_PAIR_NONE;
  term->ops.setup    = WallsSetUp;
  term->ops.particle = WallsParticle;
  term->ops.jvp      = WallsJVP;
  PetscFunctionReturn(0);
}
