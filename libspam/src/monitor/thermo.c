/* The MD and hybrid monitor: at every observation of a run with atoms, their kinetic energy and temperature,
   and (all particles atoms) the virial pressure and the energy per particle as time averages with errors
   (the statistics module), in the seed's reduced units (section 8):
     pv_over_n_eps = P V / (N eps),  P V = N kT + (1/d) sum_pairs r_ij . F_ij,  N kT = sum m v^2 / d
     e_over_n_eps  = (K + Phi) / (N eps), the kinetic plus the potential energy per particle
     kT_atoms      = sum m v^2 / (d N)
   with a thermostat, the extended energy E + R (R the reservoir, the heat the friction took) and its drift
   (thermostat_conserved_drift_rel); in a hybrid run, the atoms' kinetic energy against the continuum's internal
   energy and its decay rate (atom_kinetic_decay_rate, from a least-squares fit of ln K_atoms against t). */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

typedef struct {
  SpamStats  pv, en, kT;
  PetscInt   n, cap, slot_res;
  PetscReal *t, *katom, *internal, *conserved;
  PetscReal  natoms;
} Thermo;

/* One element of a JSON list: null for what JSON cannot hold (an unstable run's inf or NaN). */
static void JSONItem(FILE *fp, PetscInt k, PetscReal v, int digits)
{
  if (k) fprintf(fp, ", ");
  if (PetscIsInfOrNanReal(v)) fprintf(fp, "null");
  else fprintf(fp, "%.*g", digits, (double)v);
}

static PetscErrorCode ThermoObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  SpamStage     *stage     = SpamSimStage(sim);
  Thermo        *th        = (Thermo *)mon->ctx;
  PetscInt       dim = model->dim, bs = particles->nstate;
  PetscReal      loc[2] = {0.0, 0.0}, glob[2], K, eps = model->potential && model->potential->eps > 0.0 ? model->potential->eps : 1.0, res = 0.0;

  PetscFunctionBegin;
  for (PetscInt p = 0; p < particles->nown; p++) {
    const PetscReal *up = &o->u[p * bs];
    if (SpamModelTypeClass(model, stage->ptype[p]) != SPAM_TYPE_ATOM) continue;
    for (PetscInt d = 0; d < dim; d++) loc[0] += 0.5 * model->type_mass[stage->ptype[p]] * up[SPAM_V(dim) + d] * up[SPAM_V(dim) + d];
    loc[1] += 1.0;
  }
  PetscCall(MPIU_Allreduce(loc, glob, 2, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  K          = glob[0];
  th->natoms = glob[1];
  if (th->slot_res >= 0) {
    PetscReal g[SPAM_MAX_GLOBAL];
    PetscCall(SpamGlobalSlotsShare(sim, o->u, g));
    res = g[th->slot_res];
  }
  if (th->n == th->cap) {
    th->cap = PetscMax(2 * th->cap, 256);
    PetscCall(PetscRealloc(sizeof(PetscReal) * th->cap, &th->t));
    PetscCall(PetscRealloc(sizeof(PetscReal) * th->cap, &th->katom));
    PetscCall(PetscRealloc(sizeof(PetscReal) * th->cap, &th->internal));
    PetscCall(PetscRealloc(sizeof(PetscReal) * th->cap, &th->conserved));
  }
  th->t[th->n]         = o->t;
  th->katom[th->n]     = K;
  th->internal[th->n]  = o->en.internal;
  th->conserved[th->n] = o->en.total; /* the thermostat's reservoir R is among the terms' energies */
  th->n++;
  if (th->natoms > 0 && !model->has_fluid) {
    PetscReal vir, N = th->natoms;
    if (!th->pv) {
      SpamStatsOptions opt;
      PetscReal        dt;
      /* the equilibration ends at -spam_average_after (the thermostat's -spam_thermostat_until) */
      PetscCall(SpamMonitorStatsOptions(sim, o->t, SPAM_STATS_START_FIXED, &opt, &dt));
      PetscCall(SpamStatsCreate(dt, &opt, &th->pv));
      PetscCall(SpamStatsCreate(dt, &opt, &th->en));
      PetscCall(SpamStatsCreate(dt, &opt, &th->kT));
    }
    PetscCall(SpamPipelineObserveVirial(sim, o->u, &vir));
    PetscCall(SpamStatsPush(th->pv, (2.0 * K + vir) / (dim * N * eps)));
    PetscCall(SpamStatsPush(th->en, (K + o->en.potential - res) / (N * eps)));
    PetscCall(SpamStatsPush(th->kT, 2.0 * K / (dim * N)));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode StatsFigures(SpamSim sim, SpamStats s, const char name[])
{
  SpamStatsResult r;
  PetscInt64      count;
  char            fig[SPAM_NAME_LEN];

  PetscFunctionBegin;
  if (!s) PetscFunctionReturn(0);
  PetscCall(SpamStatsGetCount(s, &count));
  if (count < 3) PetscFunctionReturn(0);
  PetscCall(SpamStatsCompute(s, &r));
  if (!r.n) PetscFunctionReturn(0);
  PetscCall(SpamSimSetFigure(sim, name, r.mean));
  PetscCall(PetscSNPrintf(fig, sizeof(fig), "%s_err", name));
  PetscCall(SpamSimSetFigure(sim, fig, r.err));
  PetscCall(PetscSNPrintf(fig, sizeof(fig), "%s_tau", name));
  PetscCall(SpamSimSetFigure(sim, fig, r.tau));
  PetscFunctionReturn(0);
}

static PetscErrorCode ThermoFinish(SpamMonitor mon, SpamSim sim)
{
  SpamModel      *model      = SpamSimModel(sim);
  SpamMonitoring *monitoring = SpamSimMonitoring(sim);
  Thermo         *th         = (Thermo *)mon->ctx;
  PetscInt        n          = th->n;

  PetscFunctionBegin;
  if (!n) PetscFunctionReturn(0);
  if (th->t[n - 1] > monitoring->average_after) { /* the averages start there: a run that ends before has none */
    PetscCall(StatsFigures(sim, th->pv, "pv_over_n_eps"));
    PetscCall(StatsFigures(sim, th->en, "e_over_n_eps"));
    PetscCall(StatsFigures(sim, th->kT, "atom_kT"));
  }
  if (th->natoms > 0) {
    PetscReal drift = 0.0, st = 0.0, sy = 0.0, stt = 0.0, sty = 0.0, m = 0.0;
    for (PetscInt k = 0; k < n; k++) drift = PetscMax(drift, PetscAbsReal(th->katom[k] - th->katom[0]));
    PetscCall(SpamSimSetFigure(sim, "atom_kinetic_initial", th->katom[0]));
    PetscCall(SpamSimSetFigure(sim, "atom_kinetic_final", th->katom[n - 1]));
    PetscCall(SpamSimSetFigure(sim, "atom_kinetic_drift_rel", th->katom[0] > 0.0 ? drift / th->katom[0] : drift));
    if (model->has_fluid && n > 2) { /* ln K_atoms = a - rate t */
      for (PetscInt k = 0; k < n; k++)
        if (th->katom[k] > 0.0) {
          PetscReal y = PetscLogReal(th->katom[k]);
          st += th->t[k];
          sy += y;
          stt += th->t[k] * th->t[k];
          sty += th->t[k] * y;
          m += 1.0;
        }
      if (m > 2 && m * stt - st * st > 0.0) PetscCall(SpamSimSetFigure(sim, "atom_kinetic_decay_rate", -(m * sty - st * sy) / (m * stt - st * st)));
    }
  }
  if (th->slot_res >= 0) {
    PetscReal c0 = th->conserved[0], drift = 0.0;
    for (PetscInt k = 0; k < n; k++) drift = PetscMax(drift, PetscAbsReal(th->conserved[k] - c0));
    PetscCall(SpamSimSetFigure(sim, "thermostat_conserved_drift_rel", c0 != 0.0 ? drift / PetscAbsReal(c0) : drift));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode ThermoJSON(SpamMonitor mon, SpamSim sim, FILE *fp)
{
  Thermo          *th       = (Thermo *)mon->ctx;
  PetscInt         every    = th->n > 2000 ? (th->n + 1999) / 2000 : 1;
  const char      *names[4] = {"t", "atom_kinetic", "internal", "conserved"};
  const PetscReal *cols[4]  = {th->t, th->katom, th->internal, th->conserved};

  PetscFunctionBegin;
  (void)sim;
  if (!fp || !th->n || th->natoms <= 0) PetscFunctionReturn(0);
  fprintf(fp, ",\n  \"atom_series\": {");
  for (PetscInt c = 0; c < 4; c++) {
    fprintf(fp, "%s\n    \"%s\": [", c ? "," : "", names[c]);
    for (PetscInt k = 0; k < th->n; k += every) JSONItem(fp, k, cols[c][k], 17);
    fprintf(fp, "]");
  }
  fprintf(fp, "\n  }");
  PetscFunctionReturn(0);
}

static PetscErrorCode ThermoDestroy(SpamMonitor mon)
{
  Thermo *th = (Thermo *)mon->ctx;

  PetscFunctionBegin;
  PetscCall(SpamStatsDestroy(&th->pv));
  PetscCall(SpamStatsDestroy(&th->en));
  PetscCall(SpamStatsDestroy(&th->kT));
  PetscCall(PetscFree(th->t));
  PetscCall(PetscFree(th->katom));
  PetscCall(PetscFree(th->internal));
  PetscCall(PetscFree(th->conserved));
  PetscCall(PetscFree(mon->ctx));
  PetscFunctionReturn(0);
}

/* Checkpoints: the series (t, K_atoms, internal, conserved), natoms, then each statistics object with its length
   first (0: none yet). */
static PetscErrorCode ThermoSave(SpamMonitor mon, SpamSim sim, PetscInt *n, PetscReal **buf)
{
  Thermo    *th    = (Thermo *)mon->ctx;
  SpamStats  st[3] = {th->pv, th->en, th->kT};
  PetscInt   ns[3] = {0, 0, 0}, N = th->n, k = 0;
  PetscReal *sb[3] = {NULL, NULL, NULL}, *b;

  PetscFunctionBegin;
  (void)sim;
  for (PetscInt q = 0; q < 3; q++)
    if (st[q]) PetscCall(SpamStatsSave(st[q], &ns[q], &sb[q]));
  PetscCall(PetscMalloc1(5 + 4 * N + ns[0] + ns[1] + ns[2], &b));
  b[k++] = (PetscReal)N;
  b[k++] = th->natoms;
  PetscCall(PetscArraycpy(b + k, th->t, N));
  PetscCall(PetscArraycpy(b + k + N, th->katom, N));
  PetscCall(PetscArraycpy(b + k + 2 * N, th->internal, N));
  PetscCall(PetscArraycpy(b + k + 3 * N, th->conserved, N));
  k += 4 * N;
  for (PetscInt q = 0; q < 3; q++) {
    b[k++] = (PetscReal)ns[q];
    if (ns[q]) PetscCall(PetscArraycpy(b + k, sb[q], ns[q]));
    k += ns[q];
    PetscCall(PetscFree(sb[q]));
  }
  *n   = k;
  *buf = b;
  PetscFunctionReturn(0);
}

static PetscErrorCode ThermoLoad(SpamMonitor mon, SpamSim sim, PetscInt n, const PetscReal b[])
{
  Thermo    *th    = (Thermo *)mon->ctx;
  SpamStats *st[3] = {&th->pv, &th->en, &th->kT};
  PetscInt   N, k = 2;

  PetscFunctionBegin;
  (void)sim;
  PetscCheck(n >= 5 && (N = (PetscInt)b[0]) >= 0 && n >= 5 + 4 * N, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The MD monitor's record in the checkpoint is damaged");
  th->natoms = b[1];
  th->n = th->cap = N;
  PetscCall(PetscMalloc1(N + 1, &th->t));
  PetscCall(PetscMalloc1(N + 1, &th->katom));
  PetscCall(PetscMalloc1(N + 1, &th->internal));
  PetscCall(PetscMalloc1(N + 1, &th->conserved));
  PetscCall(PetscArraycpy(th->t, b + k, N));
  PetscCall(PetscArraycpy(th->katom, b + k + N, N));
  PetscCall(PetscArraycpy(th->internal, b + k + 2 * N, N));
  PetscCall(PetscArraycpy(th->conserved, b + k + 3 * N, N));
  k += 4 * N;
  for (PetscInt q = 0; q < 3; q++) {
    PetscInt len;
    PetscCheck(k < n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The MD monitor's record in the checkpoint is damaged");
    len = (PetscInt)b[k++];
    PetscCheck(len >= 0 && k + len <= n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The MD monitor's record in the checkpoint is damaged");
    PetscCall(SpamStatsDestroy(st[q]));
    if (len) PetscCall(SpamStatsLoad(len, b + k, st[q]));
    k += len;
  }
  PetscFunctionReturn(0);
}

/* After the energy monitor (it reads the observation's energies); only in runs with atoms or a thermostat. */
PetscErrorCode SpamMonitorAddThermo(SpamSim sim)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  Thermo        *th;
  SpamMonitorOps ops = {ThermoObserve, ThermoFinish, ThermoJSON, ThermoDestroy, ThermoSave, ThermoLoad};
  PetscInt       res = -1;

  PetscFunctionBegin;
  for (PetscInt k = 0; k < particles->nglobal_slots; k++) {
    PetscBool same;
    PetscCall(PetscStrcmp(particles->global_names[k], "thermostat_reservoir", &same));
    if (same) res = k;
  }
  if (!model->has_atoms && res < 0) PetscFunctionReturn(0);
  PetscCall(PetscNew(&th));
  th->slot_res = res;
  PetscCall(SpamSimMonitorAdd(sim, "thermo", &ops, th));
  PetscFunctionReturn(0);
}
