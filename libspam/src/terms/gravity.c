/* Gravity, a uniform body force per unit mass (-spam_gravity gx,gy[,gz]) on smoothed particles and atoms; its
   potential -m g.x of the unwrapped positions enters the energies, so E stays a check on the integrator. */
#include <spam/impl/termimpl.h>
#include "../interact/body.h"

static PetscErrorCode GravitySetFromOptions(SpamTerm term, SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamGravityParams *gp = (SpamGravityParams *)term->data;
  PetscBool          flg;

  PetscFunctionBegin;
  SpamTermModel(sim)->gravity_params = gp; /* what the walls' balance and the energies read */
  gp->ng                             = SPAM_MAX_DIM;
  PetscCall(PetscOptionsRealArray("-spam_gravity", "Body force per unit mass, one component per dimension (gx,gy[,gz])", "SpamTermCreate_Gravity", gp->g, &gp->ng, &flg));
  if (!flg) gp->ng = 0;
  gp->on = PETSC_FALSE;
  for (PetscInt d = 0; d < SPAM_MAX_DIM; d++) {
    if (d >= gp->ng) gp->g[d] = 0.0;
    if (gp->g[d] != 0.0) gp->on = PETSC_TRUE;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode GravitySetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  PetscFunctionBegin;
  (void)sim;
  *active = ((const SpamGravityParams *)term->data)->on;
  PetscFunctionReturn(0);
}

/* after the walls booked the pair forces: walls move as prescribed and feel no gravity */
static PetscErrorCode GravityParticle(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscReal F[])
{
  const PetscInt dim = model->dim, bs = st->nstate;

  PetscFunctionBegin;
  (void)term;
  for (PetscInt i = 0; i < st->nown; i++)
    if (SpamModelTypeClass(model, st->ptype[i]) != SPAM_TYPE_WALL) SpamIactBodyAcceleration(dim, ((const SpamGravityParams *)term->data)->g, &F[i * bs + SPAM_V(dim)]);
  PetscFunctionReturn(0);
}

static PetscErrorCode GravityEnergy(SpamTerm term, const SpamModel *model, const SpamStage *ost, const PetscReal u[], PetscReal *energy)
{
  const PetscInt dim = model->dim, bs = ost->nstate;
  PetscReal      sum = 0.0;

  PetscFunctionBegin;
  (void)term;
  for (PetscInt p = 0; p < ost->nown; p++)
    if (SpamModelTypeClass(model, ost->ptype[p]) != SPAM_TYPE_WALL) sum += SpamIactBodyPotential(dim, model->mass_typed ? model->type_mass[ost->ptype[p]] : model->mass, ((const SpamGravityParams *)term->data)->g, &u[p * bs + SPAM_X(dim)]);
  *energy = sum;
  PetscFunctionReturn(0);
}

static PetscErrorCode GravityView(SpamTerm term, SpamSim sim, PetscViewer viewer)
{
  const SpamGravityParams *gp = (const SpamGravityParams *)term->data;

  PetscFunctionBegin;
  (void)sim;
  PetscCall(PetscViewerASCIIPrintf(viewer, "gravity (%g, %g, %g) per unit mass\n", (double)gp->g[0], (double)gp->g[1], (double)gp->g[2]));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_Gravity(SpamTerm term)
{
  SpamGravityParams *gp;

  PetscFunctionBegin;
  PetscCall(PetscNew(&gp));
  term->data               = gp;
  term->pair               = SPAM_PAIR_NONE;
  term->ops.setfromoptions = GravitySetFromOptions;
  term->ops.setup          = GravitySetUp;
  term->ops.particle       = GravityParticle;
  term->ops.energy         = GravityEnergy;
  term->ops.view           = GravityView;
  /* a uniform acceleration has no Jacobian */
  term->ops.jvp            = SpamTermJVPInPairs;
  PetscFunctionReturn(0);
}
