/* Irving-Kirkwood fluxes across planes y = y_k (-spam_flux_planes N, evenly spaced over -spam_flux_range, by
   default between the two wall rows): the momentum flux (stress sigma_xy, sigma_yy) and the heat flux, each the
   sum of
     - the pairs that straddle the plane: the force F on the member above from the member below, and the power
       between them (md pairs F . (v_i + v_j)/2, continuum pairs the energy rates of pass 3), per area A;
     - the kinetic (convective) part in the slab of width dy about the plane: sum m c_y c / (A dy) and
       sum m c_y (e + c^2/2 + phi_i) / (A dy), with c = v - u_k the velocity relative to the slab's mean u_k;
   so sigma = -(pair + kinetic momentum flux) and q = the energy flux in the frame moving with u_k (J_E - Pi . u).
   Pairs of every kind count, wall pairs too: momentum is conserved pair by pair, so in a steady state the
   time-averaged sigma_xy is the same on every plane and equals the walls' momentum transfer per width.
   Sampled every -spam_flux_every steps, time-averaged from -spam_average_after with errors by the statistics
   module; with -spam_flux_interfaces y0,y1 (a hybrid strip's edges), the jump of each flux at the planes nearest
   the interfaces against the mean over all planes, sampled as a series of its own so its error sees the
   correlations. */
#include <spam/impl/simimpl.h>
#include <math.h>

enum {
  FX_SXY = 0,
  FX_SYY,
  FX_Q,
  FX_N
};
static const char *const FluxNames[FX_N]  = {"sigma_xy", "sigma_yy", "heat_flux"};
static const char *const JumpNames[2]     = {"momentum", "heat"};
static const PetscInt    JumpQuantity[2]  = {FX_SXY, FX_Q};
static const char *const InterfaceName[2] = {"lower", "upper"};

typedef struct {
  PetscInt   nplanes, every, dir, iface[2], niface;
  PetscReal  range[2], yiface[2], dy, area;
  PetscBool  range_given, started;
  PetscReal  t_last;      /* of the last sample */
  PetscReal *y, *u, *acc; /* planes; slab mean velocities (nplanes x dim); pair sums (nplanes x (dim + 1)) */
  PetscReal *phi;         /* owned particles' potential energy, phi/2 per md pair */
  PetscBool  check;       /* -spam_flux_check: phi against the md sweep's shares at every sample */
  PetscReal  check_err, check_scale;
  PetscReal *prof; /* slab sums over the samples from -spam_average_after: per type count, m vx, kT */
  PetscInt   nprof;
  PetscInt   phicap;
  SpamStats *st; /* nplanes x FX_N */
  SpamStats  mean[FX_N], jump[2][2];
  void      *work; /* the sequencer's observer arrays */
  SpamSim    sim;
} Fluxes;

/* The pair's share on every plane it straddles: the force on the member above, and the power into it, less
   u_k . F (so the heat flux is the energy flux in the slab's frame). */
static PetscErrorCode FluxVisit(void *ctx, PetscInt i, PetscInt j, PetscReal wt, const PetscReal xi[], const PetscReal xj[], const PetscReal F[], PetscReal P, PetscReal phi)
{
  Fluxes        *fx  = (Fluxes *)ctx;
  SpamSim        sim = fx->sim;
  const PetscInt dim = sim->model.dim, dir = fx->dir, nown = sim->particles.nown;
  PetscReal      yi = xi[dir], yj = xj[dir], lo = PetscMin(yi, yj), hi = PetscMax(yi, yj);

  PetscFunctionBegin;
  if (phi != 0.0) {
    if (i < nown) fx->phi[i] += 0.5 * phi;
    if (j < nown) fx->phi[j] += 0.5 * phi;
  }
  for (PetscInt k = 0; k < fx->nplanes; k++) {
    PetscReal s, uF = 0.0, *a = &fx->acc[k * (dim + 1)], L = sim->particles.periodic[dir] ? sim->particles.box_hi[dir] - sim->particles.box_lo[dir] : 0.0;
    /* a ghost may be a periodic image: the pair straddles the plane or one of its images */
    if (!(lo < fx->y[k] && fx->y[k] <= hi) && !(L > 0.0 && ((lo < fx->y[k] - L && fx->y[k] - L <= hi) || (lo < fx->y[k] + L && fx->y[k] + L <= hi)))) continue;
    s = yi > yj ? wt : -wt; /* i above: F is the force across the plane on the upper side */
    for (PetscInt d = 0; d < dim; d++) {
      a[d] += s * F[d];
      uF += fx->u[k * dim + d] * F[d];
    }
    a[dim] += s * (P - uF);
  }
  PetscFunctionReturn(0);
}

static PetscInt SlabOf(const Fluxes *fx, PetscReal y)
{
  PetscInt k = (PetscInt)PetscFloorReal((y - fx->range[0]) / fx->dy);
  return k >= 0 && k < fx->nplanes ? k : -1;
}

static PetscErrorCode FluxesStart(Fluxes *fx, SpamSim sim, const PetscReal u[], PetscReal t)
{
  PetscInt         dim = sim->model.dim, bs = sim->particles.nstate, dir = fx->dir;
  SpamStatsOptions opt;
  PetscReal        dt, loc[4] = {0.0, 0.0, 0.0, 0.0}, glob[4];

  PetscFunctionBegin;
  if (!fx->range_given) { /* between the wall rows (groups 1 and 2), else the box */
    fx->range[0] = sim->particles.box_lo[dir];
    fx->range[1] = sim->particles.box_hi[dir];
    for (PetscInt p = 0; p < sim->particles.nown; p++)
      if (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_WALL && (sim->stage.pgroup[p] == 1 || sim->stage.pgroup[p] == 2)) {
        loc[2 * (sim->stage.pgroup[p] - 1)] += u[p * bs + dir];
        loc[2 * (sim->stage.pgroup[p] - 1) + 1] += 1.0;
      }
    PetscCall(MPIU_Allreduce(loc, glob, 4, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
    if (glob[1] > 0 && glob[3] > 0) {
      fx->range[0] = PetscMin(glob[0] / glob[1], glob[2] / glob[3]);
      fx->range[1] = PetscMax(glob[0] / glob[1], glob[2] / glob[3]);
    }
  }
  PetscCheck(fx->range[1] > fx->range[0], PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_flux_range: needs lo < hi, got %g,%g", (double)fx->range[0], (double)fx->range[1]);
  fx->dy   = (fx->range[1] - fx->range[0]) / fx->nplanes;
  fx->area = 1.0;
  for (PetscInt d = 0; d < dim; d++)
    if (d != dir) fx->area *= sim->particles.box_hi[d] - sim->particles.box_lo[d];
  for (PetscInt k = 0; k < fx->nplanes; k++) fx->y[k] = fx->range[0] + (k + 0.5) * fx->dy;
  for (PetscInt q = 0; q < fx->niface; q++) { /* the plane nearest each interface */
    PetscInt best = 0;
    for (PetscInt k = 1; k < fx->nplanes; k++)
      if (PetscAbsReal(fx->y[k] - fx->yiface[q]) < PetscAbsReal(fx->y[best] - fx->yiface[q])) best = k;
    fx->iface[q] = best;
  }
  PetscCall(SpamMonitorStatsOptions(sim, t, SPAM_STATS_START_FIXED, &opt, &dt));
  for (PetscInt k = 0; k < fx->nplanes * FX_N; k++) PetscCall(SpamStatsCreate(fx->every * dt, &opt, &fx->st[k]));
  for (PetscInt q = 0; q < FX_N; q++) PetscCall(SpamStatsCreate(fx->every * dt, &opt, &fx->mean[q]));
  for (PetscInt q = 0; q < fx->niface; q++)
    for (PetscInt c = 0; c < 2; c++) PetscCall(SpamStatsCreate(fx->every * dt, &opt, &fx->jump[q][c]));
  fx->started = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static PetscErrorCode FluxesObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  Fluxes          *fx  = (Fluxes *)mon->ctx;
  PetscInt         dim = sim->model.dim, bs = sim->particles.nstate, dir = fx->dir, N = fx->nplanes, nacc = N * (dim + 1);
  const PetscReal *u = o->u;
  PetscReal       *slab, *kin, *glob, val[FX_N], vmean[FX_N] = {0.0, 0.0, 0.0};
  MPI_Comm         comm = PetscObjectComm((PetscObject)sim);

  PetscFunctionBegin;
  if (o->step % fx->every) PetscFunctionReturn(0);
  if (!fx->started) PetscCall(FluxesStart(fx, sim, u, o->t));
  fx->t_last = o->t;
  if (fx->phicap < sim->particles.nown) {
    PetscCall(PetscFree(fx->phi));
    fx->phicap = sim->particles.nown + sim->particles.nown / 4 + 1;
    PetscCall(PetscMalloc1(fx->phicap, &fx->phi));
  }
  PetscCall(PetscCalloc3(N * (dim + 1), &slab, nacc, &kin, N * (dim + 1) + nacc, &glob));
  /* the slabs' mean velocities: mass and momentum of the particles (walls excluded) in each */
  for (PetscInt p = 0; p < sim->particles.nown; p++) {
    PetscInt  k = SlabOf(fx, u[p * bs + dir] + sim->particles.offset[p * dim + dir]);
    PetscReal m = sim->model.mass_typed ? sim->model.type_mass[sim->stage.ptype[p]] : sim->model.mass;
    if (k < 0 || SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_WALL) continue;
    slab[k * (dim + 1) + dim] += m;
    for (PetscInt d = 0; d < dim; d++) slab[k * (dim + 1) + d] += m * u[p * bs + SPAM_V(dim) + d];
  }
  PetscCall(MPIU_Allreduce(slab, glob, N * (dim + 1), MPIU_REAL, MPIU_SUM, comm));
  for (PetscInt k = 0; k < N; k++)
    for (PetscInt d = 0; d < dim; d++) fx->u[k * dim + d] = glob[k * (dim + 1) + dim] > 0.0 ? glob[k * (dim + 1) + d] / glob[k * (dim + 1) + dim] : 0.0;
  if (o->t >= sim->mon.average_after) {
    PetscCall(SpamPipelineObserveDensity(sim, u)); /* the fluid's kT for the profiles */
    fx->nprof++;
  }
  /* the pairs across each plane */
  PetscCall(PetscArrayzero(fx->acc, nacc));
  PetscCall(PetscArrayzero(fx->phi, sim->particles.nown));
  PetscCall(SpamPipelineObserveExchange(sim, u, &fx->work, FluxVisit, fx));
  if (fx->check) { /* the convective phi_i of the visit against the potential energy's own sweep */
    PetscReal *share, loc[2] = {0.0, 0.0}, glob[2];
    PetscCall(PetscMalloc1(sim->particles.nown + sim->particles.halo.nghost, &share));
    PetscCall(SpamPipelineObservePotentialShares(sim, u, share));
    for (PetscInt p = 0; p < sim->particles.nown; p++) {
      loc[0] = PetscMax(loc[0], PetscAbsReal(fx->phi[p] - share[p]));
      loc[1] = PetscMax(loc[1], PetscAbsReal(share[p]));
    }
    PetscCall(PetscFree(share));
    PetscCall(MPIU_Allreduce(loc, glob, 2, MPIU_REAL, MPIU_MAX, comm));
    fx->check_err   = PetscMax(fx->check_err, glob[0]);
    fx->check_scale = PetscMax(fx->check_scale, glob[1]);
  }
  /* the kinetic part in each slab, relative to its mean velocity */
  for (PetscInt p = 0; p < sim->particles.nown; p++) {
    const PetscReal *up = &u[p * bs];
    PetscInt         k  = SlabOf(fx, up[dir] + sim->particles.offset[p * dim + dir]);
    PetscReal        m = sim->model.mass_typed ? sim->model.type_mass[sim->stage.ptype[p]] : sim->model.mass, c[SPAM_MAX_DIM] = {0.0}, c2 = 0.0, en;
    if (k < 0 || SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_WALL) continue;
    for (PetscInt d = 0; d < dim; d++) {
      c[d] = up[SPAM_V(dim) + d] - fx->u[k * dim + d];
      c2 += c[d] * c[d];
    }
    en = 0.5 * c2 + fx->phi[p] / m + (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_FLUID ? up[SPAM_E(dim)] : 0.0);
    if (o->t >= sim->mon.average_after) { /* the profiles by type: a fluid particle's kT from its EOS, an atom's m c^2 / d */
      PetscReal *pr = &fx->prof[(k * 2 + (SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_ATOM)) * 3];
      pr[0] += 1.0;
      pr[1] += up[SPAM_V(dim)];
      pr[2] += SpamTypeClass(sim, sim->stage.ptype[p]) == SPAM_TYPE_ATOM ? m * c2 / dim : sim->obs.T[p];
    }
    for (PetscInt d = 0; d < dim; d++) kin[k * (dim + 1) + d] += m * c[dir] * c[d];
    kin[k * (dim + 1) + dim] += m * c[dir] * en;
  }
  for (PetscInt q = 0; q < nacc; q++) slab[q] = fx->acc[q] / fx->area + kin[q] / (fx->area * fx->dy);
  PetscCall(MPIU_Allreduce(slab, glob, nacc, MPIU_REAL, MPIU_SUM, comm));
  for (PetscInt k = 0; k < N; k++) {
    const PetscReal *g = &glob[k * (dim + 1)];
    val[FX_SXY]        = -g[0]; /* the momentum flux upward is -sigma . e_y */
    val[FX_SYY]        = -g[dir];
    val[FX_Q]          = g[dim];
    for (PetscInt q = 0; q < FX_N; q++) {
      PetscCall(SpamStatsPush(fx->st[k * FX_N + q], val[q]));
      vmean[q] += val[q] / N;
    }
  }
  for (PetscInt q = 0; q < FX_N; q++) PetscCall(SpamStatsPush(fx->mean[q], vmean[q]));
  for (PetscInt q = 0; q < fx->niface; q++)
    for (PetscInt c = 0; c < 2; c++) {
      PetscInt  Q = JumpQuantity[c];
      PetscReal v = Q == FX_SXY ? -glob[fx->iface[q] * (dim + 1)] : glob[fx->iface[q] * (dim + 1) + dim];
      PetscCall(SpamStatsPush(fx->jump[q][c], v - vmean[Q]));
    }
  PetscCall(PetscFree3(slab, kin, glob));
  PetscFunctionReturn(0);
}

static PetscErrorCode FluxesFinish(SpamMonitor mon, SpamSim sim)
{
  Fluxes         *fx = (Fluxes *)mon->ctx;
  PetscInt        N  = fx->nplanes, mid;
  PetscInt64      count;
  PetscReal      *prof, *err;
  SpamStatsResult r, rm[FX_N];
  char            name[SPAM_NAME_LEN];

  PetscFunctionBegin;
  if (fx->check) {
    PetscCall(SpamSimSetFigure(sim, "ik_phi_check_err", fx->check_err));
    PetscCall(SpamSimSetFigure(sim, "ik_phi_check_scale", fx->check_scale));
  }
  if (!fx->started || fx->t_last <= sim->mon.average_after) PetscFunctionReturn(0); /* the averages start there */
  PetscCall(SpamStatsGetCount(fx->mean[0], &count));
  if (count < 3) PetscFunctionReturn(0);
  PetscCall(PetscMalloc2(N, &prof, N, &err));
  PetscCall(SpamSimSetFigureList(sim, "flux_profile_y", N, fx->y));
  for (PetscInt q = 0; q < FX_N; q++) {
    for (PetscInt k = 0; k < N; k++) {
      PetscCall(SpamStatsCompute(fx->st[k * FX_N + q], &r));
      prof[k] = r.mean;
      err[k]  = r.err;
    }
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_profile", FluxNames[q]));
    PetscCall(SpamSimSetFigureList(sim, name, N, prof));
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_profile_err", FluxNames[q]));
    PetscCall(SpamSimSetFigureList(sim, name, N, err));
    /* the plane nearest the middle, and the mean over the planes (its own series: its error sees the planes'
       correlations) */
    mid = 0;
    for (PetscInt k = 1; k < N; k++)
      if (PetscAbsReal(fx->y[k] - 0.5 * (fx->range[0] + fx->range[1])) < PetscAbsReal(fx->y[mid] - 0.5 * (fx->range[0] + fx->range[1]))) mid = k;
    PetscCall(PetscSNPrintf(name, sizeof(name), "ik_%s_mid", FluxNames[q]));
    PetscCall(SpamSimSetFigure(sim, name, prof[mid]));
    PetscCall(PetscSNPrintf(name, sizeof(name), "ik_%s_mid_err", FluxNames[q]));
    PetscCall(SpamSimSetFigure(sim, name, err[mid]));
    PetscCall(SpamStatsCompute(fx->mean[q], &rm[q]));
    PetscCall(PetscSNPrintf(name, sizeof(name), "ik_%s_mean", FluxNames[q]));
    PetscCall(SpamSimSetFigure(sim, name, rm[q].mean));
    PetscCall(PetscSNPrintf(name, sizeof(name), "ik_%s_mean_err", FluxNames[q]));
    PetscCall(SpamSimSetFigure(sim, name, rm[q].err));
  }
  /* the walls' figures are totals over the width: sigma_xy A is the momentum transfer, q A the heat flow */
  PetscCall(SpamSimSetFigure(sim, "ik_momentum_transfer", rm[FX_SXY].mean * fx->area));
  PetscCall(SpamSimSetFigure(sim, "ik_momentum_transfer_err", rm[FX_SXY].err * fx->area));
  PetscCall(SpamSimSetFigure(sim, "ik_heat_flow", rm[FX_Q].mean * fx->area));
  PetscCall(SpamSimSetFigure(sim, "ik_heat_flow_err", rm[FX_Q].err * fx->area));
  PetscCall(SpamSimSetFigure(sim, "flux_plane_spacing", fx->dy));
  /* the jumps at the interfaces, relative to the mean over the planes; the figure is the larger of the two */
  for (PetscInt c = 0; c < 2 && fx->niface; c++) {
    PetscReal ref = PetscAbsReal(rm[JumpQuantity[c]].mean), worst = 0.0, worst_err = 0.0;
    for (PetscInt q = 0; q < fx->niface; q++) {
      PetscReal rel, rel_err;
      PetscCall(SpamStatsCompute(fx->jump[q][c], &r));
      rel     = ref > 0.0 ? r.mean / ref : 0.0;
      rel_err = ref > 0.0 ? PetscSqrtReal(PetscSqr(r.err / ref) + PetscSqr(rel * rm[JumpQuantity[c]].err / ref)) : 0.0;
      PetscCall(PetscSNPrintf(name, sizeof(name), "%s_flux_jump_rel_%s", JumpNames[c], InterfaceName[q]));
      PetscCall(SpamSimSetFigure(sim, name, rel));
      PetscCall(PetscSNPrintf(name, sizeof(name), "%s_flux_jump_rel_%s_err", JumpNames[c], InterfaceName[q]));
      PetscCall(SpamSimSetFigure(sim, name, rel_err));
      PetscCall(PetscSNPrintf(name, sizeof(name), "%s_flux_jump_plane_%s", JumpNames[c], InterfaceName[q]));
      PetscCall(SpamSimSetFigure(sim, name, fx->y[fx->iface[q]]));
      if (!q || PetscAbsReal(rel) > PetscAbsReal(worst)) {
        worst     = rel;
        worst_err = rel_err;
      }
    }
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_flux_jump_rel", JumpNames[c]));
    PetscCall(SpamSimSetFigure(sim, name, worst));
    PetscCall(PetscSNPrintf(name, sizeof(name), "%s_flux_jump_rel_err", JumpNames[c]));
    PetscCall(SpamSimSetFigure(sim, name, worst_err));
  }
  PetscCall(PetscFree2(prof, err));
  if (fx->nprof) { /* the slabs' profiles by type: number density, mean vx, kT (null where the slab had none) */
    PetscReal  *g, *col;
    const char *tn[2] = {"fluid", "atom"}, *qn[3] = {"density", "vx", "kT"};
    PetscCall(PetscMalloc2(6 * N, &g, N, &col));
    PetscCall(MPIU_Allreduce(fx->prof, g, 6 * N, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
    for (PetscInt t = 0; t < 2; t++)
      for (PetscInt q = 0; q < 3; q++) {
        for (PetscInt k = 0; k < N; k++) {
          PetscReal c = g[(k * 2 + t) * 3];
          col[k]      = q == 0 ? c / (fx->nprof * fx->area * fx->dy) : (c > 0.0 ? g[(k * 2 + t) * 3 + q] / c : (PetscReal)NAN);
        }
        PetscCall(PetscSNPrintf(name, sizeof(name), "slab_%s_%s", qn[q], tn[t]));
        PetscCall(SpamSimSetFigureList(sim, name, N, col));
      }
    PetscCall(PetscFree2(g, col));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode FluxesDestroy(SpamMonitor mon)
{
  Fluxes *fx = (Fluxes *)mon->ctx;

  PetscFunctionBegin;
  for (PetscInt k = 0; fx->st && k < fx->nplanes * FX_N; k++) PetscCall(SpamStatsDestroy(&fx->st[k]));
  for (PetscInt q = 0; q < FX_N; q++) PetscCall(SpamStatsDestroy(&fx->mean[q]));
  for (PetscInt q = 0; q < 2; q++)
    for (PetscInt c = 0; c < 2; c++) PetscCall(SpamStatsDestroy(&fx->jump[q][c]));
  PetscCall(PetscFree4(fx->y, fx->u, fx->acc, fx->st));
  PetscCall(PetscFree(fx->phi));
  PetscCall(PetscFree(fx->prof));
  PetscCall(SpamPipelineObserveExchangeFree(&fx->work));
  PetscCall(PetscFree(mon->ctx));
  PetscFunctionReturn(0);
}

/* For a checkpoint: a header (started, last sample time, range, spacing, area, profile samples, interface planes,
   plane count), the planes, the profiles summed over the ranks, then every series' statistics after its length.
   Collective. */
enum {
  FH_STARTED = 0,
  FH_TLAST,
  FH_RANGE0,
  FH_RANGE1,
  FH_DY,
  FH_AREA,
  FH_NPROF,
  FH_IFACE0,
  FH_IFACE1,
  FH_N,
  FH_NHEAD
};

static PetscInt FluxesNStats(const Fluxes *fx)
{
  return fx->nplanes * FX_N + FX_N + 2 * fx->niface;
}

static SpamStats *FluxesStatsAt(Fluxes *fx, PetscInt q)
{
  PetscInt N = fx->nplanes * FX_N;
  if (q < N) return &fx->st[q];
  if (q < N + FX_N) return &fx->mean[q - N];
  q -= N + FX_N;
  return &fx->jump[q / 2][q % 2];
}

static PetscErrorCode FluxesSave(SpamMonitor mon, SpamSim sim, PetscInt *n, PetscReal **buf)
{
  Fluxes    *fx = (Fluxes *)mon->ctx;
  PetscInt   N = fx->nplanes, ns = FluxesNStats(fx), m = FH_NHEAD + 7 * N, k = FH_NHEAD, *len;
  PetscReal *b, **sb;

  PetscFunctionBegin;
  PetscCall(PetscCalloc2(ns, &len, ns, &sb));
  for (PetscInt q = 0; q < ns && fx->started; q++) {
    PetscCall(SpamStatsSave(*FluxesStatsAt(fx, q), &len[q], &sb[q]));
    m += 1 + len[q];
  }
  PetscCall(PetscMalloc1(m, &b));
  b[FH_STARTED] = fx->started ? 1.0 : 0.0;
  b[FH_TLAST]   = fx->t_last;
  b[FH_RANGE0]  = fx->range[0];
  b[FH_RANGE1]  = fx->range[1];
  b[FH_DY]      = fx->dy;
  b[FH_AREA]    = fx->area;
  b[FH_NPROF]   = (PetscReal)fx->nprof;
  b[FH_IFACE0]  = (PetscReal)fx->iface[0];
  b[FH_IFACE1]  = (PetscReal)fx->iface[1];
  b[FH_N]       = (PetscReal)N;
  PetscCall(PetscArraycpy(b + k, fx->y, N));
  k += N;
  PetscCall(MPIU_Allreduce(fx->prof, b + k, 6 * N, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  k += 6 * N;
  for (PetscInt q = 0; q < ns && fx->started; q++) {
    b[k++] = (PetscReal)len[q];
    PetscCall(PetscArraycpy(b + k, sb[q], len[q]));
    k += len[q];
    PetscCall(PetscFree(sb[q]));
  }
  PetscCall(PetscFree2(len, sb));
  *n   = k;
  *buf = b;
  PetscFunctionReturn(0);
}

/* ... and back: rank 0 holds the profiles' sums, the others start theirs from zero */
static PetscErrorCode FluxesLoad(SpamMonitor mon, SpamSim sim, PetscInt n, const PetscReal b[])
{
  Fluxes     *fx = (Fluxes *)mon->ctx;
  PetscInt    N = fx->nplanes, ns = FluxesNStats(fx), k = FH_NHEAD;
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)sim), &rank));
  PetscCheck(n >= FH_NHEAD + 7 * N && (PetscInt)b[FH_N] == N, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The fluxes monitor's record in the checkpoint does not fit this run's %" PetscInt_FMT " planes (-spam_flux_planes)", N);
  fx->started  = (PetscBool)(b[FH_STARTED] != 0.0);
  fx->t_last   = b[FH_TLAST];
  fx->range[0] = b[FH_RANGE0];
  fx->range[1] = b[FH_RANGE1];
  fx->dy       = b[FH_DY];
  fx->area     = b[FH_AREA];
  fx->nprof    = (PetscInt)b[FH_NPROF];
  fx->iface[0] = (PetscInt)b[FH_IFACE0];
  fx->iface[1] = (PetscInt)b[FH_IFACE1];
  PetscCall(PetscArraycpy(fx->y, b + k, N));
  k += N;
  if (!rank) PetscCall(PetscArraycpy(fx->prof, b + k, 6 * N));
  else PetscCall(PetscArrayzero(fx->prof, 6 * N));
  k += 6 * N;
  for (PetscInt q = 0; q < ns && fx->started; q++) {
    PetscInt len;
    PetscCheck(k < n && (len = (PetscInt)b[k]) >= 0 && k + 1 + len <= n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The fluxes monitor's record in the checkpoint is damaged");
    PetscCall(SpamStatsDestroy(FluxesStatsAt(fx, q)));
    PetscCall(SpamStatsLoad(len, b + k + 1, FluxesStatsAt(fx, q)));
    k += 1 + len;
  }
  PetscFunctionReturn(0);
}

/* -spam_flux_planes N (0: off) -spam_flux_range lo,hi -spam_flux_every K -spam_flux_interfaces y0,y1 -spam_flux_check, read by
   SpamSimSetFromOptions */
PetscErrorCode SpamMonitorAddFluxes(SpamSim sim)
{
  SpamMonitorOps ops = {FluxesObserve, FluxesFinish, NULL, FluxesDestroy, FluxesSave, FluxesLoad};
  Fluxes        *fx;
  PetscInt       N = sim->mon.flux_planes;

  PetscFunctionBegin;
  if (!N) PetscFunctionReturn(0);
  PetscCheck(sim->model.dim >= 2, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_flux_planes: the planes y = const need -spam_dim 2 or 3");
  PetscCall(PetscNew(&fx));
  fx->sim      = sim;
  fx->nplanes  = N;
  fx->dir      = 1;
  fx->every    = sim->mon.flux_every;
  fx->check    = sim->mon.flux_check;
  fx->iface[0] = fx->iface[1] = -1;
  fx->range_given             = sim->mon.flux_range_given;
  fx->range[0]                = sim->mon.flux_range[0];
  fx->range[1]                = sim->mon.flux_range[1];
  fx->niface                  = sim->mon.flux_interfaces_given ? 2 : 0;
  fx->yiface[0]               = sim->mon.flux_interfaces[0];
  fx->yiface[1]               = sim->mon.flux_interfaces[1];
  PetscCall(PetscCalloc4(N, &fx->y, N * sim->model.dim, &fx->u, N * (sim->model.dim + 1), &fx->acc, N * FX_N, &fx->st));
  PetscCall(PetscCalloc1(6 * N, &fx->prof));
  PetscCall(SpamSimMonitorAdd(sim, "fluxes", &ops, fx));
  PetscFunctionReturn(0);
}
