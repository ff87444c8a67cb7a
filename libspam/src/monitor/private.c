/* Section 10's private densities and temperatures, and the subsystem pressures of a hybrid. Every
   -spam_private_every steps from -spam_average_after on (runs with atoms, or with -spam_private_bins):
     rho_i, kT_i  every particle's private density and kT, smoothed particles and atoms alike (pairs/passes.c:
                  rho_i = sum_j m_j w_ij, kT_i = sum_j m_j^2 w_ij |v_j - u_i|^2 / (d rho_i), u_i the smoothed
                  velocity at r_i; doc/equations.md)
     atom_private_kT  the atoms' mean kT_i, beside atom_kinetic_kT = sum_atoms m v^2 / (d N_atoms)
     fluid_private_kT the smoothed particles' mean kT_i (their velocities' spread, not the EOS temperature)
   and in a hybrid (atoms and smoothed particles)
     pressure_atoms  the atoms' virial pressure, P V = (1/d) (sum_atoms m v^2 + sum_atoms W_i), W_i half of the
                     virials r_ij . F_ij of atom i's md pairs, V = sum_atoms m_i / rho_i (their private volumes)
     pressure_fluid  the continuum's pressure, sum P_i V_i / sum V_i over the fluid particles, V_i = m_i / rho_i
   as time averages with statistical errors (the statistics module); with -spam_private_bins B, profiles of the
   private kT and density (all particles) and of the atoms' share across y, in the summary's private_profiles. */
#include <petsc/private/petscimpl.h>
#include <spam/impl/parallelimpl.h>
#include <spam/impl/termimpl.h>
#include <spam/impl/modelimpl.h>
#include <spam/impl/ioimpl.h>
#include <spam/impl/monitorimpl.h>
#include <spam/impl/lyapunovimpl.h>
#include <spam/impl/sceneimpl.h>

enum {
  PV_ATOM_KT = 0,
  PV_ATOM_KIN,
  PV_FLUID_KT,
  PV_P_ATOMS,
  PV_P_FLUID,
  PV_N
};
static const char *const PrivateFigures[PV_N] = {"atom_private_kT", "atom_kinetic_kT", "fluid_private_kT", "pressure_atoms", "pressure_fluid"};

typedef struct {
  SpamStats  s[PV_N];
  PetscInt   B, samples;
  PetscReal *pkT, *prho, *patom, *pcount; /* per bin, this rank's sums */
} Private;

static PetscErrorCode PrivateStats(SpamSim sim, SpamObservation *o, SpamStats *s)
{
  SpamMonitoring  *mon = SpamSimMonitoring(sim);
  SpamStatsOptions opt;
  PetscReal        dt;

  PetscFunctionBegin;
  if (*s) PetscFunctionReturn(0);
  PetscCall(SpamMonitorStatsOptions(sim, o->t, SPAM_STATS_START_FIXED, &opt, &dt));
  PetscCall(SpamStatsCreate(dt * mon->private_every, &opt, s));
  PetscFunctionReturn(0);
}

static PetscErrorCode PrivateObserve(SpamMonitor mon, SpamSim sim, SpamObservation *o)
{
  SpamParticles  *particles  = SpamSimParticles(sim);
  SpamModel      *model      = SpamSimModel(sim);
  SpamStage      *stage      = SpamSimStage(sim);
  SpamObservers  *observers  = SpamSimObservers(sim);
  SpamMonitoring *monitoring = SpamSimMonitoring(sim);
  Private        *pv         = (Private *)mon->ctx;
  PetscInt        dim = model->dim, bs = particles->nstate, dir = dim > 1 ? 1 : 0;
  PetscReal       loc[10] = {0}, glob[10];
  PetscBool       hybrid  = (PetscBool)(model->has_atoms && model->has_fluid);

  PetscFunctionBegin;
  if (o->t < monitoring->average_after || o->step % monitoring->private_every) PetscFunctionReturn(0);
  PetscCall(SpamPipelineObservePrivate(sim, o->u));
  if (hybrid) {
    PetscCall(SpamPipelineObserveVirialShares(sim, o->u));
    PetscCall(SpamPipelineObserveDensity(sim, o->u));
  }
  for (PetscInt p = 0; p < particles->nown; p++) {
    const PetscReal *up  = &o->u[p * bs];
    PetscInt         cls = SpamModelTypeClass(model, stage->ptype[p]);
    PetscReal        m = model->type_mass[stage->ptype[p]], mv2 = 0.0;
    for (PetscInt d = 0; d < dim; d++) mv2 += m * up[SPAM_V(dim) + d] * up[SPAM_V(dim) + d];
    if (cls == SPAM_TYPE_ATOM) {
      if (!PetscIsInfOrNanReal(observers->pkT[p])) { /* particles alone within h have no private kT */
        loc[0] += observers->pkT[p];
        loc[9] += 1.0;
      }
      loc[1] += 1.0;
      loc[2] += mv2;
      if (hybrid) {
        loc[5] += mv2 + observers->pvir[p];
        loc[6] += m / observers->prho[p];
      }
    } else if (cls == SPAM_TYPE_FLUID) {
      if (!PetscIsInfOrNanReal(observers->pkT[p])) {
        loc[3] += observers->pkT[p];
        loc[4] += 1.0;
      }
      if (hybrid) {
        PetscReal Prho2, P, T, V = m / observers->rho[p];
        (void)model->eos->state(model->eos, observers->rho[p], up[SPAM_E(dim)], &Prho2, &P, &T);
        loc[7] += P * V;
        loc[8] += V;
      }
    }
    if (pv->B > 0) {
      PetscReal y = up[SPAM_X(dim) + dir], L = particles->L[dir];
      PetscInt  b;
      if (particles->periodic[dir]) y -= PetscFloorReal((y - particles->box_lo[dir]) / L) * L;
      b = (PetscInt)PetscFloorReal((y - particles->box_lo[dir]) / L * pv->B);
      if (b < 0 || b >= pv->B || PetscIsInfOrNanReal(observers->pkT[p])) continue;
      pv->pkT[b] += observers->pkT[p];
      pv->prho[b] += observers->prho[p];
      pv->patom[b] += cls == SPAM_TYPE_ATOM ? 1.0 : 0.0;
      pv->pcount[b] += 1.0;
    }
  }
  PetscCall(MPIU_Allreduce(loc, glob, 10, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim)));
  pv->samples++;
  if (glob[1] > 0) {
    PetscCall(PrivateStats(sim, o, &pv->s[PV_ATOM_KIN]));
    PetscCall(SpamStatsPush(pv->s[PV_ATOM_KIN], glob[2] / (dim * glob[1])));
  }
  if (glob[9] > 0) {
    PetscCall(PrivateStats(sim, o, &pv->s[PV_ATOM_KT]));
    PetscCall(SpamStatsPush(pv->s[PV_ATOM_KT], glob[0] / glob[9]));
  }
  if (glob[4] > 0) {
    PetscCall(PrivateStats(sim, o, &pv->s[PV_FLUID_KT]));
    PetscCall(SpamStatsPush(pv->s[PV_FLUID_KT], glob[3] / glob[4]));
  }
  if (hybrid && glob[6] > 0 && glob[8] > 0) {
    PetscCall(PrivateStats(sim, o, &pv->s[PV_P_ATOMS]));
    PetscCall(PrivateStats(sim, o, &pv->s[PV_P_FLUID]));
    PetscCall(SpamStatsPush(pv->s[PV_P_ATOMS], glob[5] / (dim * glob[6])));
    PetscCall(SpamStatsPush(pv->s[PV_P_FLUID], glob[7] / glob[8]));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode PrivateFinish(SpamMonitor mon, SpamSim sim)
{
  Private  *pv          = (Private *)mon->ctx;
  PetscReal means[PV_N] = {0};

  PetscFunctionBegin;
  for (PetscInt q = 0; q < PV_N; q++) {
    SpamStatsResult r;
    PetscInt64      count;
    char            fig[SPAM_NAME_LEN];
    if (!pv->s[q]) continue;
    PetscCall(SpamStatsGetCount(pv->s[q], &count));
    if (count < 3) continue;
    PetscCall(SpamStatsCompute(pv->s[q], &r));
    if (!r.n) continue;
    PetscCall(SpamSimSetFigure(sim, PrivateFigures[q], r.mean));
    PetscCall(PetscSNPrintf(fig, sizeof(fig), "%s_err", PrivateFigures[q]));
    PetscCall(SpamSimSetFigure(sim, fig, r.err));
    means[q] = r.mean;
  }
  /* the comparisons the section asks for, side by side: private against kinetic kT, atoms' against fluid pressure */
  if (means[PV_ATOM_KT] > 0.0 && means[PV_ATOM_KIN] > 0.0) PetscCall(SpamSimSetFigure(sim, "atom_private_over_kinetic_kT", means[PV_ATOM_KT] / means[PV_ATOM_KIN]));
  if (means[PV_P_ATOMS] != 0.0 && means[PV_P_FLUID] != 0.0) PetscCall(SpamSimSetFigure(sim, "pressure_atoms_over_fluid", means[PV_P_ATOMS] / means[PV_P_FLUID]));
  PetscFunctionReturn(0);
}

/* The profiles (collective: every rank calls it, rank 0 writes). */
static PetscErrorCode PrivateJSON(SpamMonitor mon, SpamSim sim, FILE *fp)
{
  SpamParticles *particles = SpamSimParticles(sim);
  SpamModel     *model     = SpamSimModel(sim);
  Private       *pv        = (Private *)mon->ctx;
  PetscInt       B = pv->B, dir = model->dim > 1 ? 1 : 0;
  PetscReal     *g;
  const char    *names[3] = {"kT", "rho", "atom_fraction"};

  PetscFunctionBegin;
  if (!B || !pv->samples) PetscFunctionReturn(0);
  PetscCall(PetscMalloc1(4 * B, &g));
  PetscCall(MPIU_Allreduce(pv->pkT, g, 4 * B, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)sim))); /* the four arrays are one block */
  if (fp) {
    fprintf(fp, ",\n  \"private_profiles\": {\n    \"samples\": %d,\n    \"direction\": %d,\n    \"y\": [", (int)pv->samples, (int)dir);
    for (PetscInt b = 0; b < B; b++) fprintf(fp, "%s%.10g", b ? ", " : "", (double)(particles->box_lo[dir] + (b + 0.5) * particles->L[dir] / B));
    fprintf(fp, "]");
    for (PetscInt q = 0; q < 3; q++) {
      fprintf(fp, ",\n    \"%s\": [", names[q]);
      for (PetscInt b = 0; b < B; b++) {
        fprintf(fp, "%s", b ? ", " : "");
        if (g[3 * B + b] > 0) fprintf(fp, "%.10g", (double)(g[q * B + b] / g[3 * B + b]));
        else fprintf(fp, "null");
      }
      fprintf(fp, "]");
    }
    fprintf(fp, "\n  }");
  }
  PetscCall(PetscFree(g));
  PetscFunctionReturn(0);
}

static PetscErrorCode PrivateDestroy(SpamMonitor mon)
{
  Private *pv = (Private *)mon->ctx;

  PetscFunctionBegin;
  for (PetscInt q = 0; q < PV_N; q++) PetscCall(SpamStatsDestroy(&pv->s[q]));
  PetscCall(PetscFree(pv->pkT));
  PetscCall(PetscFree(mon->ctx));
  PetscFunctionReturn(0);
}

/* Checkpoints: samples, B, this rank's 4 B profile sums, then each statistics object with its length first. */
static PetscErrorCode PrivateSave(SpamMonitor mon, SpamSim sim, PetscInt *n, PetscReal **buf)
{
  Private   *pv       = (Private *)mon->ctx;
  PetscInt   ns[PV_N] = {0}, k = 0, tot = 2 + 4 * pv->B + PV_N;
  PetscReal *sb[PV_N] = {NULL}, *b;

  PetscFunctionBegin;
  (void)sim;
  for (PetscInt q = 0; q < PV_N; q++) {
    if (pv->s[q]) PetscCall(SpamStatsSave(pv->s[q], &ns[q], &sb[q]));
    tot += ns[q];
  }
  PetscCall(PetscMalloc1(tot, &b));
  b[k++] = (PetscReal)pv->samples;
  b[k++] = (PetscReal)pv->B;
  if (pv->B) PetscCall(PetscArraycpy(b + k, pv->pkT, 4 * pv->B));
  k += 4 * pv->B;
  for (PetscInt q = 0; q < PV_N; q++) {
    b[k++] = (PetscReal)ns[q];
    if (ns[q]) PetscCall(PetscArraycpy(b + k, sb[q], ns[q]));
    k += ns[q];
    PetscCall(PetscFree(sb[q]));
  }
  *n   = k;
  *buf = b;
  PetscFunctionReturn(0);
}

static PetscErrorCode PrivateLoad(SpamMonitor mon, SpamSim sim, PetscInt n, const PetscReal b[])
{
  Private *pv = (Private *)mon->ctx;
  PetscInt k  = 2;

  PetscFunctionBegin;
  (void)sim;
  PetscCheck(n >= 2 + PV_N && (PetscInt)b[1] == pv->B && n >= 2 + 4 * pv->B + PV_N, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The private-temperature monitor's record in the checkpoint does not fit this run's %" PetscInt_FMT " bins (-spam_private_bins)", pv->B);
  pv->samples = (PetscInt)b[0];
  if (pv->B) PetscCall(PetscArraycpy(pv->pkT, b + k, 4 * pv->B));
  k += 4 * pv->B;
  for (PetscInt q = 0; q < PV_N; q++) {
    PetscInt len;
    PetscCheck(k < n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The private-temperature monitor's record in the checkpoint is damaged");
    len = (PetscInt)b[k++];
    PetscCheck(len >= 0 && k + len <= n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "The private-temperature monitor's record in the checkpoint is damaged");
    PetscCall(SpamStatsDestroy(&pv->s[q]));
    if (len) PetscCall(SpamStatsLoad(len, b + k, &pv->s[q]));
    k += len;
  }
  PetscFunctionReturn(0);
}

/* In runs with atoms, or with -spam_private_bins. */
PetscErrorCode SpamMonitorAddPrivate(SpamSim sim)
{
  SpamModel      *model = SpamSimModel(sim);
  SpamMonitoring *mon   = SpamSimMonitoring(sim);
  Private        *pv;
  SpamMonitorOps  ops = {PrivateObserve, PrivateFinish, PrivateJSON, PrivateDestroy, PrivateSave, PrivateLoad};

  PetscFunctionBegin;
  if (!model->has_atoms && mon->private_bins <= 0) PetscFunctionReturn(0);
  PetscCall(PetscNew(&pv));
  pv->B = PetscMax(mon->private_bins, 0);
  if (pv->B) {
    PetscCall(PetscCalloc1(4 * pv->B, &pv->pkT)); /* one block: kT, rho, atoms, count */
    pv->prho   = pv->pkT + pv->B;
    pv->patom  = pv->pkT + 2 * pv->B;
    pv->pcount = pv->pkT + 3 * pv->B;
  }
  PetscCall(SpamSimMonitorAdd(sim, "private", &ops, pv));
  PetscFunctionReturn(0);
}
