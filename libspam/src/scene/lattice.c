/* A periodic lattice gas: square or triangular lattice filling a periodic box, random velocity directions
   with zero total momentum and the total kinetic energy split equally among the directions, and the same
   specific internal energy everywhere. The periodic 36-particle test (seed section 5), the SPAM/MD isomorph,
   the Lyapunov system of section 9 and the benchmarks are lattice scenes. -spam_lattice_wave A with
   -spam_lattice_wave_mode K gives instead v_x = A sin(2 pi K x / L_x) and no other component (zero total
   momentum, no kinetic-energy scaling): sound waves (share/scenes/tait_wave.opts). */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

typedef struct {
  PetscInt  n[SPAM_MAX_DIM];
  PetscReal spacing;
  PetscInt  kind; /* 0 square (cubic), 1 triangular (2D) */
  PetscReal jitter;
  PetscReal wave;      /* amplitude of v_x = A sin(2 pi K x / L_x); 0: random velocities */
  PetscInt  wave_mode; /* K */
  PetscReal strip[2];  /* sites with strip[0] <= y < strip[1] are atoms (-spam_lattice_atom_strip) */
  PetscBool has_strip;
  PetscInt  strip_type, site_type; /* the strip's type (default atom), the other sites' (default: -spam_model's; -1) */
} Lattice;

static const char *const LatticeKinds[] = {"square", "triangular", "LatticeKind", "LATTICE_", NULL};

static PetscErrorCode LatticeSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamModel *model = SpamSimModel(sim);
  SpamScene *scene = SpamSimScene(sim);
  Lattice   *lat   = (Lattice *)scene->data;
  PetscInt   nn    = SPAM_MAX_DIM;
  PetscBool  set;

  PetscFunctionBegin;
  PetscOptionsHeadBegin(PetscOptionsObject, "Lattice scene options");
  PetscCall(PetscOptionsEnum("-spam_lattice", "Lattice", "SpamSceneCreate_Lattice", LatticeKinds, (PetscEnum)lat->kind, (PetscEnum *)&lat->kind, NULL));
  PetscCall(PetscOptionsIntArray("-spam_lattice_n", "Lattice points in each direction", "SpamSceneCreate_Lattice", lat->n, &nn, &set));
  /* one count per dimension: 10 in 2D would otherwise keep the other count from before, silently */
  PetscCheck(!set || nn == model->dim, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_SIZ, "-spam_lattice_n takes %" PetscInt_FMT " counts, one per dimension (-spam_dim %" PetscInt_FMT "), got %" PetscInt_FMT, model->dim, model->dim, nn);
  PetscCall(PetscOptionsReal("-spam_lattice_spacing", "Nearest-neighbour spacing", "SpamSceneCreate_Lattice", lat->spacing, &lat->spacing, NULL));
  PetscCall(PetscOptionsReal("-spam_lattice_jitter", "Random displacement of each point, in units of the spacing", "SpamSceneCreate_Lattice", lat->jitter, &lat->jitter, NULL));
  PetscCall(PetscOptionsReal("-spam_lattice_wave", "Amplitude A of the initial velocity v_x = A sin(2 pi K x / L_x), instead of random velocities (0: off)", "SpamSceneCreate_Lattice", lat->wave, &lat->wave, NULL));
  PetscCall(PetscOptionsInt("-spam_lattice_wave_mode", "Wave number K (whole wavelengths in the box) of -spam_lattice_wave", "SpamSceneCreate_Lattice", lat->wave_mode, &lat->wave_mode, NULL));
  nn = 2;
  PetscCall(PetscOptionsRealArray("-spam_lattice_atom_strip", "Sites with y0 <= y < y1 (before the jitter) are MD atoms, the others the -spam_model type: y0,y1", "SpamSceneCreate_Lattice", lat->strip, &nn, &lat->has_strip));
  PetscCheck(!lat->has_strip || (nn == 2 && lat->strip[0] < lat->strip[1]), PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONG, "-spam_lattice_atom_strip takes y0,y1 with y0 < y1");
  { /* the types by name (-spam_types): the strip's, and the other sites' */
    char name[SPAM_TYPE_NAMES] = "";
    PetscCall(PetscOptionsString("-spam_lattice_strip_type", "Type of the sites of -spam_lattice_atom_strip (a name of -spam_types; default atom)", "SpamSceneCreate_Lattice", name, name, sizeof(name), &set));
    if (set) PetscCall(SpamRuleTableFindType(&model->rules, "-spam_lattice_strip_type", name, &lat->strip_type));
    name[0] = 0;
    PetscCall(PetscOptionsString("-spam_lattice_type", "Type of the sites outside the strip (a name of -spam_types; default fluid, or atom with -spam_model md)", "SpamSceneCreate_Lattice", name, name, sizeof(name), &set));
    if (set) PetscCall(SpamRuleTableFindType(&model->rules, "-spam_lattice_type", name, &lat->site_type));
  }
  PetscOptionsHeadEnd();
  PetscFunctionReturn(0);
}

static PetscErrorCode LatticeView(SpamSim sim, PetscViewer viewer)
{
  SpamModel *model = SpamSimModel(sim);
  SpamScene *scene = SpamSimScene(sim);
  Lattice   *lat   = (Lattice *)scene->data;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "%s lattice %" PetscInt_FMT " x %" PetscInt_FMT " x %" PetscInt_FMT ", spacing %g, seed %" PetscInt_FMT ", e0 %g, kinetic energy %g\n", LatticeKinds[lat->kind], lat->n[0], model->dim > 1 ? lat->n[1] : 1,
                                   model->dim > 2 ? lat->n[2] : 1, (double)lat->spacing, scene->seed, (double)scene->e0, (double)scene->kinetic0));
  if (lat->wave != 0.0) PetscCall(PetscViewerASCIIPrintf(viewer, "initial velocity v_x = %g sin(2 pi %" PetscInt_FMT " x / L_x) instead of random velocities\n", (double)lat->wave, lat->wave_mode));
  PetscFunctionReturn(0);
}

static PetscErrorCode LatticeDestroy(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);

  PetscFunctionBegin;
  PetscCall(PetscFree(scene->data));
  PetscFunctionReturn(0);
}

/* Each rank makes the points whose index is congruent to its rank; migration then places them. */
static PetscErrorCode LatticeBuild(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamScene     *scene     = SpamSimScene(sim);
  Lattice       *lat       = (Lattice *)scene->data;
  MPI_Comm       comm      = PetscObjectComm((PetscObject)sim);
  PetscMPIInt    rank, size;
  PetscInt       dim = model->dim, nvar = 2 * dim + 1, ntot = 1, nloc = 0, *id, *type;
  PetscReal     *u, a[SPAM_MAX_DIM], mom[SPAM_MAX_DIM + 1] = {0, 0, 0, 0}, gmom[SPAM_MAX_DIM + 1], ke[SPAM_MAX_DIM] = {0, 0, 0}, gke[SPAM_MAX_DIM];

  PetscFunctionBegin;
  for (PetscInt d = 0; d < model->dim; d++)
    PetscCheck(lat->n[d] >= 1, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_lattice_n needs a positive count in each of the %" PetscInt_FMT " directions, got %" PetscInt_FMT " in direction %" PetscInt_FMT, model->dim, lat->n[d], d);
  {
    /* counted in reals: the product of the counts must not overflow, nor the state arrays (nvar reals each) */
    PetscReal total = 1.0, most = (PetscReal)PETSC_MAX_INT / 64;
    for (PetscInt d = 0; d < model->dim; d++) total *= (PetscReal)lat->n[d];
    PetscCheck(total <= most, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_lattice_n asks for %g particles, more than the %g the state's indices allow", (double)total, (double)most);
  }
  PetscCheck(lat->spacing > 0.0 && !PetscIsInfOrNanReal(lat->spacing), PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_lattice_spacing must be positive and finite, got %g", (double)lat->spacing);
  PetscCheck(lat->jitter >= 0.0 && lat->jitter < 1.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_lattice_jitter must be at least 0 and below 1 (a fraction of the spacing), got %g", (double)lat->jitter);
  PetscCheck(lat->kind == 0 || model->dim == 2, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_lattice triangular is two-dimensional: use -spam_dim 2");
  PetscCheck(!PetscIsInfOrNanReal(lat->wave), PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_lattice_wave must be finite");
  PetscCheck(lat->wave == 0.0 || lat->wave_mode >= 1, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_lattice_wave_mode must be a positive whole number of wavelengths in the box, got %" PetscInt_FMT, lat->wave_mode);
  PetscCheck(lat->kind == 0 || lat->n[1] % 2 == 0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "A periodic triangular lattice needs an even number of rows in -spam_lattice_n, got %" PetscInt_FMT, lat->n[1]);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  for (PetscInt d = 0; d < dim; d++) {
    ntot *= lat->n[d];
    a[d] = lat->spacing;
  }
  if (lat->kind == 1) a[1] = lat->spacing * PetscSqrtReal(3.0) / 2.0;
  for (PetscInt d = 0; d < dim; d++) {
    particles->box_lo[d]   = 0.0;
    particles->box_hi[d]   = lat->n[d] * a[d];
    particles->periodic[d] = PETSC_TRUE;
  }
  PetscCall(PetscMalloc3(nvar * (ntot / size + 1), &u, ntot / size + 1, &id, ntot / size + 1, &type));
  for (PetscInt g = rank; g < ntot; g += size) {
    PetscInt   idx[SPAM_MAX_DIM] = {0, 0, 0}, r = g;
    PetscReal *up = &u[nloc * nvar], norm = 0.0;

    for (PetscInt d = 0; d < dim; d++) {
      idx[d] = r % lat->n[d];
      r /= lat->n[d];
    }
    type[nloc] = lat->site_type >= 0 ? lat->site_type : model->default_type;
    for (PetscInt d = 0; d < dim; d++) {
      up[d] = (idx[d] + 0.5) * a[d];
      if (lat->kind == 1 && d == 0 && idx[1] % 2) up[d] += 0.5 * a[0];
      if (lat->has_strip && d == 1 && up[1] >= lat->strip[0] && up[1] < lat->strip[1]) type[nloc] = lat->strip_type;
      if (lat->jitter > 0.0) up[d] += lat->jitter * lat->spacing * (SpamRandomUniform(scene->seed, g, 10 + (PetscInt)d) - 0.5);
    }
    /* a sinusoidal v_x, or a random direction: uniform angle in 2D, normalized Gaussian in 3D */
    if (lat->wave != 0.0) {
      for (PetscInt d = 0; d < dim; d++) up[dim + d] = 0.0;
      up[dim] = lat->wave * PetscSinReal(2.0 * PETSC_PI * lat->wave_mode * up[0] / particles->box_hi[0]);
    } else if (dim == 1) up[dim] = SpamRandomUniform(scene->seed, g, 0) < 0.5 ? -1.0 : 1.0;
    else if (dim == 2) {
      PetscReal th = 2.0 * PETSC_PI * SpamRandomUniform(scene->seed, g, 0);
      up[dim]      = PetscCosReal(th);
      up[dim + 1]  = PetscSinReal(th);
    } else {
      for (PetscInt d = 0; d < 3; d++) {
        PetscReal u1 = SpamRandomUniform(scene->seed, g, 2 * d + 1), u2 = SpamRandomUniform(scene->seed, g, 2 * d + 2);
        up[dim + d] = PetscSqrtReal(-2.0 * PetscLogReal(1.0 - u1)) * PetscCosReal(2.0 * PETSC_PI * u2);
        norm += up[dim + d] * up[dim + d];
      }
      for (PetscInt d = 0; d < 3; d++) up[dim + d] /= PetscSqrtReal(norm);
    }
    up[2 * dim] = scene->e0; /* atoms keep it unchanged and it counts for nothing */
    if (model->mass_typed) {
      for (PetscInt d = 0; d < dim; d++) mom[d] += model->type_mass[type[nloc]] * up[dim + d];
      mom[dim] += model->type_mass[type[nloc]];
    } else
      for (PetscInt d = 0; d < dim; d++) mom[d] += up[dim + d];
    id[nloc] = g;
    nloc++;
  }
  /* zero total momentum (with masses by type: sum m v), then (random velocities) each direction's kinetic
     energy to kinetic0 / dim */
  PetscCall(MPIU_Allreduce(mom, gmom, dim + 1, MPIU_REAL, MPIU_SUM, comm));
  for (PetscInt p = 0; p < nloc; p++)
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal m = model->mass_typed ? model->type_mass[type[p]] : model->mass;
      u[p * nvar + dim + d] -= model->mass_typed ? gmom[d] / gmom[dim] : gmom[d] / ntot;
      ke[d] += 0.5 * m * u[p * nvar + dim + d] * u[p * nvar + dim + d];
    }
  PetscCall(MPIU_Allreduce(ke, gke, dim, MPIU_REAL, MPIU_SUM, comm));
  for (PetscInt p = 0; p < nloc && lat->wave == 0.0; p++)
    for (PetscInt d = 0; d < dim; d++) u[p * nvar + dim + d] *= gke[d] > 0.0 ? PetscSqrtReal(scene->kinetic0 / dim / gke[d]) : 0.0;
  PetscCall(SpamSimAddParticles(sim, nloc, u, id, type, NULL));
  PetscCall(PetscFree3(u, id, type));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSceneCreate_Lattice(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);
  Lattice   *lat;

  PetscFunctionBegin;
  PetscCall(PetscNew(&lat));
  for (PetscInt d = 0; d < SPAM_MAX_DIM; d++) lat->n[d] = 6;
  lat->spacing              = 1.0;
  lat->strip_type           = SPAM_TYPE_ATOM;
  lat->site_type            = -1;
  lat->wave_mode            = 1;
  scene->data               = lat;
  scene->ops.setfromoptions = LatticeSetFromOptions;
  scene->ops.build          = LatticeBuild;
  scene->ops.view           = LatticeView;
  scene->ops.destroy        = LatticeDestroy;
  PetscFunctionReturn(0);
}
