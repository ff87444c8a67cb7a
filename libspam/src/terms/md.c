/* Molecular dynamics: the pair potential's Newtonian forces (the md branch of the rates loop), phi/2 of each
   pair's energy to each member, and no internal energy for atoms. */
#include <spam/impl/termimpl.h>

static PetscErrorCode MDSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  SpamModel *model = SpamTermModel(sim);

  PetscFunctionBegin;
  (void)term;
  *active = model->has_atoms;
  PetscFunctionReturn(0);
}

/* atoms carry no internal energy */
static PetscErrorCode MDParticle(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscReal F[])
{
  const PetscInt dim = model->dim, bs = st->nstate;

  PetscFunctionBegin;
  (void)term;
  for (PetscInt i = 0; i < st->nown; i++)
    if (SpamModelTypeClass(model, st->ptype[i]) == SPAM_TYPE_ATOM) F[i * bs + SPAM_E(dim)] = 0.0;
  PetscFunctionReturn(0);
}

/* Linearised: the md pairs' part is the linearised rates pass (SpamIactPairForceJVP); an atom's e has no rate. */
static PetscErrorCode MDJVP(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscInt K, const PetscReal dtan[], PetscReal drate[])
{
  const PetscInt dim = model->dim, nv = (2 * model->dim + 1);

  PetscFunctionBegin;
  (void)term;
  (void)dtan;
  for (PetscInt i = 0; i < st->nown; i++)
    if (SpamModelTypeClass(model, st->ptype[i]) == SPAM_TYPE_ATOM)
      for (PetscInt k = 0; k < K; k++) drate[(i * K + k) * nv + SPAM_E(dim)] = 0.0;
  PetscFunctionReturn(0);
}

/* this rank's pair virial sum r.F of the md pairs, on the observers' records (loaded by the caller) */
static PetscErrorCode MDVirial(SpamTerm term, const SpamModel *model, const SpamStage *ost, const PetscReal u[], PetscReal *virial)
{
  PetscFunctionBegin;
  (void)term;
  (void)u;
  PetscCall(SpamPairsSweepVirial(model, ost, ost->rec, virial));
  PetscFunctionReturn(0);
}

static PetscErrorCode MDView(SpamTerm term, SpamSim sim, PetscViewer viewer)
{
  const SpamModel *model = SpamTermModel(sim);

  PetscFunctionBegin;
  (void)term;
  if (model->potential) PetscCall(SpamPotentialView(model->potential, viewer));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_MD(SpamTerm term)
{
  PetscFunctionBegin;
  term->pair         = SPAM_PAIR_MD;
  term->ops.setup    = MDSetUp;
  term->ops.particle = MDParticle;
  term->ops.view     = MDView;
  term->ops.virial   = MDVirial;
  term->ops.jvp      = MDJVP;
  PetscFunctionReturn(0);
}
