/* A channel between two walls (seed section 6.2, figure 3): periodic in x, one row of wall particles at
   the bottom (y = 0) and one at the top (y = gap), each at three times the bulk linear density, with
   prescribed velocities along x and prescribed temperatures (their energies from the EOS); bulk smoothed
   particles on a staggered lattice between. Fourier heat flow and plane Couette flow are channel scenes. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

typedef struct {
  PetscReal width, gap;
  PetscInt  n[2];  /* bulk lattice */
  PetscInt  nwall; /* particles per wall row */
  PetscReal vwall[2], Twall[2], Tbulk;
  PetscInt  start; /* 0: bulk at rest at Tbulk; 1: the linear conduction and shear profiles */
  PetscReal noise, jitter;
  PetscReal strip[2]; /* bulk sites with strip[0] <= y < strip[1] (before the jitter) are atoms */
  PetscBool has_strip;
  PetscInt  profile_bins, profile_every; /* -spam_profile_bins, -spam_profile_every: the walls monitor's profiles */
} Channel;

static const char *const ChannelStarts[] = {"rest", "linear", "ChannelStart", "CHANNEL_START_", NULL};

static PetscErrorCode ChannelSetFromOptions(SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  SpamScene *scene = SpamSimScene(sim);
  Channel   *ch    = (Channel *)scene->data;
  PetscInt   two   = 2;
  PetscBool  flg;

  PetscFunctionBegin;
  PetscOptionsHeadBegin(PetscOptionsObject, "Channel scene options");
  PetscCall(PetscOptionsReal("-spam_channel_width", "Periodic width of the channel", "SpamSceneCreate_Channel", ch->width, &ch->width, NULL));
  PetscCall(PetscOptionsReal("-spam_channel_gap", "Distance between the wall rows", "SpamSceneCreate_Channel", ch->gap, &ch->gap, NULL));
  PetscCall(PetscOptionsIntArray("-spam_channel_n", "Bulk lattice nx,ny", "SpamSceneCreate_Channel", ch->n, &two, NULL));
  PetscCall(PetscOptionsInt("-spam_wall_n", "Particles in each wall row", "SpamSceneCreate_Channel", ch->nwall, &ch->nwall, NULL));
  two = 2;
  PetscCall(PetscOptionsRealArray("-spam_wall_velocity", "x velocities of the bottom and top walls", "SpamSceneCreate_Channel", ch->vwall, &two, NULL));
  two = 2;
  PetscCall(PetscOptionsRealArray("-spam_wall_temperature", "Temperatures of the bottom and top walls", "SpamSceneCreate_Channel", ch->Twall, &two, NULL));
  ch->Tbulk = 0.5 * (ch->Twall[0] + ch->Twall[1]);
  PetscCall(PetscOptionsReal("-spam_bulk_temperature", "Initial bulk temperature (default: the walls' mean)", "SpamSceneCreate_Channel", ch->Tbulk, &ch->Tbulk, &flg));
  PetscCall(PetscOptionsEnum("-spam_channel_start", "Initial bulk state", "SpamSceneCreate_Channel", ChannelStarts, (PetscEnum)ch->start, (PetscEnum *)&ch->start, NULL));
  PetscCall(PetscOptionsReal("-spam_channel_noise", "Random initial velocity amplitude", "SpamSceneCreate_Channel", ch->noise, &ch->noise, NULL));
  PetscCall(PetscOptionsReal("-spam_channel_jitter", "Random initial displacement of the bulk particles, in lattice spacings", "SpamSceneCreate_Channel", ch->jitter, &ch->jitter, NULL));
  two = 2;
  PetscCall(PetscOptionsRealArray("-spam_channel_atom_strip", "Bulk sites with y0 <= y < y1 (before the jitter) are MD atoms with thermal velocities: y0,y1", "SpamSceneCreate_Channel", ch->strip, &two, &ch->has_strip));
  PetscCheck(!ch->has_strip || (two == 2 && ch->strip[0] < ch->strip[1]), PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONG, "-spam_channel_atom_strip takes y0,y1 with y0 < y1");
  PetscCall(PetscOptionsInt("-spam_profile_bins", "Bins of the profiles across the channel", "SpamSceneCreate_Channel", ch->profile_bins, &ch->profile_bins, NULL));
  PetscCall(PetscOptionsInt("-spam_profile_every", "Sample the profiles every N steps", "SpamSceneCreate_Channel", ch->profile_every, &ch->profile_every, NULL));
  PetscOptionsHeadEnd();
  PetscCall(SpamWallsSetProfiles(sim, ch->profile_bins, 1, ch->profile_every)); /* across y */
  {
    SpamChannelWalls walls = {ch->width, ch->gap, {ch->vwall[0], ch->vwall[1]}, {ch->Twall[0], ch->Twall[1]}, ch->has_strip};
    PetscCall(SpamWallsSetChannel(sim, &walls)); /* for the continuum's values of the walls' figures */
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode ChannelView(SpamSim sim, PetscViewer viewer)
{
  SpamScene *scene = SpamSimScene(sim);
  Channel   *ch    = (Channel *)scene->data;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(viewer, "channel %g wide, walls %g apart with %" PetscInt_FMT " particles each; bulk %" PetscInt_FMT " x %" PetscInt_FMT "\n", (double)ch->width, (double)ch->gap, ch->nwall, ch->n[0], ch->n[1]));
  if (ch->has_strip) PetscCall(PetscViewerASCIIPrintf(viewer, "atoms: the bulk sites with %g <= y < %g\n", (double)ch->strip[0], (double)ch->strip[1]));
  PetscCall(PetscViewerASCIIPrintf(viewer, "walls: bottom v = %g, T = %g; top v = %g, T = %g; bulk starts %s\n", (double)ch->vwall[0], (double)ch->Twall[0], (double)ch->vwall[1], (double)ch->Twall[1], ChannelStarts[ch->start]));
  PetscFunctionReturn(0);
}

static PetscErrorCode ChannelDestroy(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);

  PetscFunctionBegin;
  PetscCall(PetscFree(scene->data));
  PetscFunctionReturn(0);
}

/* Rank 0 makes every particle; migration places them. Ids: bottom wall, top wall, then the bulk. */
static PetscErrorCode ChannelBuild(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamScene     *scene     = SpamSimScene(sim);
  Channel       *ch        = (Channel *)scene->data;
  MPI_Comm       comm      = PetscObjectComm((PetscObject)sim);
  PetscMPIInt    rank;
  PetscInt       nb = ch->n[0] * ch->n[1], nw = ch->nwall, ntot = nb + 2 * nw, nvar = 5, k = 0, *id, *type, *group;
  PetscReal     *u, rho_bulk, ax, ay, patom[2]                                             = {0.0, 0.0};
  PetscInt       natom = 0;

  PetscFunctionBegin;
  PetscCheck(model->dim == 2, comm, PETSC_ERR_ARG_INCOMP, "The channel scene is two-dimensional: use -spam_dim 2");
  PetscCheck(ch->width > 0.0 && ch->gap > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_channel_width and -spam_channel_gap must be positive");
  /* narrower, the two walls see each other through the bulk and its profiles have no middle */
  PetscCheck(ch->gap >= 2.0 * model->h, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_channel_gap %g is narrower than 2h = %g (-spam_h %g): the walls would interact across the channel; widen the gap or shorten -spam_h", (double)ch->gap, (double)(2.0 * model->h),
             (double)model->h);
  PetscCheck(ch->n[0] >= 1 && ch->n[1] >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_channel_n needs two positive counts, got %" PetscInt_FMT ",%" PetscInt_FMT, ch->n[0], ch->n[1]);
  PetscCheck(nw >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_wall_n must be positive, got %" PetscInt_FMT, nw);
  PetscCheck(ch->Twall[0] > 0.0 && ch->Twall[1] > 0.0 && ch->Tbulk > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_wall_temperature and -spam_bulk_temperature must be positive");
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  ax                     = ch->width / ch->n[0];
  ay                     = ch->gap / ch->n[1];
  rho_bulk               = model->mass * nb / (ch->width * ch->gap);
  particles->box_lo[0]   = 0.0;
  particles->box_hi[0]   = ch->width;
  particles->periodic[0] = PETSC_TRUE;
  particles->box_lo[1]   = -model->h;
  particles->box_hi[1]   = ch->gap + model->h;
  particles->periodic[1] = PETSC_FALSE;
  if (rank) PetscFunctionReturn(0);
  PetscCall(PetscMalloc4(ntot * nvar, &u, ntot, &id, ntot, &type, ntot, &group));
  for (PetscInt w = 0; w < 2; w++) {
    PetscReal e;
    PetscCall(model->eos->energy(model->eos, 3.0 * rho_bulk, ch->Twall[w], &e));
    for (PetscInt i = 0; i < nw; i++, k++) {
      PetscReal *up = &u[k * nvar];
      up[0]         = (i + 0.5) * ch->width / nw;
      up[1]         = w ? ch->gap : 0.0;
      up[2]         = ch->vwall[w];
      up[3]         = 0.0;
      up[4]         = e;
      id[k]         = k;
      type[k]       = SPAM_TYPE_WALL;
      group[k]      = 1 + w;
    }
  }
  for (PetscInt j = 0; j < ch->n[1]; j++)
    for (PetscInt i = 0; i < ch->n[0]; i++, k++) {
      PetscReal *up = &u[k * nvar], y = (j + 0.5) * ay, s = y / ch->gap, T = ch->Tbulk;
      up[0] = (i + 0.5 + 0.5 * (j % 2)) * ax;
      up[1] = y;
      if (ch->jitter > 0.0) { /* a disordered start: a perfect lattice freezes into rows that conduct poorly */
        up[0] += ch->jitter * ax * (SpamRandomUniform(scene->seed, k, 2) - 0.5);
        up[1] += 0.5 * ch->jitter * ay * (SpamRandomUniform(scene->seed, k, 3) - 0.5); /* at most a quarter row: none starts at a wall */
      }
      up[2] = ch->start ? ch->vwall[0] + s * (ch->vwall[1] - ch->vwall[0]) : 0.0;
      up[3] = 0.0;
      if (ch->noise > 0.0) {
        up[2] += ch->noise * (2.0 * SpamRandomUniform(scene->seed, k, 0) - 1.0);
        up[3] += ch->noise * (2.0 * SpamRandomUniform(scene->seed, k, 1) - 1.0);
      }
      if (ch->start) T = ch->Twall[0] + s * (ch->Twall[1] - ch->Twall[0]);
      PetscCall(model->eos->energy(model->eos, rho_bulk, T, &up[4]));
      id[k]    = k;
      type[k]  = SPAM_TYPE_FLUID;
      group[k] = 0;
      if (ch->has_strip && y >= ch->strip[0] && y < ch->strip[1]) {
        /* an atom: no internal energy, and its temperature as Maxwellian velocities about the profile */
        PetscReal sd = PetscSqrtReal(T / SpamMassOfType(sim, SPAM_TYPE_ATOM));
        type[k]      = SPAM_TYPE_ATOM;
        up[4]        = 0.0;
        for (PetscInt d = 0; d < 2; d++) {
          PetscReal u1 = SpamRandomUniform(scene->seed, k, 4 + 2 * d), u2 = SpamRandomUniform(scene->seed, k, 5 + 2 * d), g = PetscSqrtReal(-2.0 * PetscLogReal(1.0 - u1)) * PetscCosReal(2.0 * PETSC_PI * u2);
          up[2 + d] += sd * g;
          patom[d] += sd * g;
        }
        natom++;
      }
    }
  for (PetscInt q = 0; q < ntot && natom; q++) /* the thermal velocities carry no net momentum */
    if (type[q] == SPAM_TYPE_ATOM)
      for (PetscInt d = 0; d < 2; d++) u[q * nvar + 2 + d] -= patom[d] / natom;
  PetscCall(SpamSimAddParticles(sim, ntot, u, id, type, group));
  PetscCall(PetscFree4(u, id, type, group));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamSceneCreate_Channel(SpamSim sim)
{
  SpamScene *scene = SpamSimScene(sim);
  Channel   *ch;

  PetscFunctionBegin;
  PetscCall(PetscNew(&ch));
  ch->width    = 24.0;
  ch->gap      = 15.0;
  ch->n[0]     = 24;
  ch->n[1]     = 10;
  ch->nwall    = 72;
  ch->Twall[0] = ch->Twall[1] = 1.0;
  PetscCall(SpamModelSetWalls(sim, PETSC_TRUE));
  scene->data       = ch;
  ch->profile_bins  = 30;
  ch->profile_every = 10;
  PetscCall(SpamWallsSetGroups(sim, 2));
  PetscCall(SpamWallsSetProfiles(sim, ch->profile_bins, 1, ch->profile_every));
  scene->ops.setfromoptions = ChannelSetFromOptions;
  scene->ops.build          = ChannelBuild;
  scene->ops.view           = ChannelView;
  scene->ops.destroy        = ChannelDestroy;
  PetscFunctionReturn(0);
}
