/* SpamModel's life: its defaults, the checks after the options are read, the set-up in two steps (the physics
   before the scene, then what the scene's particles make present: types, the terms that act, the ranges) and
   its destruction. The simulation calls these at their place; scenes change the model only through
   SpamModelSetMass and SpamModelSetWalls. Nothing outside model/ writes the model. */
#include <spam/impl/simimpl.h>
#include <spam/impl/utilimpl.h>

/* The defaults, at SpamSimCreate. */
PetscErrorCode SpamModelInitialize(SpamModel *model)
{
  PetscBool extra;

  PetscFunctionBegin;
  model->dim = 2;
  PetscCall(PetscStrncpy(model->kernel_type, "lucy", SPAM_NAME_LEN));
  PetscCall(PetscStrncpy(model->eos_type, "ideal", SPAM_NAME_LEN));
  PetscCall(PetscStrncpy(model->potential_type, "kernel", SPAM_NAME_LEN));
  model->h            = 1.5;
  model->mass         = 1.0;
  model->default_type = SPAM_TYPE_FLUID;
  PetscCall(SpamRuleTableSetTypes(&model->rules, NULL, &extra)); /* the built-in types until -spam_types */
  PetscFunctionReturn(0);
}

/* After the options block (a bad value leaves nothing half-read behind): the particle model, the EOS and
   potential types named, the ranges and coefficients in range, the pair rules. */
PetscErrorCode SpamModelSetFromOptionsEnd(SpamSim sim, PetscInt md, PetscBool eos_known, PetscBool pot_known)
{
  MPI_Comm   comm  = PetscObjectComm((PetscObject)sim);
  SpamModel *model = &sim->model;

  PetscFunctionBegin;
  model->default_type = md ? SPAM_TYPE_ATOM : SPAM_TYPE_FLUID;
  if (!eos_known) PetscCall(SpamEOSCreate(model->eos_type, "spam_eos_", model->mass, &model->eos)); /* its error names the types */
  if (!pot_known) {
    char names[512];
    PetscCall(SpamRegistryNames(SpamPotentialList, "or", names, sizeof(names)));
    SETERRQ(comm, PETSC_ERR_ARG_UNKNOWN_TYPE, "Unknown pair potential -spam_potential %s: use %s", model->potential_type, names);
  }
  PetscCheck(model->dim >= 1 && model->dim <= 3, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_dim %" PetscInt_FMT " is not 1, 2 or 3", model->dim);
  PetscCheck(model->h > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "The range of the weight function -spam_h must be positive, got %g", (double)model->h);
  PetscCheck(model->mass > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "The particle mass -spam_mass must be positive, got %g", (double)model->mass);
  PetscCheck(sim->lists.skin > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "The Verlet-list skin -spam_skin must be positive, got %g", (double)sim->lists.skin);
  PetscCheck(model->transport_params->eta >= 0.0 && model->transport_params->eta_v >= 0.0 && model->transport_params->kappa >= 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "The transport coefficients -spam_eta, -spam_eta_v and -spam_kappa must not be negative");
  PetscCheck(!PetscIsInfOrNanReal(model->artvisc_params->alpha) && model->artvisc_params->alpha >= 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "The artificial viscosity -spam_artvisc_alpha must be finite and >= 0 (0: off; Monaghan uses 1), got %g",
             (double)model->artvisc_params->alpha);
  PetscCheck(!PetscIsInfOrNanReal(model->artvisc_params->beta) && model->artvisc_params->beta >= 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "The artificial viscosity -spam_artvisc_beta must be finite and >= 0 (0: off; Monaghan uses 2), got %g",
             (double)model->artvisc_params->beta);
  PetscCheck(model->gravity_params->ng == 0 || model->gravity_params->ng == model->dim, comm, PETSC_ERR_ARG_SIZ, "-spam_gravity takes %" PetscInt_FMT " components (one per dimension, -spam_dim %" PetscInt_FMT "), got %" PetscInt_FMT, model->dim,
             model->dim, model->gravity_params->ng);
  for (PetscInt d = 0; d < SPAM_MAX_DIM; d++) PetscCheck(!PetscIsInfOrNanReal(model->gravity_params->g[d]), comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_gravity must be finite");
  PetscCall(SpamRuleTableSetDefaults(&model->rules));
  for (PetscInt p = 0; p < SPAM_NPASS; p++)
    if (model->rule_spec[p][0]) PetscCall(SpamRuleTableParse(&model->rules, (SpamPass)p, model->rule_spec[p]));
  PetscFunctionReturn(0);
}

/* A scene that fixes the particle mass (the tube's, from its densities): the EOS, whose kT = m e needs it, is
   made again with it, reading its options again. */
PetscErrorCode SpamModelSetMass(SpamSim sim, PetscReal mass, PetscOptionItems *PetscOptionsObject)
{
  SpamModel *model = &sim->model;

  PetscFunctionBegin;
  if (model->eos && mass != model->mass) {
    char type[sizeof(model->eos->type)];
    PetscCall(PetscStrncpy(type, model->eos->type, sizeof(type)));
    model->mass = mass;
    PetscCall(SpamEOSDestroy(&model->eos));
    PetscCall(SpamEOSCreate(type, "spam_eos_", model->mass, &model->eos));
    PetscCall(SpamEOSSetFromOptions(model->eos, PetscOptionsObject));
  }
  model->mass = mass;
  PetscFunctionReturn(0);
}

/* A scene with moving walls (their work and heat are in the ledger of each particle's state). */
PetscErrorCode SpamModelSetWalls(SpamSim sim, PetscBool has_walls)
{
  PetscFunctionBegin;
  sim->model.has_walls = has_walls;
  PetscFunctionReturn(0);
}

/* Before the scene: the weight function, the potentials by type pair, the ledger, which stress and flux
   components the continuum carries. */
PetscErrorCode SpamModelSetUpPhysics(SpamSim sim)
{
  SpamModel                 *model = &sim->model;
  const SpamTransportParams *tp    = model->transport_params;

  PetscFunctionBegin;
  PetscCall(SpamKernelCreate(model->kernel_type, model->dim, model->h, &model->kernel));
  PetscCall(SpamPotentialSetUp(model->potential, model->kernel));
  PetscCall(SpamTypesSetUp(sim));
  model->nledger   = model->has_walls ? SPAM_NLEDGER(model->dim) : 0;
  model->transport = (PetscBool)(tp->always || tp->eta > 0.0 || tp->eta_v > 0.0 || tp->kappa > 0.0);
  model->nsig      = model->dim * (model->dim + 1) / 2;
  PetscCheck(!model->artvisc_params->on || !model->transport, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "The artificial viscosity (-spam_artvisc_alpha %g -spam_artvisc_beta %g) acts in the inviscid equations only: set -spam_eta, -spam_eta_v and -spam_kappa to 0%s, or -spam_artvisc_alpha 0 -spam_artvisc_beta 0",
             (double)model->artvisc_params->alpha, (double)model->artvisc_params->beta, tp->always ? " and drop -spam_transport_always" : "");
  model->nflux = model->nsig + model->dim;
  PetscFunctionReturn(0);
}

/* Once the scene made its particles: the types present over all ranks, the pair rules over them, the terms that
   act (in registration order; they register their ghost fields and global slots), the interaction ranges and the
   lists' (the bulk's, rcut + skin; the ghosts', the widest range + skin). */
PetscErrorCode SpamModelSetUpPresent(SpamSim sim)
{
  MPI_Comm   comm  = PetscObjectComm((PetscObject)sim);
  SpamModel *model = &sim->model;
  PetscInt   nloc, flags[SPAM_MAX_TYPES], gflags[SPAM_MAX_TYPES], *type;

  PetscFunctionBegin;
  for (PetscInt k = 0; k < SPAM_MAX_TYPES; k++) flags[k] = 0;
  PetscCall(DMSwarmGetLocalSize(sim->particles.swarm, &nloc));
  PetscCall(DMSwarmGetField(sim->particles.swarm, "type", NULL, NULL, (void **)&type));
  for (PetscInt p = 0; p < nloc; p++) {
    if (type[p] < 0 || type[p] >= model->rules.ntypes) {
      char list[SPAM_MAX_TYPES * (SPAM_TYPE_NAMES + 2)];
      PetscCall(SpamRuleTableTypeList(&model->rules, list, sizeof(list)));
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle type %" PetscInt_FMT " is not one of the %" PetscInt_FMT " types of -spam_types, numbered from 0: %s", type[p], model->rules.ntypes, list);
    }
    flags[type[p]] = 1;
  }
  PetscCall(DMSwarmRestoreField(sim->particles.swarm, "type", NULL, NULL, (void **)&type));
  PetscCall(MPIU_Allreduce(flags, gflags, SPAM_MAX_TYPES, MPIU_INT, MPI_MAX, comm));
  model->has_fluid = model->has_atoms = PETSC_FALSE;
  for (PetscInt k = 0; k < SPAM_MAX_TYPES; k++) {
    model->type_present[k] = (PetscBool)(k < model->rules.ntypes && gflags[k]);
    if (!model->type_present[k]) continue;
    if (model->rules.cls[k] == SPAM_TYPE_ATOM) model->has_atoms = PETSC_TRUE;
    else model->has_fluid = PETSC_TRUE;
  }
  PetscCall(SpamRuleTableSetUp(&model->rules, model->type_present));
  model->nterms = 0;
  model->nxaux  = 0;
  model->aux_c  = -1;
  for (PetscInt t = 0; t < model->nall_terms; t++) {
    PetscBool active = PETSC_TRUE;
    if (model->all_terms[t]->ops.setup) PetscCall((*model->all_terms[t]->ops.setup)(model->all_terms[t], sim, &active));
    model->all_terms[t]->active = active;
    if (active) model->terms[model->nterms++] = model->all_terms[t];
  }
  model->rcut = model->has_fluid ? model->h : 0.0;
  if (model->has_atoms) model->rcut = PetscMax(model->rcut, model->potential->range);
  model->rcut      = PetscMax(model->rcut, SpamTypesMDRange(sim)); /* pairs with potentials of their own */
  sim->lists.rlist = model->rcut + sim->lists.skin;
  model->rwide     = 0.0; /* the terms' own ranges: a list of their own where wider, and ghosts as far */
  for (PetscInt t = 0; t < model->nterms; t++) model->rwide = PetscMax(model->rwide, model->terms[t]->range);
  sim->lists.rhalo = PetscMax(model->rcut, model->rwide) + sim->lists.skin;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamModelDestroy(SpamSim sim)
{
  SpamModel *model = &sim->model;

  PetscFunctionBegin;
  PetscCall(SpamKernelDestroy(&model->kernel));
  PetscCall(SpamEOSDestroy(&model->eos));
  PetscCall(SpamPotentialDestroy(&model->potential));
  PetscCall(SpamTypesDestroy(sim));
  for (PetscInt t = 0; t < model->nall_terms; t++) PetscCall(SpamTermDestroy(&model->all_terms[t]));
  model->nall_terms = 0;
  PetscFunctionReturn(0);
}
