#!/usr/bin/env python3
"""scaling: throughput of the 2D ideal gas on 1 and 2 ranks, and the same physics on both.

share/scenes/gas.opts is the benchmark's scene (bench/bench_gas.c): a jittered square lattice at number
density 1, e = 1 and kinetic energy 1 per particle, periodic, inviscid ideal gas, Lucy h = 2, RK4 dt = 0.01.
For each N (a sqrt(N) x sqrt(N) lattice) this driver runs the scene on its own ranks, then, when started on
one rank, starts itself under `mpiexec --oversubscribe -n RANKS` (--ranks, default 2; OUT/scaling-npRANKS/)
and reads that run's JSON: its runs and figures join this one's (prefixed npRANKS:), and the two are
compared. From each run's cost: particle-RHS evaluations per second (N x RHS evaluations / wall seconds of
stepping), pair evaluations per second (pairs within h, counted by each rank that evaluates them), seconds
per RK4 step; the parallel efficiency rate(2 ranks) / (2 rate(1 rank)).

Full: N = 10^3, 10^4, 10^5, 10^6 with max(10, 2e6 / N) steps. --quick: 10^3 and 10^4 with max(20, 2e5 / N)
steps (a few seconds). --sizes 1e3,1e5 chooses others.

Figures, for each N, and their bands:
  NN:particles               the particle count at the end                         N (none lost or made)
  NN:energy_drift_rel        max |E(t) - E(0)| / E(0)                             <= 1e-8 (RK4 at dt = 0.01,
                             a tenth of the sound step: ~1e-10 over these runs)
  NN:np2_energy_diff_rel     |E_final(2 ranks) - E_final(1 rank)| / E_final       <= 1e-10 (the same physics;
                             the ranks only sum in another order, ~1e-15)
  NN:np2_momentum_diff_rel   |P_final(2) - P_final(1)| / sum |p_i|                <= 1e-10
  NN:particle_rhs_per_second, pairs_per_second, seconds_per_step, parallel_efficiency: reported, not
                             checked (the machine is shared)
and the 2-rank run's own particles and energy_drift_rel bands, as np2:NN:...

Picture (OUT/scaling.png): particle-RHS evaluations per second and seconds per step against N, 1 and 2 ranks.

    /usr/bin/python3 drivers/python/scaling.py [--quick] [--sizes 1e3,1e4] [--ranks 2] [--out DIR] [--gallery]
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from _common import Driver

MPI_JOB = ("PMIX_", "ORTE_", "OPAL_", "OMPI_MCA_", "OMPI_APP_", "OMPI_COMM_", "OMPI_FIRST_", "OMPI_UNIVERSE_")


def arguments(p):
    p.add_argument("--sizes", help="particle counts, e.g. 1e3,1e5 (default: 1e3,1e4 quick; 1e3 to 1e6 full)")
    p.add_argument("--ranks", type=int, default=2, help="ranks of the parallel run started from a serial one (1: none)")


def series(d, sizes):
    """Run the gas for each N on this driver's ranks; per N the figures and a record (rank 0)."""
    records = {}
    for size in sizes:
        n = int(round(size ** 0.5))
        N, label = n * n, f"N{n * n}"
        steps = max(20, int(2e5 / N)) if d.quick else max(10, int(2e6 / N))
        with d.simulation("gas", {"spam_lattice_n": f"{n},{n}", "spam_kinetic_energy": N, "ts_max_steps": steps},
                          label=label) as sim:
            s = d.run(sim)
            p = d.particles(sim, "velocities", "ids")
        c, f = s["cost"], s["figures"]
        rec = {"N": N, "steps": f["steps"], "wall_seconds": c["wall_seconds"],
               "particle_rhs_per_second": N * c["rhs_evaluations"] / c["wall_seconds"],
               "pairs_per_second": c["pair_evaluations"] / c["wall_seconds"],
               "seconds_per_step": c["wall_seconds"] / f["steps"],
               "energy_final": f["energy_total_initial"] * (1 + f["energy_final_rel"])}
        if d.rank == 0:
            v = p["velocities"]
            rec.update(momentum=v.sum(axis=0).tolist(), momentum_scale=float(np.hypot(*v.T).sum()),
                       particles=len(np.unique(p["ids"])))
            records[label] = rec
        d.figure("particles", value=rec.get("particles"), label=label, band=(N, N))
        d.figure("energy_drift_rel", s, label=label, seed=None, band=(None, 1e-8))
        for name in ("particle_rhs_per_second", "pairs_per_second", "seconds_per_step"):
            d.figure(name, value=rec[name], label=label)
    return records


def parallel(d, sizes, ranks):
    """This driver under mpiexec -n ranks (a clean environment, the same package); its JSON, or None."""
    mpiexec = os.environ.get("SPAM_MPIEXEC") or shutil.which("mpiexec")
    if not mpiexec:
        d.log("no mpiexec: the parallel run is skipped")
        return None
    out = d.out / f"{d.name}-np{ranks}"
    cmd = [mpiexec, "--oversubscribe", "-n", str(ranks), sys.executable, "-B", str(Path(__file__).resolve()),
           "--out", str(out), "--no-progress", "--build-dir", str(Path(d.spam.__file__).resolve().parents[1]),
           "--sizes", ",".join(str(s) for s in sizes)]
    cmd += (["--quick"] if d.quick else []) + (["--petsc", d.args.petsc] if d.args.petsc else [])
    env = {k: v for k, v in os.environ.items() if not k.startswith(MPI_JOB)}
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    d.log(f"  {' '.join(cmd[:5])} {Path(cmd[5]).name} ...")
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    path = out / f"{d.name}.json"
    if not path.is_file():
        d.log(f"the {ranks}-rank run failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
        return None
    d.log("\n".join("  | " + line for line in proc.stdout.splitlines() if "particles," in line))
    return json.loads(path.read_text())


def main():
    d = Driver("scaling", __doc__, arguments)
    sizes = ([float(s) for s in d.args.sizes.split(",")] if d.args.sizes
             else [1e3, 1e4] if d.quick else [1e3, 1e4, 1e5, 1e6])
    results = {d.size: series(d, sizes)}
    if d.size == 1 and d.args.ranks > 1:
        other = parallel(d, sizes, d.args.ranks)
        tag = f"np{d.args.ranks}"
        if other:
            results[other["ranks"]] = other["series"][str(other["ranks"])]
            for key, f in other["figures"].items():
                d.figures[f"{tag}:{key}"] = f
            for label, run in other["runs"].items():
                d.runs[f"{label}_{tag}"] = run
            for label, one in results[1].items():
                two = results[other["ranks"]].get(label)
                if not two:
                    continue
                d.figure(f"{tag}_energy_diff_rel", label=label, seed=None, band=(None, 1e-10),
                         value=abs(two["energy_final"] - one["energy_final"]) / abs(one["energy_final"]))
                d.figure(f"{tag}_momentum_diff_rel", label=label, seed=None, band=(None, 1e-10),
                         value=float(np.hypot(*np.subtract(two["momentum"], one["momentum"]))) / one["momentum_scale"])
                d.figure("parallel_efficiency", label=label,
                         value=two["particle_rhs_per_second"] / (other["ranks"] * one["particle_rhs_per_second"]))
    if d.rank == 0:
        picture(d, results)
    return d.finish({"series": results})


def picture(d, results):
    plt = d.pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8))
    for ranks, recs in sorted(results.items()):
        rs = sorted(recs.values(), key=lambda r: r["N"])
        N = [r["N"] for r in rs]
        left.loglog(N, [r["particle_rhs_per_second"] for r in rs], "o-", label=f"{ranks} rank{'s' * (ranks > 1)}")
        right.loglog(N, [r["seconds_per_step"] for r in rs], "o-", label=f"{ranks} rank{'s' * (ranks > 1)}")
    if 1 in results:
        rs = sorted(results[1].values(), key=lambda r: r["N"])
        N = np.array([r["N"] for r in rs], dtype=float)
        right.loglog(N, rs[-1]["seconds_per_step"] * N / N[-1], "k:", lw=0.8, label="proportional to N")
    for ranks, recs in results.items():
        if ranks > 1 and 1 in results:
            for label, r in recs.items():
                if label in results[1]:
                    eff = r["particle_rhs_per_second"] / (ranks * results[1][label]["particle_rhs_per_second"])
                    left.annotate(f"{eff:.0%}", (r["N"], r["particle_rhs_per_second"]), textcoords="offset points",
                                  xytext=(-10, 7), fontsize=8)
    left.set_ylabel("particle-RHS evaluations per second")
    left.set_title("throughput (labels: parallel efficiency of 2 ranks)", fontsize=10)
    right.set_ylabel("seconds per RK4 step")
    right.set_title("cost per step", fontsize=10)
    for ax in (left, right):
        ax.set_xlabel("particles N")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        ax.margins(x=0.15, y=0.15)
    fig.suptitle("2D ideal gas, density 1, Lucy h = 2, RK4 dt = 0.01 (bench_gas's scene) on a shared 2-core machine",
                 fontsize=11)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
