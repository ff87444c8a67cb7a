/* Particles the user gives: arrays through SpamSimSetParticles() (Python: Simulation(particles=...)), or one
   frame of a file (-spam_particles_file: spam's HDF5 output, so that any frame can start a new run, or extended
   XYZ), in a box from the file or from -spam_box_lo, -spam_box_hi and -spam_periodic (which win). Each rank adds the particles it was given; migration then
   places them. Positions, velocities, specific internal energies, ids, types and wall groups are taken as given:
   nothing is rescaled, so a scene rebuilt from its own arrays runs bit for bit as the original. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

typedef struct {
  PetscReal       lo[SPAM_MAX_DIM], hi[SPAM_MAX_DIM];
  PetscBool       periodic[SPAM_MAX_DIM];
  PetscInt        nlo, nhi, nper;
  PetscBool       has_lo, has_hi, has_per;
  char            file[PETSC_MAX_PATH_LEN]; /* -spam_particles_file */
  PetscInt        frame;                    /* -spam_particles_frame */
  PetscBool       reset_time;               /* -spam_particles_time reset: start at t = 0, step 0, not at the frame's */
  SpamParticleBox filebox;                  /* the file's box, if it has one */
} Particles;

/* What the walls monitor needs from the types and groups: whether there are walls, and how many groups. */
static PetscErrorCode ParticlesWalls(SpamSim sim)
{
  SpamModel        *model  = SpamSimModel(sim);
  SpamScene        *scene  = SpamSimScene(sim);
  SpamParticleData *g      = scene->given;
  PetscInt          loc[2] = {0, 0}, glob[2];

  PetscFunctionBegin;
  for (PetscInt p = 0; g && g->type_given && p < g->n; p++)
    if (g->type[p] >= 0 && g->type[p] < model->rules.ntypes && SpamModelTypeClass(model, g->type[p]) == SPAM_TYPE_WALL) {
      loc[0] = 1;
      loc[1] = PetscMax(loc[1], g->group[p]);
    }
  PetscCall(MPIU_Allreduce(loc, glob, 2, MPIU_INT, MPI_MAX, PetscObjectComm((PetscObject)sim)));
  PetscCall(SpamModelSetWalls(sim, (PetscBool)(glob[0] > 0)));
  PetscCall(SpamWallsSetGroups(sim, glob[1]));
  PetscFunctionReturn(0);
}

static PetscErrorCode ParticlesSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamModel *model    = SpamSimModel(sim);
  SpamScene *scene    = SpamSimScene(sim);
  Particles *pa       = (Particles *)scene->data;
  PetscBool  has_file = PETSC_FALSE;

  PetscFunctionBegin;
  PetscOptionsHeadBegin(PetscOptionsObject, "Particles scene options (particles from SpamSimSetParticles())");
  pa->nlo = pa->nhi = pa->nper = SPAM_MAX_DIM;
  PetscCall(PetscOptionsRealArray("-spam_box_lo", "Lower corner of the box, one value per dimension", "SpamSceneCreate_Particles", pa->lo, &pa->nlo, &pa->has_lo));
  PetscCall(PetscOptionsRealArray("-spam_box_hi", "Upper corner of the box, one value per dimension", "SpamSceneCreate_Particles", pa->hi, &pa->nhi, &pa->has_hi));
  PetscCall(PetscOptionsBoolArray("-spam_periodic", "Periodic in each dimension (default: the file's, else all)", "SpamSceneCreate_Particles", pa->periodic, &pa->nper, &pa->has_per));
  PetscCall(PetscOptionsString("-spam_particles_file", "The particles: a frame of spam's HDF5 output (.h5) or an extended-XYZ file (.xyz, .extxyz)", "SpamSceneCreate_Particles", pa->file, pa->file, sizeof(pa->file), &has_file));
  PetscCall(PetscOptionsInt("-spam_particles_frame", "The frame of -spam_particles_file (0, 1, ...; -1 the last, -2 the one before, ...)", "SpamSceneCreate_Particles", pa->frame, &pa->frame, NULL));
  {
    const char *starts[] = {"continue", "reset"};
    PetscInt    start    = pa->reset_time ? 1 : 0;
    PetscCall(PetscOptionsEList("-spam_particles_time", "Time and step of a run from an HDF5 frame: continue from the frame's, or reset to 0", "SpamSceneCreate_Particles", starts, 2, starts[start], &start, NULL));
    pa->reset_time = (PetscBool)(start == 1);
  }
  PetscOptionsHeadEnd();
  if (has_file && pa->file[0]) { /* read now: the walls decide the state's layout at set-up */
    PetscCheck(!scene->given, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "The particles were given twice: by SpamSimSetParticles() and by -spam_particles_file %s", pa->file);
    PetscCall(SpamParticleFileRead(PetscObjectComm((PetscObject)sim), pa->file, pa->frame, model->dim, &model->rules, &scene->given, &pa->filebox));
  }
  PetscCall(ParticlesWalls(sim));
  PetscFunctionReturn(0);
}

static PetscErrorCode ParticlesView(SpamSim sim, PetscViewer viewer)
{
  SpamModel *model = SpamSimModel(sim);
  SpamScene *scene = SpamSimScene(sim);
  Particles *pa    = (Particles *)scene->data;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "given particles in the box"));
  for (PetscInt d = 0; d < model->dim; d++) PetscCall(PetscViewerASCIIPrintf(viewer, " [%g, %g)%s", (double)pa->lo[d], (double)pa->hi[d], pa->periodic[d] ? " periodic" : ""));
  PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
  PetscFunctionReturn(0);
}

static PetscErrorCode ParticlesDestroy(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);

  PetscFunctionBegin;
  PetscCall(PetscFree(scene->data));
  PetscFunctionReturn(0);
}

static PetscErrorCode ParticlesBuild(SpamSim sim)
{
  SpamParticles    *particles = SpamSimParticles(sim);
  SpamModel        *model     = SpamSimModel(sim);
  SpamScene        *scene     = SpamSimScene(sim);
  Particles        *pa        = (Particles *)scene->data;
  SpamParticleData *g         = scene->given;
  MPI_Comm          comm      = PetscObjectComm((PetscObject)sim);
  PetscInt          dim = model->dim, nvar = 2 * dim + 1, n = g ? g->n : 0, ntot;
  PetscReal        *u;

  PetscFunctionBegin;
  PetscCall(MPIU_Allreduce(&n, &ntot, 1, MPIU_INT, MPI_SUM, comm));
  PetscCheck(ntot > 0, comm, PETSC_ERR_ARG_WRONGSTATE, "The particles scene (-spam_scene particles) has no particles: give them with -spam_particles_file FILE or SpamSimSetParticles() (Python: Simulation(particles=...))");
  if (pa->filebox.has) { /* the file's box, unless the options say otherwise */
    for (PetscInt d = 0; d < dim; d++) {
      if (!pa->has_lo) pa->lo[d] = pa->filebox.lo[d];
      if (!pa->has_hi) pa->hi[d] = pa->filebox.hi[d];
      if (!pa->has_per) pa->periodic[d] = pa->filebox.periodic[d];
    }
    if (!pa->has_lo) pa->nlo = dim;
    if (!pa->has_hi) pa->nhi = dim;
    if (!pa->has_per) pa->nper = dim;
    pa->has_lo = pa->has_hi = pa->has_per = PETSC_TRUE;
  }
  PetscCheck(!g || g->dim == dim, comm, PETSC_ERR_ARG_SIZ, "The particles were given in %" PetscInt_FMT " dimensions, the run has -spam_dim %" PetscInt_FMT, g->dim, dim);
  PetscCheck(pa->has_lo && pa->has_hi && pa->nlo == dim && pa->nhi == dim, comm, PETSC_ERR_ARG_SIZ, "The particles scene needs the box (from its file or the options): -spam_box_lo and -spam_box_hi with %" PetscInt_FMT " values each (-spam_dim), got %" PetscInt_FMT " and %" PetscInt_FMT, dim, pa->nlo, pa->nhi);
  PetscCheck(!pa->has_per || pa->nper == dim, comm, PETSC_ERR_ARG_SIZ, "-spam_periodic takes %" PetscInt_FMT " values (-spam_dim), got %" PetscInt_FMT, dim, pa->nper);
  for (PetscInt d = 0; d < dim; d++) {
    PetscCheck(pa->hi[d] > pa->lo[d], comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_box_hi must exceed -spam_box_lo in every direction; direction %" PetscInt_FMT ": [%g, %g]", d, (double)pa->lo[d], (double)pa->hi[d]);
    particles->box_lo[d]   = pa->lo[d];
    particles->box_hi[d]   = pa->hi[d];
    particles->periodic[d] = pa->has_per ? pa->periodic[d] : PETSC_TRUE;
  }
  PetscCall(PetscMalloc1(nvar * n + 1, &u));
  for (PetscInt p = 0; p < n; p++) {
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal x = g->x[p * dim + d];
      PetscCheck(!PetscIsInfOrNanReal(x) && !PetscIsInfOrNanReal(g->v[p * dim + d]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " (id %" PetscInt_FMT ") has a position or velocity that is not finite", p, g->id[p]);
      PetscCheck(particles->periodic[d] || (x >= pa->lo[d] && x <= pa->hi[d]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle id %" PetscInt_FMT " lies at %g in direction %" PetscInt_FMT ", outside the box [%g, %g] (-spam_box_lo, -spam_box_hi) that is not periodic there", g->id[p], (double)x, d,
                 (double)pa->lo[d], (double)pa->hi[d]);
      u[p * nvar + d]       = x;
      u[p * nvar + dim + d] = g->v[p * dim + d];
    }
    u[p * nvar + 2 * dim] = g->e_given ? g->e[p] : scene->e0;
    if (!g->type_given) g->type[p] = model->default_type;
  }
  PetscCall(SpamSimAddParticles(sim, n, u, g ? g->id : NULL, g ? g->type : NULL, g ? g->group : NULL));
  PetscCall(PetscFree(u));
  if (pa->filebox.has_time && !pa->reset_time) { /* a frame continues at its time and step */
    TS ts;
    PetscCall(SpamSimGetTS(sim, &ts));
    PetscCall(TSSetTime(ts, pa->filebox.time));
    PetscCall(TSSetStepNumber(ts, pa->filebox.step));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSceneCreate_Particles(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);
  Particles *pa;

  PetscFunctionBegin;
  PetscCall(PetscNew(&pa));
  pa->frame   = -1;
  scene->data = pa;
  PetscCall(SpamWallsSetProfiles(sim, 0, 1, 10)); /* no profiles */
  scene->ops.setfromoptions = ParticlesSetFromOptions;
  scene->ops.build          = ParticlesBuild;
  scene->ops.view           = ParticlesView;
  scene->ops.destroy        = ParticlesDestroy;
  PetscFunctionReturn(0);
}

/*@C
  SpamSimSetParticles - Gives the particles of the particles scene (-spam_scene particles): this rank's share

  Collective

  Input Parameters:
+ sim - the simulation, not yet set up
. dim - the dimension of the arrays, which must be the run's -spam_dim
. n - the particles given on this rank (any rank may give none; migration places them)
. x - positions, n x dim
. v - velocities, n x dim, or NULL for rest
. e - specific internal energies, n, or NULL for -spam_e0 each
. id - ids, n, unique over all ranks, or NULL for consecutive ids in rank order
. type - types (0 fluid, 1 atom, 2 wall), n, or NULL for the default type of -spam_model
- group - wall groups (1, 2, ...; 0 for the others), n, or NULL for 0

  Notes:
  The arrays are copied. The values are used as given: the run starts from exactly this state.

  Level: intermediate

.seealso: SpamSimSetFromOptions(), SpamSimSetUp()
@*/
PetscErrorCode SpamSimSetParticles(SpamSim sim, PetscInt dim, PetscInt n, const PetscReal x[], const PetscReal v[], const PetscReal e[], const PetscInt id[], const PetscInt type[], const PetscInt group[])
{
  SpamScene        *scene = SpamSimScene(sim);
  const SpamModel  *model = SpamSimModel(sim);
  MPI_Comm          comm  = PetscObjectComm((PetscObject)sim);
  SpamParticleData *g;
  PetscMPIInt       rank, size;
  PetscInt         *counts, offset = 0;

  PetscFunctionBegin;
  PetscValidHeaderSpecific(sim, SPAM_SIM_CLASSID, 1);
  PetscCheck(!SpamSimIsSetUp(sim), comm, PETSC_ERR_ORDER, "SpamSimSetParticles() comes before SpamSimSetUp()");
  PetscCheck(dim >= 1 && dim <= 3, comm, PETSC_ERR_ARG_OUTOFRANGE, "The particles' dimension must be 1, 2 or 3, got %" PetscInt_FMT, dim);
  PetscCheck(n >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "The particle count must not be negative, got %" PetscInt_FMT, n);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscCalloc1(size, &counts));
  counts[rank] = n;
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, counts, size, MPIU_INT, MPI_SUM, comm));
  for (PetscMPIInt r = 0; r < rank; r++) offset += counts[r];
  PetscCall(PetscFree(counts));
  PetscCall(SpamParticleDataDestroy(&scene->given));
  PetscCall(SpamParticleDataCreate(dim, n, &g));
  g->e_given    = (PetscBool)(e != NULL);
  g->type_given = (PetscBool)(type != NULL);
  for (PetscInt p = 0; p < n; p++) {
    for (PetscInt d = 0; d < dim; d++) {
      g->x[p * dim + d] = x[p * dim + d];
      g->v[p * dim + d] = v ? v[p * dim + d] : 0.0;
    }
    g->e[p]     = e ? e[p] : 0.0;
    g->id[p]    = id ? id[p] : offset + p;
    g->type[p]  = type ? type[p] : SPAM_TYPE_FLUID;
    g->group[p] = group ? group[p] : 0;
    /* the user-named types may be read after the particles are given: SpamSimSetUp checks them against -spam_types */
    PetscCheck(g->type[p] >= 0 && g->type[p] < SPAM_MAX_TYPES, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " has type %" PetscInt_FMT ": the types are 0 (fluid), 1 (atom), 2 (wall) and up to %d more of -spam_types", p, g->type[p], SPAM_MAX_TYPES - SPAM_NTYPES);
    PetscCheck(g->group[p] >= 0 && (g->type[p] >= SPAM_NTYPES || SpamModelTypeClass(model, g->type[p]) == SPAM_TYPE_WALL || g->group[p] == 0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " has wall group %" PetscInt_FMT ": groups are 1, 2, ... for wall particles and 0 for the others", p, g->group[p]);
    PetscCheck(!PetscIsInfOrNanReal(g->e[p]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Particle %" PetscInt_FMT " has an internal energy that is not finite", p);
  }
  scene->given = g;
  if (scene->ops.build == ParticlesBuild) PetscCall(ParticlesWalls(sim)); /* the options were read already */
  PetscFunctionReturn(0);
}
