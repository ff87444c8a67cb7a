/* Monaghan's artificial viscosity (Monaghan and Gingold 1983; not in the seed): Pi_ij on approaching pairs of
   smoothed particles, added to the inviscid rates in the continuum branch of the rates loop (SpamIactArtVisc in
   interact/artvisc.h). It needs the sound speeds of both members, which pass 1 stores (SPAM_AUX_C) and the
   ghost refresh after it carries. Note spam's h is the kernel's full range, twice Monaghan's smoothing length:
   alpha = beta = 0.5 here are his alpha = 1, beta = 2. */
#include <spam/impl/termimpl.h>

static PetscErrorCode ArtViscSetFromOptions(SpamTerm term, SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamModel         *model = SpamTermModel(sim);
  SpamArtViscParams *ap    = (SpamArtViscParams *)term->data;

  PetscFunctionBegin;
  model->artvisc_params = ap; /* what the pair loops read */
  PetscCall(PetscOptionsReal("-spam_artvisc_alpha", "Monaghan artificial viscosity: linear coefficient alpha (0: off)", "SpamTermCreate_ArtVisc", ap->alpha, &ap->alpha, NULL));
  PetscCall(PetscOptionsReal("-spam_artvisc_beta", "Monaghan artificial viscosity: quadratic coefficient beta (0: off)", "SpamTermCreate_ArtVisc", ap->beta, &ap->beta, NULL));
  ap->on = (PetscBool)(ap->alpha > 0.0 || ap->beta > 0.0);
  PetscFunctionReturn(0);
}

static PetscErrorCode ArtViscSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  SpamModel *model = SpamTermModel(sim);

  PetscFunctionBegin;
  (void)term;
  *active = (PetscBool)(((const SpamArtViscParams *)term->data)->on && model->has_fluid);
  if (*active) PetscCall(SpamSimRegisterGhostField(sim, "c", &model->aux_c));
  PetscFunctionReturn(0);
}

/* c of every owned particle, after the EOS of pass 1; the ghost refresh then carries it */
static PetscErrorCode ArtViscDensity(SpamTerm term, const SpamModel *model, SpamStage *st)
{
  const PetscInt nx = model->nxaux, ac = model->aux_c, dim = model->dim, nvar = 2 * dim + 1;

  PetscFunctionBegin;
  (void)term;
  for (PetscInt i = 0; i < st->nown; i++) {
    PetscReal c2          = SpamEOSSound2(model->eos, st->aux[i * SPAM_NAUX + SPAM_AUX_RHO], st->rec[i * nvar + SPAM_E(dim)]);
    st->xaux[i * nx + ac] = PetscSqrtReal(PetscMax(c2, 0.0));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode ArtViscView(SpamTerm term, SpamSim sim, PetscViewer viewer)
{
  const SpamArtViscParams *ap = (const SpamArtViscParams *)term->data;

  PetscFunctionBegin;
  (void)sim;
  PetscCall(PetscViewerASCIIPrintf(viewer, "Monaghan artificial viscosity alpha = %g, beta = %g, eps = %g\n", (double)ap->alpha, (double)ap->beta, 0.01));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_ArtVisc(SpamTerm term)
{
  SpamArtViscParams *ap;

  PetscFunctionBegin;
  PetscCall(PetscNew(&ap));
  term->data               = ap;
  term->pair               = SPAM_PAIR_CONTINUUM;
  term->ops.setfromoptions = ArtViscSetFromOptions;
  term->ops.setup          = ArtViscSetUp;
  term->ops.density        = ArtViscDensity;
  term->ops.view           = ArtViscView;
  PetscFunctionReturn(0);
}
