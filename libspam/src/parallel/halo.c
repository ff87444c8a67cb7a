/* Ghost particles by a staged face exchange (x, then y, then z): each stage forwards owned particles
   and the ghosts already received, so edge and corner images need no messages of their own. A copy
   crossing the periodic boundary carries the box length as its shift. The SF built here refreshes
   ghost fields between passes. Needs the list range to fit in one subdomain. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>

/* The ghosts received so far, in order. Candidate k < nown is owned particle k itself (read from sim->rec, not
   copied: a copy of every owned particle, grown past its first size by the first ghosts, cost 3 s of 18 at 1.6e7
   particles), candidate k >= nown ghost k - nown. */
typedef struct {
  PetscInt   n, cap, dim;
  PetscInt  *orank, *oindex;
  PetscReal *pos, *shift;
} Candidates;

static PetscErrorCode CandidatesGrow(Candidates *c, PetscInt need)
{
  PetscFunctionBegin;
  if (need <= c->cap) PetscFunctionReturn(0);
  PetscInt cap = PetscMax(2 * c->cap, need + 16);
  PetscCall(PetscRealloc(sizeof(PetscInt) * cap, &c->orank));
  PetscCall(PetscRealloc(sizeof(PetscInt) * cap, &c->oindex));
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * c->dim, &c->pos));
  PetscCall(PetscRealloc(sizeof(PetscReal) * cap * c->dim, &c->shift));
  c->cap = cap;
  PetscFunctionReturn(0);
}

static PetscMPIInt NeighbourRank(SpamSim sim, PetscInt d, PetscInt dir)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  PetscInt       c[SPAM_MAX_DIM], r = 0, stride = 1;

  for (PetscInt k = 0; k < SPAM_MAX_DIM; k++) c[k] = particles->proc_coord[k];
  c[d] += dir;
  if (c[d] < 0 || c[d] >= particles->proc_grid[d]) {
    if (!particles->periodic[d]) return MPI_PROC_NULL;
    c[d] = (c[d] + particles->proc_grid[d]) % particles->proc_grid[d];
  }
  for (PetscInt k = 0; k < model->dim; k++) {
    r += c[k] * stride;
    stride *= particles->proc_grid[k];
  }
  return (PetscMPIInt)r;
}

/* The SF of the bs-long records of the same ghosts: one leaf per component, plain MPIU_REAL units. */
static PetscErrorCode BlockSF(MPI_Comm comm, PetscInt nroots, PetscInt nghost, const PetscSFNode remote[], PetscInt bs, PetscSF *sf)
{
  PetscSFNode *br;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(nghost * bs, &br));
  for (PetscInt g = 0; g < nghost; g++)
    for (PetscInt k = 0; k < bs; k++) {
      br[g * bs + k].rank  = remote[g].rank;
      br[g * bs + k].index = remote[g].index * bs + k;
    }
  PetscCall(PetscSFCreate(comm, sf));
  PetscCall(PetscSFSetGraph(*sf, nroots * bs, nghost * bs, NULL, PETSC_OWN_POINTER, br, PETSC_OWN_POINTER));
  PetscCall(PetscSFSetUp(*sf));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamHaloDestroy(SpamHalo *halo)
{
  PetscFunctionBegin;
  PetscCall(PetscFree2(halo->origin_rank, halo->origin_index));
  PetscCall(PetscFree(halo->shift));
  PetscCall(PetscSFDestroy(&halo->sf));
  PetscCall(PetscSFDestroy(&halo->sf_rec));
  PetscCall(PetscSFDestroy(&halo->sf_aux));
  PetscCall(PetscSFDestroy(&halo->sf_xaux));
  PetscCall(PetscSFDestroy(&halo->sf_flux));
  for (PetscInt b = 0; b < halo->nblock; b++) PetscCall(PetscSFDestroy(&halo->sf_block[b]));
  halo->nblock = 0;
  halo->nghost = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode SpamHaloBuild(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamStage     *stage     = SpamSimStage(sim);
  SpamLists     *lists     = SpamSimLists(sim);
  MPI_Comm       comm      = PetscObjectComm((PetscObject)sim);
  PetscMPIInt    rank;
  PetscInt       dim = model->dim, n = particles->nown;
  Candidates     c       = {0, 0, dim, NULL, NULL, NULL, NULL};
  PetscInt      *sendidx = NULL, capsend = 0;
  PetscSFNode   *remote;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_HaloBuild, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(SpamHaloDestroy(&particles->halo));
  for (PetscInt d = 0; d < dim; d++) {
    PetscCheck(lists->rhalo <= particles->sub_hi[d] - particles->sub_lo[d] || (!particles->periodic[d] && particles->proc_grid[d] == 1), comm, PETSC_ERR_ARG_OUTOFRANGE, "A subdomain is %g wide in direction %" PetscInt_FMT ", narrower than the list range %g (-spam_h plus -spam_skin): use fewer ranks or a larger box",
               (double)(particles->sub_hi[d] - particles->sub_lo[d]), d, (double)lists->rhalo);
  }
  for (PetscInt d = 0; d < dim; d++) {
    PetscInt ncur = n + c.n;
    if (!particles->periodic[d] && particles->proc_grid[d] == 1) continue;
    for (PetscInt dir = -1; dir <= 1; dir += 2) {
      PetscMPIInt dest = NeighbourRank(sim, d, dir), src = NeighbourRank(sim, d, -dir);
      PetscMPIInt tag   = (PetscMPIInt)(100 + 2 * d + (dir > 0));
      PetscInt    nsend = 0, nrecv = 0;
      PetscReal   shift = 0.0;
      PetscInt   *ibuf, *ibufr;
      PetscReal  *rbuf, *rbufr;

      if (dir < 0 && particles->proc_coord[d] == 0) shift = particles->L[d];
      if (dir > 0 && particles->proc_coord[d] == particles->proc_grid[d] - 1) shift = -particles->L[d];
      if (dest != MPI_PROC_NULL) {
        if (capsend < ncur) {
          PetscCall(PetscFree(sendidx));
          capsend = ncur;
          PetscCall(PetscMalloc1(capsend, &sendidx));
        }
        for (PetscInt k = 0; k < ncur; k++) {
          PetscReal xd = k < n ? stage->rec[k * particles->nvar + d] : c.pos[(k - n) * dim + d];
          if ((dir < 0 && xd < particles->sub_lo[d] + lists->rhalo) || (dir > 0 && xd >= particles->sub_hi[d] - lists->rhalo)) sendidx[nsend++] = k;
        }
      }
      PetscCallMPI(MPI_Sendrecv(&nsend, 1, MPIU_INT, dest, tag, &nrecv, 1, MPIU_INT, src, tag, comm, MPI_STATUS_IGNORE));
      PetscCall(PetscMalloc4(2 * nsend, &ibuf, 2 * nrecv, &ibufr, 2 * dim * nsend, &rbuf, 2 * dim * nrecv, &rbufr));
      for (PetscInt s = 0; s < nsend; s++) {
        PetscInt k = sendidx[s], g = k - n;
        ibuf[2 * s]     = k < n ? rank : c.orank[g];
        ibuf[2 * s + 1] = k < n ? k : c.oindex[g];
        for (PetscInt e = 0; e < dim; e++) {
          PetscReal sh                = (e == d) ? shift : 0.0;
          rbuf[2 * dim * s + e]       = (k < n ? stage->rec[k * particles->nvar + e] : c.pos[g * dim + e]) + sh;
          rbuf[2 * dim * s + dim + e] = (k < n ? 0.0 : c.shift[g * dim + e]) + sh;
        }
      }
      PetscCallMPI(MPI_Sendrecv(ibuf, (PetscMPIInt)(2 * nsend), MPIU_INT, dest, tag, ibufr, (PetscMPIInt)(2 * nrecv), MPIU_INT, src, tag, comm, MPI_STATUS_IGNORE));
      PetscCallMPI(MPI_Sendrecv(rbuf, (PetscMPIInt)(2 * dim * nsend), MPIU_REAL, dest, tag, rbufr, (PetscMPIInt)(2 * dim * nrecv), MPIU_REAL, src, tag, comm, MPI_STATUS_IGNORE));
      PetscCall(CandidatesGrow(&c, c.n + nrecv));
      for (PetscInt s = 0; s < nrecv; s++) {
        PetscInt k  = c.n + s;
        c.orank[k]  = ibufr[2 * s];
        c.oindex[k] = ibufr[2 * s + 1];
        for (PetscInt e = 0; e < dim; e++) {
          c.pos[k * dim + e]   = rbufr[2 * dim * s + e];
          c.shift[k * dim + e] = rbufr[2 * dim * s + dim + e];
        }
      }
      c.n += nrecv;
      PetscCall(PetscFree4(ibuf, ibufr, rbuf, rbufr));
    }
  }
  PetscCall(PetscFree(sendidx));

  /* keep the ghosts; owned particles are roots of the SF */
  particles->halo.nghost = c.n;
  PetscCall(PetscMalloc2(particles->halo.nghost, &particles->halo.origin_rank, particles->halo.nghost, &particles->halo.origin_index));
  PetscCall(PetscMalloc1(particles->halo.nghost * dim, &particles->halo.shift));
  PetscCall(PetscMalloc1(particles->halo.nghost, &remote));
  for (PetscInt g = 0; g < particles->halo.nghost; g++) {
    particles->halo.origin_rank[g]  = c.orank[g];
    particles->halo.origin_index[g] = c.oindex[g];
    remote[g].rank                  = c.orank[g];
    remote[g].index                 = c.oindex[g];
    for (PetscInt e = 0; e < dim; e++) particles->halo.shift[g * dim + e] = c.shift[g * dim + e];
  }
  PetscCall(PetscSFCreate(comm, &particles->halo.sf));
  PetscCall(PetscSFSetGraph(particles->halo.sf, n, particles->halo.nghost, NULL, PETSC_COPY_VALUES, remote, PETSC_COPY_VALUES));
  PetscCall(PetscSFSetUp(particles->halo.sf));
  PetscCall(BlockSF(comm, n, particles->halo.nghost, remote, particles->nvar, &particles->halo.sf_rec));
  PetscCall(BlockSF(comm, n, particles->halo.nghost, remote, SPAM_NAUX, &particles->halo.sf_aux));
  if (model->nxaux) PetscCall(BlockSF(comm, n, particles->halo.nghost, remote, model->nxaux, &particles->halo.sf_xaux));
  if (model->transport) PetscCall(BlockSF(comm, n, particles->halo.nghost, remote, model->nflux, &particles->halo.sf_flux));
  PetscCall(PetscFree(remote));
  PetscCall(PetscFree(c.orank));
  PetscCall(PetscFree(c.oindex));
  PetscCall(PetscFree(c.pos));
  PetscCall(PetscFree(c.shift));

  PetscCall(SpamWorkGrow(sim, n + particles->halo.nghost));
  PetscCall(PetscSFBcastBegin(particles->halo.sf, MPIU_INT, stage->ptype, stage->ptype + n, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(particles->halo.sf, MPIU_INT, stage->ptype, stage->ptype + n, MPI_REPLACE));
  PetscCall(PetscLogEventEnd(SPAM_HaloBuild, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Ghost records (positions, velocities, e) from their owners, then the periodic shifts; rec holds the owned
   records then room for the ghosts' (stride nvar): the RHS's own, or an observer's. */
PetscErrorCode SpamHaloRefreshRecords(SpamSim sim, PetscReal rec[])
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  PetscInt       n = particles->nown, dim = model->dim, nvar = particles->nvar;
  PetscReal     *ghost = rec + n * nvar;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscCall(PetscSFBcastBegin(particles->halo.sf_rec, MPIU_REAL, rec, ghost, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(particles->halo.sf_rec, MPIU_REAL, rec, ghost, MPI_REPLACE));
  for (PetscInt g = 0; g < particles->halo.nghost; g++)
    for (PetscInt e = 0; e < dim; e++) ghost[g * nvar + e] += particles->halo.shift[g * dim + e];
  PetscCall(PetscLogEventEnd(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Ghost values of one real per particle (an observer's array: owned, then room for the ghosts). */
PetscErrorCode SpamHaloRefreshReal(SpamSim sim, PetscReal a[])
{
  SpamParticles *particles = SpamSimParticles(sim);

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscCall(PetscSFBcastBegin(particles->halo.sf, MPIU_REAL, a, a + particles->nown, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(particles->halo.sf, MPIU_REAL, a, a + particles->nown, MPI_REPLACE));
  PetscCall(PetscLogEventEnd(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Ghost densities, pressures and temperatures, after pass 1. */
PetscErrorCode SpamHaloRefreshAux(SpamSim sim, SpamStage *st)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscCall(PetscSFBcastBegin(particles->halo.sf_aux, MPIU_REAL, st->aux, st->aux + particles->nown * SPAM_NAUX, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(particles->halo.sf_aux, MPIU_REAL, st->aux, st->aux + particles->nown * SPAM_NAUX, MPI_REPLACE));
  if (model->nxaux) { /* the fields the terms registered */
    PetscCall(PetscSFBcastBegin(particles->halo.sf_xaux, MPIU_REAL, st->xaux, st->xaux + particles->nown * model->nxaux, MPI_REPLACE));
    PetscCall(PetscSFBcastEnd(particles->halo.sf_xaux, MPIU_REAL, st->xaux, st->xaux + particles->nown * model->nxaux, MPI_REPLACE));
  }
  PetscCall(PetscLogEventEnd(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Ghost stresses and heat fluxes (over rho^2), after pass 2. */
PetscErrorCode SpamHaloRefreshFlux(SpamSim sim, SpamStage *st)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscCall(PetscSFBcastBegin(particles->halo.sf_flux, MPIU_REAL, st->flux, st->flux + particles->nown * model->nflux, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(particles->halo.sf_flux, MPIU_REAL, st->flux, st->flux + particles->nown * model->nflux, MPI_REPLACE));
  PetscCall(PetscLogEventEnd(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Ghost copies of any per-particle block of bs reals, without shifts: data holds the owned blocks then room for
   the ghosts'. What a module's own fields need on ghosts (the tangent vectors and their linearised densities,
   lyapunov/jvp.c), of widths only known at run time: the block SF of each width is made on first use after a
   halo build (a few widths at most) and kept until the next. */
PetscErrorCode SpamHaloRefreshBlock(SpamSim sim, PetscInt bs, PetscReal data[])
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamHalo      *halo      = &particles->halo;
  PetscInt       b;

  PetscFunctionBegin;
  if (bs <= 0) PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(SPAM_GhostRefresh, 0, 0, 0, 0));
  for (b = 0; b < halo->nblock && halo->bs_block[b] != bs; b++) { }
  if (b == halo->nblock) {
    PetscSFNode *remote;
    PetscCheck(halo->nblock < 4, PETSC_COMM_SELF, PETSC_ERR_SUP, "More than 4 widths of ghost blocks");
    PetscCall(PetscMalloc1(halo->nghost, &remote));
    for (PetscInt g = 0; g < halo->nghost; g++) {
      remote[g].rank  = halo->origin_rank[g];
      remote[g].index = halo->origin_index[g];
    }
    PetscCall(BlockSF(PetscObjectComm((PetscObject)sim), particles->nown, halo->nghost, remote, bs, &halo->sf_block[b]));
    PetscCall(PetscFree(remote));
    halo->bs_block[b] = bs;
    halo->nblock++;
  }
  PetscCall(PetscSFBcastBegin(halo->sf_block[b], MPIU_REAL, data, data + particles->nown * bs, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(halo->sf_block[b], MPIU_REAL, data, data + particles->nown * bs, MPI_REPLACE));
  PetscCall(PetscLogEventEnd(SPAM_GhostRefresh, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
