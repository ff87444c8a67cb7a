#!/usr/bin/env python3
"""Stability map: the largest stable time step of each integrator, for each weight function and range.

Where methods fail: every run detects its own instability (energy change past -spam_blowup_energy, a NaN,
a particle leaving the box, or a particle jumping past the Verlet skin in one step) and stops cleanly,
reporting the step. For each (integrator, kernel, h) the driver brackets the largest stable dt on a
doubling grid and refines it by bisection.

Scenes:
  periodic36 (isentropic SPAM, P = rho^2/2, so that the position-only integrators apply; t = 100),
  periodic36 (the ideal gas of the seed's section 5, RK methods only),
  a viscous walled flow (the Couette channel, eta = kappa = 1, t = 20; RK methods only).

    stability_map.py [--quick] [--build-dir build] [--out out]
Writes OUT/stability_map.json and OUT/stability_map.png.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))

METHODS = {
    "leapfrog": ["-ts_type", "leapfrog"],
    "stoermer4": ["-ts_type", "stoermer4"],
    "rk4": ["-ts_type", "rk", "-ts_rk_type", "4"],
    "rk3bs": ["-ts_type", "rk", "-ts_rk_type", "3bs", "-ts_adapt_type", "none"],
}

SCENES = {
    "periodic36_isentropic": {
        "options": ["-options_file", "share/scenes/periodic36.opts", "-spam_eos", "isentropic", "-ts_max_time", "100"],
        "methods": ["leapfrog", "stoermer4", "rk4", "rk3bs"],
        "blowup": 0.05,
    },
    "periodic36_ideal": {
        "options": ["-options_file", "share/scenes/periodic36.opts", "-ts_max_time", "100"],
        "methods": ["rk4", "rk3bs"],
        "blowup": 0.05,
    },
    "couette_viscous": {
        "options": ["-options_file", "share/scenes/couette.opts", "-ts_max_time", "20", "-spam_average_after", "0"],
        "methods": ["rk4", "rk3bs"],
        "blowup": 0.05,
    },
}


def run(spam, scene, method, kernel, h, dt):
    """One run; returns (stable, unstable_step, wall seconds, rhs evaluations)."""
    cfg = SCENES[scene]
    with tempfile.TemporaryDirectory() as tmp:
        summary = os.path.join(tmp, "s.json")
        cmd = [spam] + cfg["options"] + METHODS[method] + [
            "-spam_kernel", kernel, "-spam_h", str(h), "-spam_skin", str(0.5 * h), "-ts_dt", repr(dt),
            "-ts_max_steps", "100000000", "-spam_blowup_energy", str(cfg["blowup"]), "-spam_summary", summary]
        proc = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if proc.returncode != 0 or not os.path.exists(summary):
            # a failure to run at all (not an instability the run detected) is reported, not hidden
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stdout[-2000:]}")
        with open(summary) as f:
            s = json.load(f)
    fig = s["figures"]
    return fig.get("unstable", 0) == 0, fig.get("unstable_step"), s["cost"]["wall_seconds"], s["cost"]["rhs_evaluations"]


def largest_stable_dt(spam, scene, method, kernel, h, dt0, refine):
    """Double dt from dt0 until a run fails, then bisect (geometrically) between the last stable and first
    unstable steps."""
    runs = []
    lo, hi, dt = None, None, dt0
    while dt < 64.0:
        ok, step, wall, rhs = run(spam, scene, method, kernel, h, dt)
        runs.append({"dt": dt, "stable": ok, "unstable_step": step, "wall_seconds": wall, "rhs_evaluations": rhs})
        if ok:
            lo = dt
            dt *= 2.0
        else:
            hi = dt
            break
    if lo is None:  # even dt0 fails: halve downward
        dt = dt0
        while lo is None and dt > 1e-4:
            dt *= 0.5
            ok, step, wall, rhs = run(spam, scene, method, kernel, h, dt)
            runs.append({"dt": dt, "stable": ok, "unstable_step": step, "wall_seconds": wall, "rhs_evaluations": rhs})
            if ok:
                lo = dt
            else:
                hi = dt
    for _ in range(refine if (lo and hi) else 0):
        mid = (lo * hi) ** 0.5
        ok, step, wall, rhs = run(spam, scene, method, kernel, h, mid)
        runs.append({"dt": mid, "stable": ok, "unstable_step": step, "wall_seconds": wall, "rhs_evaluations": rhs})
        if ok:
            lo = mid
        else:
            hi = mid
    return lo, hi, runs


def picture(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenes = list(dict.fromkeys(r["scene"] for r in results))
    fig, axes = plt.subplots(1, len(scenes), figsize=(5.2 * len(scenes), 4.2), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        rows = [r for r in results if r["scene"] == scene]
        methods = list(dict.fromkeys(r["method"] for r in rows))
        cols = list(dict.fromkeys((r["kernel"], r["h"]) for r in rows))
        import numpy as np
        grid = np.full((len(methods), len(cols)), np.nan)
        for r in rows:
            if r["dt_stable"]:
                grid[methods.index(r["method"]), cols.index((r["kernel"], r["h"]))] = np.log10(r["dt_stable"])
        im = ax.imshow(grid, cmap="viridis", aspect="auto")
        for i in range(len(methods)):
            for j in range(len(cols)):
                if not np.isnan(grid[i, j]):
                    ax.text(j, i, f"{10 ** grid[i, j]:.2g}", ha="center", va="center", color="w", fontsize=8)
        ax.set_yticks(range(len(methods)), methods)
        ax.set_xticks(range(len(cols)), [f"{k}\nh={h}" for k, h in cols], fontsize=7)
        ax.set_title(f"{scene}: largest stable dt", fontsize=9)
        fig.colorbar(im, ax=ax, label="log10 dt")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="Lucy only, two ranges, coarse refinement")
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out"))
    args = ap.parse_args()
    spam = os.path.join(os.path.abspath(args.build_dir), "spam")
    os.makedirs(args.out, exist_ok=True)
    kernels = ["lucy"] if args.quick else ["lucy", "cusp", "monaghan"]
    ranges = [1.5, 2.5] if args.quick else [1.5, 2.0, 2.5]
    scenes = ["periodic36_isentropic", "couette_viscous"] if args.quick else list(SCENES)
    refine = 2 if args.quick else 4
    t0 = time.time()
    results = []
    print(f"{'scene':24s} {'method':10s} {'kernel':9s} {'h':>4s} {'largest stable dt':>18s} {'first unstable':>15s}  runs")
    for scene in scenes:
        methods = SCENES[scene]["methods"][: 2 if args.quick else None]
        for method in methods:
            for kernel in kernels:
                for h in ranges:
                    if scene == "couette_viscous" and h < 2.0 and args.quick:
                        continue
                    lo, hi, runs = largest_stable_dt(spam, scene, method, kernel, h, 0.05, refine)
                    results.append({"scene": scene, "method": method, "kernel": kernel, "h": h, "dt_stable": lo,
                                    "dt_unstable": hi, "runs": runs})
                    print(f"{scene:24s} {method:10s} {kernel:9s} {h:4.1f} {lo if lo else float('nan'):18.4g} "
                          f"{hi if hi else float('nan'):15.4g}  {len(runs)}", flush=True)
    ok = all(r["dt_stable"] and r["dt_unstable"] and r["dt_stable"] < r["dt_unstable"] for r in results)
    out = {"driver": "stability_map", "quick": args.quick, "results": results, "wall_seconds": time.time() - t0,
           "bracketed_all": ok}
    with open(os.path.join(args.out, "stability_map.json"), "w") as f:
        json.dump(out, f, indent=1)
    picture(results, os.path.join(args.out, "stability_map.png"))
    print(f"wrote {args.out}/stability_map.json and stability_map.png in {time.time() - t0:.1f} s")
    # every cell must be bracketed: a stable dt below an unstable one, both found by the runs themselves
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
