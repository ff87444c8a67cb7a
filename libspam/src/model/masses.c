/* Masses by particle type. -spam_mass is every type's mass unless -spam_mass_fluid, -spam_mass_atom or
   -spam_mass_wall gives that type its own; the equation of state's kT = m e uses the fluid's. With every type
   present of one mass the pair loops run as they always did (one m, the same bits); with unequal masses (or
   -spam_mass_typed_always, which tests that path) each pair member's rates take its partner's mass
   (interact/continuum.h states how m_i and m_j enter). */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>

PetscErrorCode SpamMassesSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamModel *model = SpamSimModel(sim);
  PetscBool  flg;

  PetscFunctionBegin;
  for (PetscInt t = 0; t < model->rules.ntypes; t++) { /* -spam_mass_NAME, every type of -spam_types */
    char      help[128], opt[64];
    PetscReal m = model->type_mass_given[t] > 0.0 ? model->type_mass_given[t] : model->mass;
    PetscCall(PetscSNPrintf(opt, sizeof(opt), "-spam_mass_%s", model->rules.name[t]));
    PetscCall(PetscSNPrintf(help, sizeof(help), "Mass of the %s particles (default -spam_mass)", model->rules.name[t]));
    PetscCall(PetscOptionsReal(opt, help, "SpamSimSetFromOptions", m, &m, &flg));
    if (flg) {
      PetscCheck(m > 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "The mass %s must be positive, got %g", opt, (double)m);
      model->type_mass_given[t] = m;
    }
  }
  PetscCall(PetscOptionsBool("-spam_mass_typed_always", "Run the pair loops of unequal masses even when every mass is the same (tests that path)", "SpamSimSetFromOptions", model->mass_typed_always, &model->mass_typed_always, NULL));
  /* the EOS's kT = m e is the fluid's */
  if (model->eos && model->type_mass_given[SPAM_TYPE_FLUID] > 0.0 && model->type_mass_given[SPAM_TYPE_FLUID] != model->eos->mass) {
    char type[sizeof(model->eos->type)];
    PetscCall(PetscStrncpy(type, model->eos->type, sizeof(type)));
    PetscCall(SpamEOSDestroy(&model->eos));
    PetscCall(SpamEOSCreate(type, "spam_eos_", model->type_mass_given[SPAM_TYPE_FLUID], &model->eos));
    PetscCall(SpamEOSSetFromOptions(model->eos, PetscOptionsObject));
  }
  PetscFunctionReturn(0);
}

/* Before the scene is built: each type's mass, and whether the loops need the masses by type. */
PetscErrorCode SpamMassesSetUp(SpamSim sim)
{
  SpamModel *model = SpamSimModel(sim);

  PetscFunctionBegin;
  model->mass_typed = model->mass_typed_always;
  for (PetscInt t = 0; t < model->rules.ntypes; t++) {
    model->type_mass[t] = model->type_mass_given[t] > 0.0 ? model->type_mass_given[t] : model->mass;
    if (model->type_mass[t] != model->type_mass[0]) model->mass_typed = PETSC_TRUE;
  }
  if (!model->mass_typed) model->mass = model->type_mass[0]; /* one mass, given per type: the loops' m */
  PetscFunctionReturn(0);
}

/* The mass of a particle of type t (carriers of global slots have none). */
PetscReal SpamMassOfType(SpamSim sim, PetscInt t)
{
  SpamModel *model = SpamSimModel(sim);
  return t >= 0 && t < model->rules.ntypes ? model->type_mass[t] : 0.0;
}
