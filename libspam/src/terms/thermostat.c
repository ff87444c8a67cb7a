/* Thermostats (seed section 2): deterministic, time-reversible friction on the velocities of the thermostatted
   particles, dv_i/dt += -zeta v_i, with
     isokinetic (Gauss):  zeta = sum F_i . v_i / sum m_i v_i^2 at every RHS (F_i = m_i dv_i/dt of the other terms),
                          so that their kinetic energy K is constant;
     nosehoover:          zeta a global state slot, d zeta/dt = (K / K0 - 1) / tau^2, K0 = (d N / 2) kT,
                          N the thermostatted particles (-spam_thermostat_T kT, -spam_thermostat_tau tau).
   Which particles: by type (-spam_thermostat_types atom,fluid; default every type but walls) and optionally a slab
   (-spam_thermostat_region y0,y1: y0 <= y < y1, the wrapped position). The friction acts while t < -spam_thermostat_until
   (default: always); after it zeta = 0 and the run is Newtonian. The heat the friction takes out, the reservoir
   energy R with dR/dt = zeta sum m_i v_i^2 = 2 zeta K, is a second global slot, integrated by the TS with the
   state: E + R is conserved to the integrator's accuracy (the summary's thermostat_conserved_drift_rel; R counts
   among the terms' energies, so energy_drift_rel is that drift too, and the blow-up check watches it). Runs last
   among the terms, after the pair forces, walls and body forces it balances. */
#include <spam/impl/simimpl.h>

static const char *const ThermostatKinds[] = {"none", "isokinetic", "nosehoover", "SpamThermostatKind", "SPAM_THERMOSTAT_", NULL};

typedef struct {
  PetscInt  kind;
  PetscReal kT, tau, until;
  PetscBool type_on[SPAM_MAX_TYPES], types_given; /* by type (-spam_thermostat_types); default: the fluid and atom classes */
  PetscReal region[2];
  PetscBool has_region;
  PetscInt  slot_zeta, slot_res;
  PetscReal mv2, count, zeta; /* at the last stage: sum m v^2 and the number of thermostatted particles, zeta */
} Thermostat;

static PetscErrorCode ThermostatSetFromOptions(SpamTerm term, SpamSim sim, PetscOptionItems *PetscOptionsObject)
{
  Thermostat *th         = (Thermostat *)term->data;
  char        types[256] = "";
  PetscInt    two        = 2;
  PetscBool   flg;

  PetscFunctionBegin;
  PetscCall(PetscOptionsEnum("-spam_thermostat", "Thermostat: none, isokinetic (Gauss) or nosehoover", "SpamTermCreate_Thermostat", ThermostatKinds, (PetscEnum)th->kind, (PetscEnum *)&th->kind, NULL));
  PetscCall(PetscOptionsReal("-spam_thermostat_T", "Nose-Hoover target temperature kT", "SpamTermCreate_Thermostat", th->kT, &th->kT, NULL));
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
      PetscCall(SpamRuleTableFindType(&sim->rules, "-spam_thermostat_types", tok, &t));
      th->type_on[t] = PETSC_TRUE;
      PetscCall(PetscTokenFind(tokens, &tok));
    }
    PetscCall(PetscTokenDestroy(&tokens));
  }
  PetscCall(PetscOptionsRealArray("-spam_thermostat_region", "Thermostat only the particles with y0 <= y < y1: y0,y1", "SpamTermCreate_Thermostat", th->region, &two, &th->has_region));
  PetscCheck(!th->has_region || (two == 2 && th->region[0] < th->region[1]), PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_WRONG, "-spam_thermostat_region takes y0,y1 with y0 < y1");
  PetscCheck(!th->kind || th->kT > 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_thermostat_T must be positive, got %g", (double)th->kT);
  PetscCheck(!th->kind || th->tau > 0.0, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_OUTOFRANGE, "-spam_thermostat_tau must be positive, got %g", (double)th->tau);
  PetscFunctionReturn(0);
}

static PetscErrorCode ThermostatSetUp(SpamTerm term, SpamSim sim, PetscBool *active)
{
  Thermostat *th = (Thermostat *)term->data;

  PetscFunctionBegin;
  *active = (PetscBool)(th->kind != 0);
  if (!*active) PetscFunctionReturn(0);
  PetscCheck(!th->has_region || sim->dim > 1, PetscObjectComm((PetscObject)sim), PETSC_ERR_ARG_INCOMP, "-spam_thermostat_region selects by y: use -spam_dim 2 or 3");
  th->slot_zeta = -1;
  if (th->kind == 2) PetscCall(SpamSimRegisterGlobalSlot(sim, "thermostat_zeta", &th->slot_zeta));
  PetscCall(SpamSimRegisterGlobalSlot(sim, "thermostat_reservoir", &th->slot_res));
  PetscFunctionReturn(0);
}

static inline PetscBool Selected(const Thermostat *th, SpamSim sim, PetscInt i)
{
  PetscInt t = sim->ptype[i];

  if (t < 0 || t >= sim->rules.ntypes) return PETSC_FALSE;
  if (th->types_given ? !th->type_on[t] : !(SpamTypeClass(sim, t) == SPAM_TYPE_FLUID || SpamTypeClass(sim, t) == SPAM_TYPE_ATOM)) return PETSC_FALSE;
  if (th->has_region) {
    PetscReal y = sim->rec[i * sim->nvar + 1];
    if (y < th->region[0] || y >= th->region[1]) return PETSC_FALSE;
  }
  return PETSC_TRUE;
}

static PetscErrorCode ThermostatParticle(SpamTerm term, SpamSim sim, PetscReal F[])
{
  Thermostat *th  = (Thermostat *)term->data;
  PetscInt    dim = sim->dim, bs = sim->nstate, nvar = sim->nvar;
  PetscReal   loc[3] = {0.0, 0.0, 0.0}, glob[3], zeta;

  PetscFunctionBegin;
  for (PetscInt i = 0; i < sim->nown; i++) {
    const PetscReal *v = &sim->rec[i * nvar + SPAM_V(dim)], *a = &F[i * bs + SPAM_V(dim)];
    PetscReal        m;
    if (!Selected(th, sim, i)) continue;
    m = sim->type_mass[sim->ptype[i]];
    for (PetscInt d = 0; d < dim; d++) {
      loc[0] += m * v[d] * v[d];
      loc[1] += m * a[d] * v[d];
    }
    loc[2] += 1.0;
  }
  PetscCall(MPIU_Allreduce(loc, glob, 3, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  th->mv2   = glob[0];
  th->count = glob[2];
  if (sim->stage_time >= th->until) zeta = 0.0;
  else if (th->kind == 1) zeta = glob[0] > 0.0 ? glob[1] / glob[0] : 0.0;
  else zeta = sim->gslot[th->slot_zeta];
  th->zeta = zeta;
  if (zeta != 0.0)
    for (PetscInt i = 0; i < sim->nown; i++) {
      const PetscReal *v = &sim->rec[i * nvar + SPAM_V(dim)];
      if (!Selected(th, sim, i)) continue;
      for (PetscInt d = 0; d < dim; d++) F[i * bs + SPAM_V(dim) + d] -= zeta * v[d];
    }
  PetscFunctionReturn(0);
}

/* dR/dt = zeta sum m v^2; Nose-Hoover's d zeta/dt = (K/K0 - 1)/tau^2 */
static PetscErrorCode ThermostatGlobal(SpamTerm term, SpamSim sim, PetscReal gdot[])
{
  Thermostat *th = (Thermostat *)term->data;

  PetscFunctionBegin;
  gdot[th->slot_res] = th->zeta * th->mv2;
  if (th->kind == 2) {
    PetscReal K0        = 0.5 * sim->dim * th->count * th->kT;
    gdot[th->slot_zeta] = sim->stage_time < th->until && K0 > 0.0 ? (0.5 * th->mv2 / K0 - 1.0) / (th->tau * th->tau) : 0.0;
  }
  PetscFunctionReturn(0);
}

/* The reservoir R joins the energies (this rank's share: the carrier records are rank 0's), so that the run's
   total E + R is the conserved quantity its drift and the blow-up check watch. */
static PetscErrorCode ThermostatEnergy(SpamTerm term, SpamSim sim, const PetscReal u[], PetscReal *energy)
{
  Thermostat *th = (Thermostat *)term->data;

  PetscFunctionBegin;
  *energy = sim->ncarrier_local ? u[sim->nown * sim->nstate + th->slot_res] : 0.0;
  PetscFunctionReturn(0);
}

static PetscErrorCode ThermostatView(SpamTerm term, SpamSim sim, PetscViewer viewer)
{
  Thermostat *th                                            = (Thermostat *)term->data;
  char        types[SPAM_MAX_TYPES * (SPAM_TYPE_NAMES + 1)] = "";

  PetscFunctionBegin;
  for (PetscInt t = 0; t < sim->rules.ntypes; t++)
    if (th->types_given ? th->type_on[t] : (SpamTypeClass(sim, t) == SPAM_TYPE_FLUID || SpamTypeClass(sim, t) == SPAM_TYPE_ATOM)) {
      PetscCall(PetscStrlcat(types, types[0] ? "," : "", sizeof(types)));
      PetscCall(PetscStrlcat(types, sim->rules.name[t], sizeof(types)));
    }
  PetscCall(PetscViewerASCIIPrintf(viewer, "thermostat %s on %s", ThermostatKinds[th->kind], types));
  if (th->kind == 2) PetscCall(PetscViewerASCIIPrintf(viewer, ", kT %g, tau %g", (double)th->kT, (double)th->tau));
  if (th->has_region) PetscCall(PetscViewerASCIIPrintf(viewer, ", %g <= y < %g", (double)th->region[0], (double)th->region[1]));
  if (th->until < PETSC_MAX_REAL) PetscCall(PetscViewerASCIIPrintf(viewer, ", until t = %g", (double)th->until));
  PetscCall(PetscViewerASCIIPrintf(viewer, "\n"));
  PetscFunctionReturn(0);
}

PetscErrorCode SpamTermCreate_Thermostat(SpamTerm term)
{
  Thermostat *th;

  PetscFunctionBegin;
  PetscCall(PetscNew(&th));
  th->kT                   = 1.0;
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
