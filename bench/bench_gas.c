/* Throughput benchmark of the 2D ideal gas (a benchmark, never a test): number density 1, mass 1, Lucy h = 2
   (about 12 neighbours), e = 1 and kinetic energy 1 per particle, RK4 at dt = 0.01 by default.

   It builds the lattice scene for -bench_N particles (a sqrt(N) x sqrt(N) jittered square lattice), takes
   -bench_warmup steps, then -bench_steps timed steps inside a PETSc log stage of their own, and prints one JSON
   record: particle-RHS-evaluations per second (N * RHS evaluations / wall), pair evaluations per second, seconds per
   step, peak RSS (getrusage, max over ranks) per particle, and the share of the timed wall time in each spam log
   event. Every -spam_ and -ts_ option given on the command line wins over the benchmark's defaults.

     bench_gas -bench_N 100000 -bench_steps 20 [-bench_json rec.json] [-bench_dump init.bin [-bench_dump_only]]

   -bench_dump writes the initial state, ordered by particle id, as raw little-endian float64 records
   (x, y, vx, vy, e) for N particles, so that another code (LAMMPS, in run_bench.py) starts from the same state. */
#define _XOPEN_SOURCE 700
#include <spam.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>

static const char help[] = "spam benchmark: 2D ideal gas, Lucy h = 2, throughput and time shares (bench/README.md).\n";

/* Set an option unless the user gave it. */
static PetscErrorCode SetDefault(const char name[], const char value[])
{
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(NULL, NULL, name, &set));
  if (!set) PetscCall(PetscOptionsSetValue(NULL, name, value));
  PetscFunctionReturn(0);
}

/* Peak resident set size of this process, bytes. */
static double PeakRSS(void)
{
  struct rusage ru;

  if (getrusage(RUSAGE_SELF, &ru)) return -1.0;
  return 1024.0 * (double)ru.ru_maxrss; /* Linux: kilobytes */
}

/* CPU seconds (user + system) of this process and its involuntary context switches so far. */
static void CPUTime(double *cpu, double *nivcsw)
{
  struct rusage ru;

  if (getrusage(RUSAGE_SELF, &ru)) {
    *cpu = *nivcsw = -1.0;
    return;
  }
  *cpu    = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
  *nivcsw = (double)ru.ru_nivcsw;
}

/* The initial state of all particles, ordered by id, written by rank 0. */
static PetscErrorCode DumpState(SpamSim sim, const char file[])
{
  MPI_Comm         comm;
  PetscMPIInt      size, rank, nloc, *counts = NULL, *displs = NULL;
  PetscInt         n, N, stride, dim;
  const PetscReal *u;
  const PetscInt  *id;
  PetscReal       *send, *recv = NULL, *all = NULL;
  const PetscInt   nv = 5;

  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetComm((PetscObject)sim, &comm));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(SpamSimGetDimension(sim, &dim));
  PetscCheck(dim == 2, comm, PETSC_ERR_SUP, "-bench_dump writes 2D records");
  PetscCall(SpamSimGetLocalSize(sim, &n));
  PetscCall(SpamSimGetGlobalSize(sim, &N));
  PetscCall(SpamSimGetParticleIds(sim, &id));
  PetscCall(SpamSimGetStateArray(sim, &u, &stride));
  PetscCall(PetscMalloc1(n * (nv + 1) + 1, &send));
  for (PetscInt p = 0; p < n; p++) {
    send[p * (nv + 1)] = (PetscReal)id[p];
    for (PetscInt k = 0; k < nv; k++) send[p * (nv + 1) + 1 + k] = u[p * stride + k];
  }
  PetscCall(SpamSimRestoreStateArray(sim, &u));
  nloc = (PetscMPIInt)(n * (nv + 1));
  if (rank == 0) PetscCall(PetscMalloc4(size, &counts, size, &displs, N * (nv + 1), &recv, N * nv, &all));
  PetscCallMPI(MPI_Gather(&nloc, 1, MPI_INT, counts, 1, MPI_INT, 0, comm));
  if (rank == 0) {
    displs[0] = 0;
    for (PetscMPIInt r = 1; r < size; r++) displs[r] = displs[r - 1] + counts[r - 1];
  }
  PetscCallMPI(MPI_Gatherv(send, nloc, MPIU_REAL, recv, counts, displs, MPIU_REAL, 0, comm));
  if (rank == 0) {
    FILE *fp;
    for (PetscInt q = 0; q < N; q++) {
      PetscInt i = (PetscInt)recv[q * (nv + 1)];
      for (PetscInt k = 0; k < nv; k++) all[i * nv + k] = recv[q * (nv + 1) + 1 + k];
    }
    fp = fopen(file, "wb");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot write -bench_dump %s", file);
    PetscCheck(fwrite(all, sizeof(PetscReal), (size_t)(N * nv), fp) == (size_t)(N * nv), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "Writing %s failed", file);
    PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "Writing %s failed", file);
    PetscCall(PetscFree4(counts, displs, recv, all));
  }
  PetscCall(PetscFree(send));
  PetscFunctionReturn(0);
}

/* The time shares reported: every registered event whose name starts with "Spam" (so events the library adds
   later appear too), and TSStep. Events outside the RHS evaluation, for the "RHSOther" remainder: */
static const char *const OutsideRHS[] = {"SpamRHS", "SpamNbrBuild", "SpamMigrate", "SpamHaloBuild", "SpamObserve", "SpamOutput", NULL};

static PetscBool InList(const char *name, const char *const list[])
{
  for (int k = 0; list[k]; k++)
    if (!strcmp(name, list[k])) return PETSC_TRUE;
  return PETSC_FALSE;
}

int main(int argc, char **argv)
{
  SpamSim        sim;
  MPI_Comm       comm;
  PetscMPIInt    size, rank;
  PetscInt       N = 10000, nx, steps = 10, warmup = 1, Nglob, nloc, nmax, nmin;
  PetscReal      ke_per = 1.0, wall0, wall1, wcost, dt;
  PetscInt64     rhs0, rhs1, pairs0, pairs1;
  PetscLogDouble t0, t1, tw, tmax;
  PetscLogStage  stage;
  SpamEnergies   e0, e1;
  char           json[PETSC_MAX_PATH_LEN] = "", dump[PETSC_MAX_PATH_LEN] = "", label[256] = "spam", buf[64];
  PetscBool      dump_only = PETSC_FALSE;
  double         rss_base, rss_peak, rss_loc[2], rss_max[2], rss_sum[2], cpu0, cpu1, csw0, csw1, cpu_loc[2], cpu_max[2], cpu_sum[2];
  TS             ts;
  TSType         tstype;

  PetscCall(SpamInitialize(&argc, &argv, NULL, help)); /* -options_file as spam reads it */
  comm = PETSC_COMM_WORLD;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(PetscLogDefaultBegin()); /* the event times below need the default log handler, as -log_view has */
  rss_base = PeakRSS();

  PetscOptionsBegin(comm, NULL, "Ideal-gas benchmark options", "bench");
  PetscCall(PetscOptionsInt("-bench_N", "Particles (rounded to a square lattice)", "bench_gas", N, &N, NULL));
  PetscCall(PetscOptionsInt("-bench_steps", "Timed steps", "bench_gas", steps, &steps, NULL));
  PetscCall(PetscOptionsInt("-bench_warmup", "Untimed steps before", "bench_gas", warmup, &warmup, NULL));
  PetscCall(PetscOptionsReal("-bench_kinetic_per_particle", "Initial kinetic energy per particle", "bench_gas", ke_per, &ke_per, NULL));
  PetscCall(PetscOptionsString("-bench_json", "Write the JSON record here too", "bench_gas", json, json, sizeof(json), NULL));
  PetscCall(PetscOptionsString("-bench_dump", "Write the initial state (float64 x y vx vy e by id)", "bench_gas", dump, dump, sizeof(dump), NULL));
  PetscCall(PetscOptionsBool("-bench_dump_only", "Stop after -bench_dump", "bench_gas", dump_only, &dump_only, NULL));
  PetscCall(PetscOptionsString("-bench_label", "Label of the record", "bench_gas", label, label, sizeof(label), NULL));
  PetscOptionsEnd();
  PetscCheck(N >= 1 && steps >= 1 && warmup >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "Need -bench_N >= 1, -bench_steps >= 1, -bench_warmup >= 0");

  /* the scene: 2D ideal gas at number density 1 (lattice spacing 1), Lucy h = 2, e = 1 */
  nx = (PetscInt)(PetscSqrtReal((PetscReal)N) + 0.5);
  PetscCall(PetscSNPrintf(buf, sizeof(buf), "%" PetscInt_FMT ",%" PetscInt_FMT, nx, nx));
  PetscCall(SetDefault("-spam_lattice_n", buf));
  PetscCall(PetscSNPrintf(buf, sizeof(buf), "%.17g", (double)(ke_per * (PetscReal)(nx * nx))));
  PetscCall(SetDefault("-spam_kinetic_energy", buf));
  PetscCall(SetDefault("-spam_name", "bench_gas"));
  PetscCall(SetDefault("-spam_scene", "lattice"));
  PetscCall(SetDefault("-spam_dim", "2"));
  PetscCall(SetDefault("-spam_lattice", "square"));
  PetscCall(SetDefault("-spam_lattice_spacing", "1"));
  PetscCall(SetDefault("-spam_lattice_jitter", "0.3"));
  PetscCall(SetDefault("-spam_kernel", "lucy"));
  PetscCall(SetDefault("-spam_h", "2"));
  PetscCall(SetDefault("-spam_eos", "ideal"));
  PetscCall(SetDefault("-spam_mass", "1"));
  PetscCall(SetDefault("-spam_e0", "1"));
  PetscCall(SetDefault("-spam_seed", "1"));
  PetscCall(SetDefault("-ts_type", "rk"));
  PetscCall(SetDefault("-ts_rk_type", "4"));
  PetscCall(SetDefault("-ts_dt", "0.01"));

  PetscCall(SpamSimCreate(comm, &sim));
  PetscCall(SpamSimSetFromOptions(sim));
  PetscCall(SpamSimSetUp(sim));
  PetscCall(SpamSimGetGlobalSize(sim, &Nglob));
  if (dump[0]) {
    PetscCall(DumpState(sim, dump));
    if (dump_only) {
      PetscCall(PetscPrintf(comm, "{\"dump\": \"%s\", \"N\": %" PetscInt_FMT ", \"nx\": %" PetscInt_FMT "}\n", dump, Nglob, nx));
      PetscCall(SpamSimDestroy(&sim));
      PetscCall(PetscFinalize());
      return 0;
    }
  }
  PetscCall(SpamSimGetTS(sim, &ts));
  PetscCall(TSGetType(ts, &tstype));
  PetscCall(TSGetTimeStep(ts, &dt));

  if (warmup) PetscCall(SpamSimStep(sim, warmup));
  PetscCall(SpamSimGetEnergies(sim, &e0));
  PetscCall(SpamSimGetCost(sim, &wall0, &rhs0, &pairs0));
  PetscCall(PetscLogStageRegister("BenchTimed", &stage));
  PetscCallMPI(MPI_Barrier(comm));
  PetscCall(PetscLogStagePush(stage));
  CPUTime(&cpu0, &csw0);
  PetscCall(PetscTime(&t0));
  PetscCall(SpamSimStep(sim, steps));
  CPUTime(&cpu1, &csw1);
  PetscCallMPI(MPI_Barrier(comm));
  PetscCall(PetscTime(&t1));
  PetscCall(PetscLogStagePop());
  PetscCall(SpamSimGetCost(sim, &wall1, &rhs1, &pairs1));
  PetscCall(SpamSimGetEnergies(sim, &e1));
  tw = t1 - t0;
  PetscCallMPI(MPI_Allreduce(&tw, &tmax, 1, MPI_DOUBLE, MPI_MAX, comm));
  wcost = wall1 - wall0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &wcost, 1, MPIU_REAL, MPI_MAX, comm));

  rss_peak   = PeakRSS();
  rss_loc[0] = rss_peak;
  rss_loc[1] = rss_base;
  PetscCallMPI(MPI_Allreduce(rss_loc, rss_max, 2, MPI_DOUBLE, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(rss_loc, rss_sum, 2, MPI_DOUBLE, MPI_SUM, comm));
  cpu_loc[0] = cpu1 - cpu0;
  cpu_loc[1] = csw1 - csw0;
  PetscCallMPI(MPI_Allreduce(cpu_loc, cpu_max, 2, MPI_DOUBLE, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(cpu_loc, cpu_sum, 2, MPI_DOUBLE, MPI_SUM, comm));
  PetscCall(SpamSimGetLocalSize(sim, &nloc));
  PetscCallMPI(MPI_Allreduce(&nloc, &nmax, 1, MPIU_INT, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(&nloc, &nmin, 1, MPIU_INT, MPI_MIN, comm));

  {
    PetscInt64 rhs = rhs1 - rhs0, pairs = pairs1 - pairs0;
    double     rate = (double)Nglob * (double)rhs / tmax;
    FILE      *fp   = NULL;
    char       rec[8192];
    size_t     len = 0;

#define REC(...) len += (size_t)snprintf(rec + len, sizeof(rec) - len, __VA_ARGS__)
    REC("{\"code\": \"spam\", \"label\": \"%s\", \"N\": %" PetscInt_FMT ", \"ranks\": %d, \"ts_type\": \"%s\", \"dt\": %.17g, \"steps\": %" PetscInt_FMT ", \"warmup\": %" PetscInt_FMT ",\n", label, Nglob, size, tstype, (double)dt, steps, warmup);
    REC(" \"wall_seconds\": %.6g, \"spam_cost_wall_seconds\": %.6g, \"seconds_per_step\": %.6g, \"rhs_evaluations\": %lld, \"rhs_per_step\": %.3g, \"pair_evaluations\": %lld, \"pairs_per_particle_per_rhs\": %.4g,\n", tmax, (double)wcost, tmax / steps, (long long)rhs, (double)rhs / steps, (long long)pairs, rhs ? (double)pairs / rhs / Nglob : 0.0);
    REC(" \"particle_rhs_evals_per_second\": %.6g, \"particle_rhs_evals_per_second_per_rank\": %.6g, \"pair_evals_per_second\": %.6g,\n", rate, rate / size, (double)pairs / tmax);
    REC(" \"cpu_seconds_max_rank\": %.6g, \"cpu_seconds_sum\": %.6g, \"cpu_share_of_wall\": %.4g, \"involuntary_context_switches_sum\": %.0f, \"particle_rhs_evals_per_cpu_second\": %.6g,\n", cpu_max[0], cpu_sum[0], cpu_sum[0] / (size * tmax), cpu_sum[1], (double)Nglob * (double)rhs / cpu_sum[0]);
    REC(" \"peak_rss_bytes_max_rank\": %.6g, \"peak_rss_bytes_sum\": %.6g, \"base_rss_bytes_max_rank\": %.6g, \"bytes_per_particle\": %.6g, \"bytes_per_particle_above_base\": %.6g, \"local_particles_max\": %" PetscInt_FMT
        ", \"local_particles_min\": %" PetscInt_FMT ",\n",
        rss_max[0], rss_sum[0], rss_max[1], rss_sum[0] / (double)Nglob, (rss_sum[0] - rss_sum[1]) / (double)Nglob, nmax, nmin);
    REC(" \"energy_rel_change_timed\": %.6g,\n \"events\": {", e0.total != 0.0 ? (double)((e1.total - e0.total) / e0.total) : 0.0);
    {
      PetscStageLog sl;
      double        t_rhs = 0.0, t_in = 0.0, t_out = 0.0, t_ts = 0.0;
      int           first = 1;
      double        loc[2], glob[2];
      PetscCall(PetscLogGetStageLog(&sl));
      for (PetscLogEvent ev = 0; ev < sl->eventLog->numEvents; ev++) {
        const char        *name = sl->eventLog->eventInfo[ev].name;
        PetscEventPerfInfo info;
        double             t, tm;
        if (strncmp(name, "Spam", 4) && strcmp(name, "TSStep")) continue;
        PetscCall(PetscLogEventGetPerfInfo(stage, ev, &info));
        t = info.time;
        PetscCallMPI(MPI_Allreduce(&t, &tm, 1, MPI_DOUBLE, MPI_MAX, comm));
        REC("%s\n  \"%s\": {\"count\": %d, \"seconds_max_rank\": %.6g, \"share\": %.4g}", first ? "" : ",", name, info.count, tm, tm / tmax);
        first = 0;
        if (!strcmp(name, "SpamRHS")) t_rhs = t; /* this rank's times: the remainders are formed per rank */
        else if (!strcmp(name, "TSStep")) t_ts = t;
        else if (InList(name, OutsideRHS)) t_out += t;
        else t_in += t; /* passes, pair table, ghost refresh (the refresh in rebuilds is small) */
      }
      (void)t_ts;
      /* what the named events leave of the RHS (record loads, stage bookkeeping) and of the step, max over ranks */
      loc[0] = t_rhs - t_in;
      loc[1] = tw - t_rhs - t_out;
      PetscCallMPI(MPI_Allreduce(loc, glob, 2, MPI_DOUBLE, MPI_MAX, comm));
      REC(",\n  \"RHSOther\": {\"seconds_max_rank\": %.6g, \"share\": %.4g, \"what\": \"SpamRHS minus the events inside it (passes, pair table, ghost refresh): record loads, bookkeeping\"}", glob[0], glob[0] / tmax);
      REC(",\n  \"StepOther\": {\"seconds_max_rank\": %.6g, \"share\": %.4g, \"what\": \"wall minus SpamRHS, rebuild and observer events: TS stage arithmetic, displacement checks\"}", glob[1], glob[1] / tmax);
    }
    REC("\n }}\n");
#undef REC
    PetscCall(PetscPrintf(comm, "%s", rec));
    if (json[0] && rank == 0) {
      fp = fopen(json, "w");
      PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "Cannot write -bench_json %s", json);
      fputs(rec, fp);
      PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "Writing %s failed", json);
    }
  }
  PetscCall(SpamSimDestroy(&sim));
  PetscCall(PetscFinalize());
  return 0;
}
