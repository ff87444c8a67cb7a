/* The box decomposition: a DMDA of interaction-range cells, used only for its ownership ranges. */
#include <petsc/private/petscimpl.h>
#include <petscdmda.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/parallelimpl.h>
#include <string.h>

/* floor(q) clamped to [0, n - 1], NaN to 0: a real that does not fit a PetscInt must not be cast (undefined) */
static inline PetscInt CellIndex(PetscReal q, PetscInt n)
{
  if (!(q >= 1.0)) return 0;
  if (q >= (PetscReal)(n - 1)) return n - 1;
  return (PetscInt)q;
}

PetscErrorCode SpamDecompositionSetUp(SpamSim sim)
{
  SpamParticles  *particles = SpamSimParticles(sim);
  SpamModel      *model     = SpamSimModel(sim);
  SpamLists      *lists     = SpamSimLists(sim);
  MPI_Comm        comm      = PetscObjectComm((PetscObject)sim);
  PetscMPIInt     size, rank;
  DMBoundaryType  bt[SPAM_MAX_DIM];
  PetscInt        M[SPAM_MAX_DIM] = {1, 1, 1}, ncells = 1;
  const PetscInt *lr[SPAM_MAX_DIM] = {NULL, NULL, NULL};
  char            range[64];

  PetscFunctionBegin;
  /* what sets the ghosts' range: -spam_h, or a term that reaches further (SpamTerm.range) */
  if (model->rwide > model->rcut) PetscCall(PetscSNPrintf(range, sizeof(range), "a term's range %g", (double)model->rwide));
  else PetscCall(PetscSNPrintf(range, sizeof(range), "-spam_h %g", (double)model->h));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  for (PetscInt d = 0; d < model->dim; d++) {
    PetscReal q = particles->L[d] / lists->rhalo;
    /* cells of the list range, counted in reals first: a tiny h or a huge box must not overflow the count */
    PetscCheck(PetscIsNormalReal(particles->L[d]) && PetscIsNormalReal(lists->rhalo) && q < 1e6 && (PetscReal)ncells * PetscMax(q, 1.0) < 1e8, comm, PETSC_ERR_ARG_OUTOFRANGE, "The box is %g wide in direction %" PetscInt_FMT ", %g times the list range %g (%s plus -spam_skin %g): at most 1e6 cells a direction and 1e8 in all; enlarge -spam_h or make the box (its scene's size options) smaller",
               (double)particles->L[d], d, (double)q, (double)lists->rhalo, range, (double)lists->skin);
    M[d] = PetscMax(1, CellIndex(q, PETSC_MAX_INT));
    ncells *= M[d];
    bt[d] = particles->periodic[d] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE;
  }
  /* each rank's subdomain must be at least one list range wide: its halo reaches only its neighbours */
  if (ncells < size) {
    char box[128] = "";
    for (PetscInt d = 0; d < model->dim; d++) PetscCall(PetscSNPrintf(box + strlen(box), sizeof(box) - strlen(box), "%s%g", d ? " x " : "", (double)particles->L[d]));
    SETERRQ(comm, PETSC_ERR_ARG_OUTOFRANGE, "The box %s holds only %" PetscInt_FMT " cell(s) of the list range %g (%s plus -spam_skin %g) but %d ranks were started: each rank needs one; use at most %" PetscInt_FMT " rank(s), a smaller -spam_h or a larger box", box, ncells,
            (double)lists->rhalo, range, (double)lists->skin, size, ncells);
  }
  switch (model->dim) {
  case 1: PetscCall(DMDACreate1d(comm, bt[0], M[0], 1, 0, NULL, &particles->decomp)); break;
  case 2: PetscCall(DMDACreate2d(comm, bt[0], bt[1], DMDA_STENCIL_BOX, M[0], M[1], PETSC_DECIDE, PETSC_DECIDE, 1, 0, NULL, NULL, &particles->decomp)); break;
  default: PetscCall(DMDACreate3d(comm, bt[0], bt[1], bt[2], DMDA_STENCIL_BOX, M[0], M[1], M[2], PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, 1, 0, NULL, NULL, NULL, &particles->decomp));
  }
  PetscCall(PetscObjectSetOptions((PetscObject)particles->decomp, ((PetscObject)sim)->options));
  PetscCall(DMSetOptionsPrefix(particles->decomp, "spam_decomp_"));
  PetscCall(DMSetFromOptions(particles->decomp));
  PetscCall(DMSetUp(particles->decomp));
  PetscCall(DMDAGetInfo(particles->decomp, NULL, NULL, NULL, NULL, &particles->proc_grid[0], &particles->proc_grid[1], &particles->proc_grid[2], NULL, NULL, NULL, NULL, NULL, NULL));
  PetscCall(DMDAGetOwnershipRanges(particles->decomp, &lr[0], &lr[1], &lr[2]));
  {
    PetscInt r = rank;
    for (PetscInt d = 0; d < SPAM_MAX_DIM; d++) {
      PetscInt np              = d < model->dim ? particles->proc_grid[d] : 1;
      particles->proc_coord[d] = r % np;
      r /= np;
    }
  }
  for (PetscInt d = 0; d < model->dim; d++) {
    particles->ncell_global[d] = M[d];
    particles->cell_width[d]   = particles->L[d] / M[d];
    PetscCall(PetscMalloc1(particles->proc_grid[d] + 1, &particles->cell_ranges[d]));
    particles->cell_ranges[d][0] = 0;
    for (PetscInt k = 0; k < particles->proc_grid[d]; k++) particles->cell_ranges[d][k + 1] = particles->cell_ranges[d][k] + lr[d][k];
    particles->sub_lo[d] = particles->box_lo[d] + particles->cell_ranges[d][particles->proc_coord[d]] * particles->cell_width[d];
    particles->sub_hi[d] = particles->box_lo[d] + particles->cell_ranges[d][particles->proc_coord[d] + 1] * particles->cell_width[d];
    if (particles->proc_coord[d] == particles->proc_grid[d] - 1) particles->sub_hi[d] = particles->box_hi[d];
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SpamDecompositionDestroy(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);

  PetscFunctionBegin;
  PetscCall(DMDestroy(&particles->decomp));
  for (PetscInt d = 0; d < SPAM_MAX_DIM; d++) PetscCall(PetscFree(particles->cell_ranges[d]));
  PetscFunctionReturn(0);
}

/* The rank owning a position: periodic directions wrapped, others assigned to the edge process. */
PetscErrorCode SpamOwnerRank(SpamSim sim, const PetscReal x[], PetscMPIInt *owner)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  PetscInt       r = 0, stride = 1;

  PetscFunctionBegin;
  for (PetscInt d = 0; d < model->dim; d++) {
    PetscReal s = (x[d] - particles->box_lo[d]) / particles->cell_width[d];
    PetscInt  c, lo = 0, hi = particles->proc_grid[d];

    if (particles->periodic[d]) s -= particles->ncell_global[d] * PetscFloorReal(s / particles->ncell_global[d]);
    c = CellIndex(s, particles->ncell_global[d]);
    while (hi - lo > 1) { /* the process whose cell range holds c */
      PetscInt mid = (lo + hi) / 2;
      if (particles->cell_ranges[d][mid] <= c) lo = mid;
      else hi = mid;
    }
    r += lo * stride;
    stride *= particles->proc_grid[d];
  }
  *owner = (PetscMPIInt)r;
  PetscFunctionReturn(0);
}
