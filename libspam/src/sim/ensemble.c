/* An ensemble: -spam_ensemble K independent starts of one scene, with seeds -spam_seed, +1, ..., +K-1 (the seed
   draws the initial velocities and a scene's jitter), run by groups of ranks at once, and the between-start
   statistics of the scene's headline figures. A within-run error bar claims what a second start would give; the
   ensemble tests that claim: <f>_ensemble_err comes from the scatter between starts, <f>_within_err is what the
   members' own errors predict for the same mean, and <f>_ensemble_chi2 (about 1 when they agree) compares them.
   The simulation that reads -spam_ensemble holds no particles: its members are simulations of their own, each on
   its group's communicator and reading the same options database; it carries their figures, summary and cost. */
#include <spam/impl/simimpl.h>
#include <math.h>

#define SPAM_ENSEMBLE_MAX_FIGURES 8

/* -[prefix]name set to value, or cleared when value is NULL */
static PetscErrorCode EnsembleSetOption(PetscOptions options, const char prefix[], const char name[], const char value[])
{
  char key[PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(key, sizeof(key), "-%s%s", prefix ? prefix : "", name));
  if (value) PetscCall(PetscOptionsSetValue(options, key, value));
  else PetscCall(PetscOptionsClearValue(options, key));
  PetscFunctionReturn(0);
}

/* a copy of -[prefix]name's value (NULL when it is not set), to put back after the members */
static PetscErrorCode EnsembleSaveOption(PetscOptions options, const char prefix[], const char name[], PetscBool *set, char **value)
{
  const char *v;
  char        key[PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(key, sizeof(key), "-%s", name));
  PetscCall(PetscOptionsFindPair(options, prefix, key, &v, set));
  *value = NULL;
  if (*set && v) PetscCall(PetscStrallocpy(v, value));
  PetscFunctionReturn(0);
}

/* FILE.EXT -> FILE-mK.EXT: a member's own file */
static PetscErrorCode EnsembleMemberFile(const char base[], PetscInt member, char out[], size_t len)
{
  const char *dot, *slash;
  char        stem[PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  dot   = strrchr(base, '.');
  slash = strrchr(base, '/');
  if (!dot || (slash && dot < slash)) dot = base + strlen(base);
  PetscCall(PetscStrncpy(stem, base, PetscMin((size_t)(dot - base) + 1, sizeof(stem))));
  PetscCall(PetscSNPrintf(out, len, "%s-m%" PetscInt_FMT "%s", stem, member, dot));
  PetscFunctionReturn(0);
}

static PetscBool EndsWith(const char s[], const char tail[])
{
  size_t n = strlen(s), m = strlen(tail);
  return (PetscBool)(n >= m && !strcmp(s + n - m, tail));
}

/* The mean, the between-start error of the mean, the spread, the error the members' own errors predict for the
   mean (NaN unless every member has one) and the reduced chi-squared of the members about the mean. */
static void EnsembleMoments(PetscInt n, const PetscReal x[], const PetscReal e[], PetscBool have_err, PetscReal *mean, PetscReal *err, PetscReal *spread, PetscReal *within, PetscReal *chi2)
{
  PetscReal s = 0.0, ss = 0.0, se = 0.0, c = 0.0;

  for (PetscInt i = 0; i < n; i++) s += x[i];
  *mean = s / n;
  for (PetscInt i = 0; i < n; i++) {
    ss += PetscSqr(x[i] - *mean);
    if (have_err) {
      se += PetscSqr(e[i]);
      c += e[i] > 0.0 ? PetscSqr((x[i] - *mean) / e[i]) : (PetscReal)NAN;
    }
  }
  *spread = n > 1 ? PetscSqrtReal(ss / (n - 1)) : (PetscReal)NAN;
  *err    = *spread / PetscSqrtReal((PetscReal)n);
  *within = have_err ? PetscSqrtReal(se) / n : (PetscReal)NAN;
  *chi2   = have_err && n > 1 ? c / (n - 1) : (PetscReal)NAN;
}

/* Runs the members and sets the ensemble's figures on sim. */
PetscErrorCode SpamSimSolveEnsemble(SpamSim sim)
{
  MPI_Comm       comm = PetscObjectComm((PetscObject)sim);
  PetscOptions   options;
  const char    *prefix;
  PetscSubcomm   groups;
  PetscMPIInt    subrank;
  PetscInt       K = sim->ensemble, G = sim->ensemble_groups, nbase = 0, *seeds;
  char          *base[SPAM_ENSEMBLE_MAX_FIGURES], *saved[4], name[SPAM_NAME_LEN + 32];
  const char    *keep[4] = {"spam_seed", "spam_summary", "spam_output", "spam_output_xyz"};
  PetscBool      was_set[4];
  PetscReal     *val, *err, *have, *member;
  PetscLogDouble wall0, wall1;

  PetscFunctionBegin;
  PetscCall(PetscTime(&wall0));
  PetscCall(PetscObjectGetOptions((PetscObject)sim, &options));
  PetscCall(PetscObjectGetOptionsPrefix((PetscObject)sim, &prefix));
  /* the headline figures themselves, not their errors and times: each member's error enters beside its value */
  for (PetscInt q = 0; q < sim->nheadline && nbase < SPAM_ENSEMBLE_MAX_FIGURES; q++)
    if (!EndsWith(sim->headline[q], "_err") && !EndsWith(sim->headline[q], "_tau")) base[nbase++] = sim->headline[q];
  PetscCheck(nbase > 0, comm, PETSC_ERR_ARG_WRONG, "-spam_ensemble needs the figures to compare: name them with -spam_headline");
  /* per member and base figure: value, error, present (1/0); per member: particles, steps, time, wall, RHS, pairs, unstable */
  PetscCall(PetscCalloc5(K * nbase, &val, K * nbase, &err, K * nbase, &have, 7 * K, &member, K, &seeds));

  for (PetscInt k = 0; k < 4; k++) PetscCall(EnsembleSaveOption(options, prefix, keep[k], &was_set[k], &saved[k]));
  PetscCall(PetscSubcommCreate(comm, &groups));
  PetscCall(PetscSubcommSetNumber(groups, G));
  PetscCall(PetscSubcommSetType(groups, PETSC_SUBCOMM_CONTIGUOUS));
  PetscCallMPI(MPI_Comm_rank(PetscSubcommChild(groups), &subrank));
  for (PetscInt m = 0; m < K; m++) seeds[m] = sim->scene.seed + m;
  for (PetscInt m = groups->color; m < K; m += G) {
    SpamSim    mem;
    char       value[PETSC_MAX_PATH_LEN];
    PetscReal  wall;
    PetscInt64 rhs, pairs;
    PetscBool  found;
    PetscCall(PetscSNPrintf(value, sizeof(value), "%" PetscInt_FMT, seeds[m]));
    PetscCall(EnsembleSetOption(options, prefix, "spam_seed", value));
    for (PetscInt k = 1; k < 4; k++) { /* a member's files, or none: members must not overwrite each other */
      if (sim->ensemble_files && saved[k]) PetscCall(EnsembleMemberFile(saved[k], m, value, sizeof(value)));
      PetscCall(EnsembleSetOption(options, prefix, keep[k], sim->ensemble_files && saved[k] ? value : NULL));
    }
    PetscCall(SpamSimCreate(PetscSubcommChild(groups), &mem));
    mem->ensemble_member = PETSC_TRUE;
    PetscCall(PetscObjectSetOptions((PetscObject)mem, options));
    if (prefix) PetscCall(SpamSimSetOptionsPrefix(mem, prefix));
    PetscCall(SpamSimSetFromOptions(mem));
    PetscCall(SpamSimSetUp(mem));
    PetscCall(SpamSimSolve(mem));
    PetscCall(SpamSimGetCost(mem, &wall, &rhs, &pairs));
    if (subrank == 0) { /* the others add zeros to the sums below */
      for (PetscInt b = 0; b < nbase; b++) {
        PetscBool found_err;
        PetscCall(SpamSimGetFigure(mem, base[b], &val[m * nbase + b], &found));
        PetscCall(PetscSNPrintf(name, sizeof(name), "%s_err", base[b]));
        PetscCall(SpamSimGetFigure(mem, name, &err[m * nbase + b], &found_err));
        have[m * nbase + b] = found ? (found_err ? 2.0 : 1.0) : 0.0;
        if (!found) val[m * nbase + b] = 0.0;
        if (!found_err) err[m * nbase + b] = 0.0;
      }
      member[7 * m + 0] = (PetscReal)mem->particles.nglobal;
      PetscCall(SpamSimGetFigure(mem, "steps", &member[7 * m + 1], &found));
      PetscCall(SpamSimGetFigure(mem, "time", &member[7 * m + 2], &found));
      member[7 * m + 3] = wall;
      member[7 * m + 4] = (PetscReal)rhs;
      member[7 * m + 5] = (PetscReal)pairs;
      member[7 * m + 6] = mem->mon.unstable ? 1.0 : 0.0;
    }
    PetscCall(SpamSimDestroy(&mem));
  }
  for (PetscInt k = 0; k < 4; k++) { /* the database as it was */
    if (was_set[k] && !saved[k]) {
      char key[PETSC_MAX_PATH_LEN];
      PetscCall(PetscSNPrintf(key, sizeof(key), "-%s%s", prefix ? prefix : "", keep[k]));
      PetscCall(PetscOptionsSetValue(options, key, NULL));
    } else PetscCall(EnsembleSetOption(options, prefix, keep[k], saved[k]));
    if (was_set[k]) { /* setting a value marks it unused: the ensemble did read it */
      const char *v;
      PetscBool   flg;
      char        key[PETSC_MAX_PATH_LEN];
      PetscCall(PetscSNPrintf(key, sizeof(key), "-%s", keep[k]));
      PetscCall(PetscOptionsFindPair(options, prefix, key, &v, &flg));
    }
    PetscCall(PetscFree(saved[k]));
  }
  PetscCall(PetscSubcommDestroy(&groups));
  /* the members have read what they read: a misspelled option is as much an error here as in one run */
  if (sim->check_unused) PetscCall(SpamOptionsCheckUnused(comm, options, sim->nstrict, (const char *const *)sim->strict, sim->check_unused_print));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, val, (PetscMPIInt)(K * nbase), MPIU_REAL, MPIU_SUM, comm));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, err, (PetscMPIInt)(K * nbase), MPIU_REAL, MPIU_SUM, comm));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, have, (PetscMPIInt)(K * nbase), MPIU_REAL, MPIU_SUM, comm));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, member, (PetscMPIInt)(7 * K), MPIU_REAL, MPIU_SUM, comm));

  /* the figures: per base figure its statistics and the members' values; then the ensemble's own */
  {
    PetscReal *x, *e, unstable = 0.0, wall_sum = 0.0, rhs_sum = 0.0, pairs_sum = 0.0;
    PetscInt   nhead = 0;
    char      *head[16];
    PetscCall(PetscMalloc2(K, &x, K, &e));
    for (PetscInt b = 0; b < nbase; b++) {
      PetscBool all = PETSC_TRUE, all_err = PETSC_TRUE;
      PetscReal mean, merr, spread, within, chi2;
      for (PetscInt m = 0; m < K; m++) {
        x[m] = val[m * nbase + b];
        e[m] = err[m * nbase + b];
        if (have[m * nbase + b] < 1.0) all = PETSC_FALSE;
        if (have[m * nbase + b] < 2.0) all_err = PETSC_FALSE;
      }
      if (!all) continue; /* a member that stopped early may lack a figure: no statistics of it */
      EnsembleMoments(K, x, e, all_err, &mean, &merr, &spread, &within, &chi2);
      PetscCall(PetscSNPrintf(name, sizeof(name), "%s_ensemble_mean", base[b]));
      PetscCall(SpamSimSetFigure(sim, name, mean));
      if (nhead < 16) PetscCall(PetscStrallocpy(name, &head[nhead++]));
      PetscCall(PetscSNPrintf(name, sizeof(name), "%s_ensemble_err", base[b]));
      PetscCall(SpamSimSetFigure(sim, name, merr));
      if (nhead < 16) PetscCall(PetscStrallocpy(name, &head[nhead++]));
      if (all_err) {
        PetscCall(PetscSNPrintf(name, sizeof(name), "%s_within_err", base[b]));
        PetscCall(SpamSimSetFigure(sim, name, within));
        if (nhead < 16) PetscCall(PetscStrallocpy(name, &head[nhead++]));
        PetscCall(PetscSNPrintf(name, sizeof(name), "%s_ensemble_chi2", base[b]));
        PetscCall(SpamSimSetFigure(sim, name, chi2));
        PetscCall(PetscSNPrintf(name, sizeof(name), "%s_err_members", base[b]));
        PetscCall(SpamSimSetFigureList(sim, name, K, e));
      }
      PetscCall(PetscSNPrintf(name, sizeof(name), "%s_ensemble_spread", base[b]));
      PetscCall(SpamSimSetFigure(sim, name, spread));
      PetscCall(PetscSNPrintf(name, sizeof(name), "%s_members", base[b]));
      PetscCall(SpamSimSetFigureList(sim, name, K, x));
    }
    for (PetscInt m = 0; m < K; m++) {
      x[m] = (PetscReal)seeds[m];
      unstable += member[7 * m + 6];
      wall_sum += member[7 * m + 3];
      rhs_sum += member[7 * m + 4];
      pairs_sum += member[7 * m + 5];
    }
    PetscCall(SpamSimSetFigure(sim, "ensemble_members", (PetscReal)K));
    PetscCall(SpamSimSetFigure(sim, "ensemble_groups", (PetscReal)G));
    PetscCall(SpamSimSetFigureList(sim, "ensemble_seeds", K, x));
    PetscCall(SpamSimSetFigure(sim, "ensemble_unstable_members", unstable));
    PetscCall(SpamSimSetFigure(sim, "steps", member[1]));
    PetscCall(SpamSimSetFigure(sim, "time", member[2]));
    sim->ensemble_steps = (PetscInt)member[1];
    sim->ensemble_time  = member[2];
    PetscCall(SpamSimSetFigure(sim, "member_wall_seconds_sum", wall_sum));
    PetscCall(PetscFree2(x, e));
    /* the ensemble leads with the statistics of the scene's headline figures */
    for (PetscInt k = 0; k < sim->nheadline; k++) PetscCall(PetscFree(sim->headline[k]));
    for (PetscInt k = 0; k < nhead; k++) sim->headline[k] = head[k];
    sim->nheadline = nhead;
    /* the cost is the members' together; the wall time is the ensemble's (its groups ran at once) */
    PetscCall(PetscTime(&wall1));
    sim->particles.nglobal = (PetscInt)member[0];
    sim->wall_seconds      = wall1 - wall0;
    sim->rhs_evals         = (PetscInt64)rhs_sum;
    PetscCallMPI(MPI_Comm_rank(comm, &subrank));
    sim->pair_evals = subrank == 0 ? (PetscInt64)pairs_sum : 0; /* SpamSimGetCost() sums them over the ranks */
  }
  PetscCall(PetscFree5(val, err, have, member, seeds));
  PetscFunctionReturn(0);
}
