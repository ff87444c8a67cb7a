/* Thermostats (seed section 2): deterministic, time-reversible friction on the velocities of the thermostatted
   particles, dv_i/dt += -zeta v_i, with
     isokinetic (Gauss):  zeta = sum F_i . v_i / sum m_i v_i^2 at every RHS (F_i = m_i dv_i/dt of the other terms),
                          so that their kinetic energy K is constant;
     nosehoover:          zeta a global state slot, d zeta/dt = (K / K0 - 1) / tau^2, K0 = (d N / 2) kT,
                          N the thermostatted particles (-spam_thermostat_T kT, -spam_thermostat_tau tau).
   Which particles: by type (-spam_thermostat_types atom,fluid; default every type but walls) and optionally slabs
   (-spam_thermostat_region y0,y1[,y2,y3,...]: y0 <= y < y1, the wrapped position), each slab a reservoir of its
   own, with its own zeta and kT (-spam_thermostat_T kT0,kT1,...; one value serves every slab): a channel's two
   walls at two temperatures. With -spam_thermostat_frame region the velocities are taken relative to each slab's
   mean, v_i - <v>, so the friction conserves each slab's momentum (a sheared fluid's streaming is neither heat nor
   dragged; K0 counts d (N - 1) degrees of freedom). -spam_thermostat_ramp l > 0 fades the friction in over a
   width l inside each slab's edges, dv_i/dt += -zeta s(y_i) (v_i - <v>) with s rising from 0 to 1 as 6u^5 - 15u^4
   + 10u^3 (twice differentiable) and <v>, K and N weighted by s: a particle crossing an edge then makes no jump in
   the rates, which RK4 would integrate to first order only (the energy balance's error). The friction acts while t < -spam_thermostat_until
   (default: always); after it zeta = 0 and the run is Newtonian. The heat the friction takes out, the reservoir
   energy R with dR/dt = sum zeta sum m_i (v_i - <v>)^2 = 2 zeta K, is a second global slot, integrated by the TS
   with the state: E + R is conserved to the integrator's accuracy (the summary's thermostat_conserved_drift_rel; R
   counts among the terms' energies, so energy_drift_rel is that drift too, and the blow-up check watches it). Runs
   last among the terms, after the pair forces, walls and body forces it balances. */
#include <spam/impl/termimpl.h>

static const char *const ThermostatKinds[]  = {"none", "isokinetic", "nosehoover", "SpamThermostatKind", "SPAM_THERMOSTAT_", NULL};
static const char *const ThermostatFrames[] = {"lab", "region", "SpamThermostatFrame", "SPAM_THERMOSTAT_FRAME_", NULL};

#define SPAM_THERMOSTAT_MAX_REGIONS 4

typedef struct {
  PetscInt  kind, frame; /* frame 1: velocities relative to each region's mean */
  PetscReal kT[SPAM_THERMOSTAT_MAX_REGIONS], tau, until;
  PetscBool type_on[SPAM_MAX_TYPES], types_given; /* by type (-spam_thermostat_types); default: the fluid and atom classes */
  PetscReal region[2 * SPAM_THERMOSTAT_MAX_REGIONS];
  PetscInt  nreg; /* reservoirs: the slabs of -spam_thermostat_region, or one of every selected particle */
  PetscBool has_region;
  PetscReal ramp; /* the width over which each slab's friction fades in (0: a step) */
  PetscInt  slot_zeta[SPAM_THERMOSTAT_MAX_REGIONS], slot_res;
  /* at the last stage, by region: sum s m (v - <v>)^2, the degrees of freedom per dimension, zeta, <v> */
  PetscReal mv2[SPAM_THERMOSTAT_MAX_REGIONS], count[SPAM_THERMOSTAT_MAX_REGIONS], zeta[SPAM_THERMOSTAT_MAX_REGIONS], vbar[SPAM_THERMOSTAT_MAX_REGIONS][4]; /* [3]: the mean's degrees of freedom */
} Thermostat;

static PetscErrorCode ThermostatSetFromOptions(SpamTerm term, SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  Thermostat *th         = (Thermostat *)term->data;
  char        types[256] = "";
  PetscInt    nr = 2 * SPAM_THERMOSTAT_MAX_REGIONS, nT = SPAM_THERMOSTAT_MAX_REGIONS;
  PetscBool   flg;
  MPI_Comm    comm = PetscObjectComm((PetscObject)sim);

  PetscFunctionBegin;
  PetscCall(PetscOptionsEnum("-spam_thermostat", "Thermostat: none, isokinetic (Gauss) or nosehoover", "SpamTermCreate_Thermostat", ThermostatKinds, (PetscEnum)th->kind, (PetscEnum *)&th->kind, NULL));
  PetscCall(PetscOptionsRealArray("-spam_thermostat_T", "Nose-Hoover target temperature kT, or one per region of -spam_thermostat_region", "SpamTermCreate_Thermostat", th->kT, &nT, &flg));
  if (!flg) nT = 1;
  PetscCall(PetscOptionsEnum("-spam_thermostat_frame", "Velocities thermostatted: lab, or region (relative to each region's mean velocity; conserves its momentum)", "SpamTermCreate_Thermostat", ThermostatFrames, (PetscEnum)th->frame, (PetscEnum *)&th->frame, NULL));
  PetscCall(PetscOptionsReal("-spam_thermostat_tau", "Nose-Hoover relaxation time tau", "SpamTermCreate_Thermostat", th->tau, &th->tau, NULL));
  PetscCall(PetscOptionsReal("-spam_thermostat_until", "The thermostat acts while t < this time, then the run is Newtonian", "SpamTermCreate_Thermostat", th->until, &th->until, NULL));
  PetscCall(PetscOptionsString("-spam_thermostat_types", "Types thermostatted, comma-separated (names of -spam_types; default every type of class fluid or atom)", "SpamTermCreate_Thermostat", types, types, sizeof(types), &flg));
  if (flg) {
    PetscToken tokens;
    char      *tok;
    for (PetscInt t = 0; t < SPAM_MAX_TYPES; t++) th->type_on[t] = PETSC_FALSE;
    th->types_given = PETSC_TRUE;
    PetscCall(PetscTokenCreate(types, ',', &tokens));
    PetscCall(PetscTokenFind(tokens, &tok));
    while (tok) {
      PetscInt t = -1;
      PetscCall(SpamRuleTableFindType(&SpamTermModel(sim)->rules, "-spam_thermostat_types", tok, &t));
      th->type_on[t] = PETSC_TRUE;
      PetscCall(PetscTokenFind(tokens, &tok));
    }
    PetscCall(PetscTokenDestroy(&tokens));
  }
  PetscCall(PetscOptionsRealArray("-spam_thermostat_region", "Thermostat only the particles with y0 <= y < y1, each slab its own reservoir: y0,y1[,y2,y3,...]", "SpamTermCreate_Thermostat", th->region, &nr, &th->has_region));
  th->nreg = th->has_region ? nr / 2 : 1;
  PetscCheck(!th->has_region || (nr >= 2 && nr % 2 == 0), comm, PETSC_ERR_ARG_WRONG, "-spam_thermostat_region takes pairs y0,y1[,y2,y3,...] (at most %d), got %" PetscInt_FMT " values", SPAM_THERMOSTAT_MAX_REGIONS, nr);
  for (PetscInt r = 0; r < th->nreg && th->has_region; r++) {
    PetscCheck(th->region[2 * r] < th->region[2 * r + 1], comm, PETSC_ERR_ARG_WRONG, "-spam_thermostat_region takes y0,y1 with y0 < y1 (region %" PetscInt_FMT ": %g,%g)", r, (double)th->region[2 * r], (double)th->region[2 * r + 1]);
    for (PetscInt q = 0; q < r; q++)
      PetscCheck(th->region[2 * r] >= th->region[2 * q + 1] || th->region[2 * r + 1] <= th->region[2 * q], comm, PETSC_ERR_ARG_WRONG, "-spam_thermostat_region: regions %" PetscInt_FMT " and %" PetscInt_FMT " overlap", q, r);
  }
  PetscCall(PetscOptionsReal("-spam_thermostat_ramp", "Width inside each edge of a -spam_thermostat_region slab over which its friction fades in smoothly (0: a step)", "SpamTermCreate_Thermostat", th->ramp, &th->ramp, NULL));
  PetscCheck(th->ramp >= 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_thermostat_ramp must be >= 0, got %g", (double)th->ramp);
  for (PetscInt r = 0; r < th->nreg && th->has_region; r++)
    PetscCheck(2.0 * th->ramp <= th->region[2 * r + 1] - th->region[2 * r], comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_thermostat_ramp %g is wider than half the slab %g,%g of -spam_thermostat_region", (double)th->ramp, (double)th->region[2 * r],
               (double)th->region[2 * r + 1]);
  PetscCheck(nT == 1 || nT == th->nreg, comm, PETSC_ERR_ARG_WRONG, "-spam_thermostat_T takes one kT or one per region of -spam_thermostat_region (%" PetscInt_FMT "), got %" PetscInt_FMT, th->nreg, nT);
  for (PetscInt r = nT; r < th->nreg; r++) th->kT[r] = th->kT[0];
  for (PetscInt r = 0; r < th->nreg; r++) PetscCheck(!th->kind || th->kT[r] > 0.0, comm, PETSC_ERR_ARG_OUTOFRANGE, "-spam_thermostat_T must be positive, got %g", (double)th->kT[r]);
  PetscCheck(!th->kind || th->tau > 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_thermostat_tau must be positive, got %g", (double)th->tau);
  PetscFunctionReturn(0);
}

static PetscErrorCode ThermostatSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  Thermostat *th = (Thermostat *)term->data;

  PetscFunctionBegin;
  *active = (PetscBool)(th->kind != 0);
  if (!*active) PetscFunctionReturn(0);
  PetscCheck(!th->has_region || SpamTermModel(sim)->dim > 1, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_thermostat_region selects by y: use -spam_dim 2 or 3");
  for (PetscInt r = 0; r < th->nreg; r++) {
    char name[32]    = "thermostat_zeta";
    th->slot_zeta[r] = -1;
    if (r) PetscCall(PetscSNPrintf(name, sizeof(name), "thermostat_zeta_%" PetscInt_FMT, r));
    if (th->kind == 2) PetscCall(SpamSimRegisterGlobalSlot(sim, name, &th->slot_zeta[r]));
  }
  PetscCall(SpamSimRegisterGlobalSlot(sim, "thermostat_reservoir", &th->slot_res));
  PetscFunctionReturn(0);
}

/* The reservoir of particle i, or -1 if it is not thermostatted, and its weight s in it (1 off the ramps) */
static inline PetscInt Selected(const Thermostat *th, const SpamModel *model, const SpamStage *st, PetscInt i, PetscReal *s)
{
  PetscInt t = st->ptype[i];

  *s = 1.0;
  if (t < 0 || t >= model->rules.ntypes) return -1;
  if (th->types_given ? !th->type_on[t] : !(SpamModelTypeClass(model, t) == SPAM_TYPE_FLUID || SpamModelTypeClass(model, t) == SPAM_TYPE_ATOM)) return -1;
  if (th->has_region) {
    PetscReal y = st->rec[i * (2 * model->dim + 1) + 1];
    for (PetscInt r = 0; r < th->nreg; r++)
      if (y >= th->region[2 * r] && y < th->region[2 * r + 1]) {
        PetscReal u = th->ramp > 0.0 ? PetscMin(y - th->region[2 * r], th->region[2 * r + 1] - y) / th->ramp : 1.0;
        if (u < 1.0) *s = u * u * u * (10.0 + u * (6.0 * u - 15.0));
        return *s > 0.0 ? r : -1;
      }
    return -1;
  }
  return 0;
}

static PetscErrorCode ThermostatParticle(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscReal F[])
{
  Thermostat *th  = (Thermostat *)term->data;
  PetscInt    dim = model->dim, bs = st->nstate, nvar = (2 * model->dim + 1), nreg = th->nreg, nm = SPAM_THERMOSTAT_MAX_REGIONS;
  PetscReal   loc[3 * SPAM_THERMOSTAT_MAX_REGIONS] = {0.0}, glob[3 * SPAM_THERMOSTAT_MAX_REGIONS];

  PetscFunctionBegin;
  for (PetscInt r = 0; r < nreg; r++)
    for (PetscInt d = 0; d < 4; d++) th->vbar[r][d] = 0.0;
  if (th->frame) { /* each region's mean velocity first: the friction acts on the velocities relative to it */
    PetscReal mom[5 * SPAM_THERMOSTAT_MAX_REGIONS] = {0.0}, gmom[5 * SPAM_THERMOSTAT_MAX_REGIONS];
    for (PetscInt i = 0; i < st->nown; i++) {
      const PetscReal *v = &st->rec[i * nvar + SPAM_V(dim)];
      PetscReal        m, s;
      PetscInt         r = Selected(th, model, st, i, &s);
      if (r < 0) continue;
      m = s * model->type_mass[st->ptype[i]];
      for (PetscInt d = 0; d < dim; d++) mom[5 * r + d] += m * v[d];
      mom[5 * r + 3] += m;
      mom[5 * r + 4] += s * m; /* sum s^2 m: the weighted mean's own degrees of freedom */
    }
    PetscCall((*st->sum)(st->sumctx, mom, gmom, 5 * nreg)); /* the sequencer sums over the ranks */
    for (PetscInt r = 0; r < nreg; r++) {
      for (PetscInt d = 0; d < dim && gmom[5 * r + 3] > 0.0; d++) th->vbar[r][d] = gmom[5 * r + d] / gmom[5 * r + 3];
      th->vbar[r][3] = gmom[5 * r + 3] > 0.0 ? gmom[5 * r + 4] / gmom[5 * r + 3] : 0.0;
    }
  }
  for (PetscInt i = 0; i < st->nown; i++) {
    const PetscReal *v = &st->rec[i * nvar + SPAM_V(dim)], *a = &F[i * bs + SPAM_V(dim)];
    PetscReal        m, s;
    PetscInt         r = Selected(th, model, st, i, &s);
    if (r < 0) continue;
    m = s * model->type_mass[st->ptype[i]];
    for (PetscInt d = 0; d < dim; d++) {
      PetscReal c = v[d] - th->vbar[r][d];
      loc[r] += m * c * c;
      loc[nm + r] += m * a[d] * c;
    }
    loc[2 * nm + r] += s;
  }
  PetscCall((*st->sum)(st->sumctx, loc, glob, 3 * nm)); /* the sequencer sums over the ranks */
  for (PetscInt r = 0; r < nreg; r++) {
    PetscReal zeta;
    th->mv2[r]   = glob[r];
    th->count[r] = glob[2 * nm + r] - th->vbar[r][3];
    if (st->time >= th->until) zeta = 0.0;
    else if (th->kind == 1) zeta = glob[r] > 0.0 ? glob[nm + r] / glob[r] : 0.0;
    else zeta = st->gslot[th->slot_zeta[r]];
    th->zeta[r] = zeta;
  }
  for (PetscInt i = 0; i < st->nown; i++) {
    const PetscReal *v = &st->rec[i * nvar + SPAM_V(dim)];
    PetscReal        s;
    PetscInt         r = Selected(th, model, st, i, &s);
    if (r < 0 || th->zeta[r] == 0.0) continue;
    for (PetscInt d = 0; d < dim; d++) F[i * bs + SPAM_V(dim) + d] -= s * th->zeta[r] * (v[d] - th->vbar[r][d]);
  }
  PetscFunctionReturn(0);
}

/* dR/dt = sum zeta sum m (v - <v>)^2; Nose-Hoover's d zeta/dt = (K/K0 - 1)/tau^2 in each region */
static PetscErrorCode ThermostatGlobal(SpamTerm term, const SpamModel *model, const SpamStage *st, PetscReal gdot[])
{
  Thermostat *th = (Thermostat *)term->data;

  PetscFunctionBegin;
  gdot[th->slot_res] = th->zeta[0] * th->mv2[0];
  for (PetscInt r = 1; r < th->nreg; r++) gdot[th->slot_res] += th->zeta[r] * th->mv2[r];
  for (PetscInt r = 0; r < th->nreg && th->kind == 2; r++) {
    PetscReal K0           = 0.5 * model->dim * th->count[r] * th->kT[r];
    gdot[th->slot_zeta[r]] = st->time < th->until && K0 > 0.0 ? (0.5 * th->mv2[r] / K0 - 1.0) / (th->tau * th->tau) : 0.0;
  }
  PetscFunctionReturn(0);
}

/* The reservoir R joins the energies (this rank's share: the carrier records are rank 0's), so that the run's
   total E + R is the conserved quantity its drift and the blow-up check watch. */
static PetscErrorCode ThermostatEnergy(SpamTerm term, const SpamModel *model, const SpamStage *ost, const PetscReal u[], PetscReal *energy)
{
  Thermostat *th = (Thermostat *)term->data;

  PetscFunctionBegin;
  (void)model;
  if (!SpamStageGlobalSlot(ost, u, th->slot_res, energy)) *energy = 0.0; /* the reservoir, on the rank of the slots */
  PetscFunctionReturn(0);
}

static PetscErrorCode ThermostatView(SpamTerm term, SpamSim sim, PetscViewer viewer)
{
  Thermostat *th                                            = (Thermostat *)term->data;
  char        types[SPAM_MAX_TYPES * (SPAM_TYPE_NAMES + 1)] = "";

  PetscFunctionBegin;
  for (PetscInt t = 0; t < SpamTermModel(sim)->rules.ntypes; t++)
    if (th->types_given ? th->type_on[t] : (SpamModelTypeClass(SpamTermModel(sim), t) == SPAM_TYPE_FLUID || SpamModelTypeClass(SpamTermModel(sim), t) == SPAM_TYPE_ATOM)) {
      PetscCall(PetscStrlcat(types, types[0] ? "," : "", sizeof(types)));
      PetscCall(PetscStrlcat(types, SpamTermModel(sim)->rules.name[t], sizeof(types)));
    }
  PetscCall(PetscViewerASCIIPrintf(viewer, "thermostat %s on %s", ThermostatKinds[th->kind], types));
  if (th->kind == 2) PetscCall(PetscViewerASCIIPrintf(viewer, ", tau %g", (double)th->tau));
  for (PetscInt r = 0; r < th->nreg; r++) {
    if (th->kind == 2) PetscCall(PetscViewerASCIIPrintf(viewer, ", kT %g", (double)th->kT[r]));
    if (th->has_region) PetscCall(PetscViewerASCIIPrintf(viewer, "%s%g <= y < %g", th->kind == 2 ? " at " : ", ", (double)th->region[2 * r], (double)th->region[2 * r + 1]));
  }
  if (th->ramp > 0.0) PetscCall(PetscViewerASCIIPrintf(viewer, ", fading in over %g", (double)th->ramp));
  if (th->frame) PetscCall(PetscViewerASCIIPrintf(viewer, ", velocities relative to each region's mean"));
  if (th->until < PETSC_MAX_REAL) PetscCall(PetscViewerASCIIPrintf(viewer, ", until t = %g", (double)th->until));
  PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_Thermostat(SpamTerm term)
{
  Thermostat *th;

  PetscFunctionBegin;
  PetscCall(PetscNew(&th));
  th->kT[0]                = 1.0;
  th->nreg                 = 1;
  th->tau                  = 1.0;
  th->until                = PETSC_MAX_REAL;
  term->data               = th;
  term->pair               = SPAM_PAIR_NONE;
  term->ops.setfromoptions = ThermostatSetFromOptions;
  term->ops.setup          = ThermostatSetUp;
  term->ops.particle       = ThermostatParticle;
  term->ops.global         = ThermostatGlobal;
  term->ops.energy         = ThermostatEnergy;
  term->ops.view           = ThermostatView;
  PetscFunctionReturn(0);
}
