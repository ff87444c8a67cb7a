#!/usr/bin/env python3
"""stability_map: the largest stable time step of each integrator, for each weight function and range.

Where methods fail: every run detects its own instability (the energy changing by more than
-spam_blowup_energy 0.05 of itself, or, with walls, the energy balance; a NaN; a particle leaving the box;
a particle jumping past the Verlet skin in one step) and stops cleanly, saying at which step. For each
(scene, integrator, kernel, h) the driver doubles dt from dt0 until a run fails and bisects
(geometrically) between the last stable and the first unstable step. Skin 0.5 h.

Scenes:
  periodic36_isentropic  periodic36 as isentropic SPAM (P = rho^2/2, so that the position-only integrators
                         apply), t = 100: leapfrog, stoermer4, rk 4, rk 3bs (fixed step)
  periodic36_ideal       periodic36, the ideal gas of the seed's section 5, t = 100: rk 4, rk 3bs
  couette_viscous        the walled Couette channel, eta = kappa = 1, t = 20: rk 4, rk 3bs

Full: every scene and method, lucy/cusp/monaghan, h = 1.5, 2, 2.5; dt0 = 0.05, 4 bisections (72 cells,
about 20 s; the reference's limits, cell for cell). --quick: periodic36_isentropic with leapfrog,
stoermer4 and rk4, and couette_viscous with rk4, Lucy only, h = 1.5 and 2.5 (couette h = 2); dt0 = 0.1
(on the same doubling grid), 3 bisections (7 cells, 2 s).

Figures and their bands:
  SCENE:METHOD:KERNEL:H:dt_stable   the largest stable dt found, for every cell of
                        share/reference/stability_map.json (the full run of the previous, subprocess driver):
                        (ref_stable / (r * 1.1), ref_unstable * 1.1), r = this run's final bracket ratio
                        (2^(1/2^bisections)). The limit lies between the reference's stable and unstable dt;
                        a bracket of ratio r puts its stable end at most r below it; 10% for changes since.
  cells_bracketed       cells with a stable dt below an unstable one                 all of them
  KERNEL:H:leapfrog_omega_dt   omega_max * dt_stable of leapfrog, omega_max the highest normal-mode frequency
                        of the starting square lattice under phi = w (the isomorph's MD; numpy, here)
                                                                                     0.7 .. 1.3
                        Linear stability allows omega dt < 2; the runs fail at step 1 or 2 at about half
                        that, where leapfrog's energy error first exceeds the 5% threshold (the reference:
                        0.93 .. 1.18 for all nine kernel and range cells; raising the threshold moves the
                        failure towards 2/omega_max, where particles then jump past the skin).
  KERNEL:H:stoermer4_over_leapfrog   ratio of the limits                             0.55 .. 0.95
                        (linear theory: sqrt(2)/2 = 0.71, stoermer4 stable for omega dt < sqrt(2); the
                        reference: 0.68 .. 0.81)
  KERNEL:H:leapfrog_over_rk4_per_rhs   ratio of dt / (RHS evaluations per step)      1.2 .. 3
                        (per RHS evaluation leapfrog goes further: its limit is 1.1-1.3x RK4's, at 2.4-2.9
                        evaluations per step, 2 plus 1 after each re-neighbouring, against RK4's 4; the
                        reference's runs give 1.58 .. 2.13, and a quick bracket moves each limit by <= 9%)

Picture (OUT/stability_map.png): per scene, the largest stable dt for each method (rows) against kernel
and range (columns).

    /usr/bin/python3 drivers/python/stability_map.py [--quick] [--out DIR] [--gallery]

One rank only: the library cannot split the 6 x 6 box among ranks at h = 2.5.
"""
import json
import math
import sys

import numpy as np

from _common import ROOT, Driver

METHODS = {
    "leapfrog": {"ts_type": "leapfrog"},
    "stoermer4": {"ts_type": "stoermer4"},
    "rk4": {"ts_type": "rk", "ts_rk_type": "4"},
    "rk3bs": {"ts_type": "rk", "ts_rk_type": "3bs", "ts_adapt_type": "none"},
}
# name: (scene file, options, end time, methods)
SCENES = {
    "periodic36_isentropic": ("periodic36", {"spam_eos": "isentropic"}, 100.0, ["leapfrog", "stoermer4", "rk4", "rk3bs"]),
    "periodic36_ideal": ("periodic36", {}, 100.0, ["rk4", "rk3bs"]),
    "couette_viscous": ("couette", {"spam_average_after": 0}, 20.0, ["rk4", "rk3bs"]),
}
KERNELS = ["lucy", "cusp", "monaghan"]
RANGES = [1.5, 2.0, 2.5]
QUICK = [("periodic36_isentropic", m, "lucy", h) for m in ("leapfrog", "stoermer4", "rk4") for h in (1.5, 2.5)] + \
        [("couette_viscous", "rk4", "lucy", 2.0)]
BLOWUP = 0.05
REFERENCE = ROOT / "share" / "reference" / "stability_map.json"


def shape(kernel, q):
    """w/c and its first two derivatives in q = r/h (libspam/include/spam/impl/kernelimpl.h)."""
    if kernel == "lucy":
        return -12 * q * (1 - q) ** 2, -12 * (1 - q) * (1 - 3 * q)
    if kernel == "cusp":
        return -3 * (1 - q) ** 2, 6 * (1 - q)
    return (-12 * q + 18 * q * q, -12 + 36 * q) if q < 0.5 else (-6 * (1 - q) ** 2, 12 * (1 - q))


def omega_max(kernel, h, n=6):
    """The highest normal-mode frequency of the n x n periodic square lattice (spacing 1, mass 1) under the
    pair potential phi = w (2D normalization): the largest eigenvalue of the dynamical matrix
    D(k) = sum_R (1 - cos k.R) phi''(R) over the lattice's wave vectors, square-rooted."""
    c = {"lucy": 5 / math.pi, "cusp": 10 / math.pi, "monaghan": 40 / (7 * math.pi)}[kernel] / h ** 2
    bonds = [np.array([i, j], float) for i in range(-n // 2, n // 2 + 1) for j in range(-n // 2, n // 2 + 1)
             if 0 < math.hypot(i, j) < h]
    best = 0.0
    for a in range(n):
        for b in range(n):
            k, D = 2 * math.pi * np.array([a, b]) / n, np.zeros((2, 2))
            for R in bonds:
                r = np.linalg.norm(R)
                u = np.outer(R, R) / r ** 2
                d1, d2 = shape(kernel, r / h)
                D += (1 - math.cos(k @ R)) * c * (d2 / h ** 2 * u + d1 / (h * r) * (np.eye(2) - u))
            best = max(best, np.linalg.eigvalsh(D).max())
    return math.sqrt(best)


def stable(d, cell, dt, bar):
    """One run of a cell at dt through d.run: (stable, the run's record)."""
    scene, method, kernel, h = cell
    file, options, t_end, _ = SCENES[scene]
    label = f"{scene}-{method}-{kernel}-h{h:g}-dt{dt:.6g}"
    opts = {**options, **METHODS[method], "spam_kernel": kernel, "spam_h": h, "spam_skin": 0.5 * h, "ts_dt": dt,
            "ts_max_time": t_end, "ts_max_steps": 10 ** 8, "spam_blowup_energy": BLOWUP}
    with d.simulation(file, opts, label) as sim:
        sim.option("ts_rk_type")  # the scene's, read by rk only: not a misspelling for the others
        s = d.run(sim, label, bar=bar, weight=0)
    f, c = s["figures"], s["cost"]
    ok = not f.get("unstable")
    return ok, {"dt": dt, "stable": ok, "unstable_step": f.get("unstable_step"), "reason": f.get("unstable_reason"),
                "steps": f.get("steps"), "wall_seconds": c["wall_seconds"], "rhs_evaluations": c["rhs_evaluations"]}


def bracket(d, cell, dt0, refine, bar):
    """Double dt from dt0 until a run fails (halve if dt0 does), then bisect geometrically `refine` times
    between the last stable and the first unstable dt. Returns (lo, hi, runs)."""
    runs, lo, hi = [], None, None
    dt, factor = dt0, 2.0
    while (lo is None or hi is None) and 1e-4 < dt < 64.0:
        ok, r = stable(d, cell, dt, bar)
        runs.append(r)
        if ok:
            lo = dt
        else:
            hi = dt
            factor = 0.5 if lo is None else factor
        dt *= factor
    for _ in range(refine if lo and hi else 0):
        mid = math.sqrt(lo * hi)
        ok, r = stable(d, cell, mid, bar)
        runs.append(r)
        lo, hi = (mid, hi) if ok else (lo, mid)
    bar.update(1)
    return lo, hi, runs


def per_step(runs, dt):
    """RHS evaluations per step of the run at dt."""
    r = next(r for r in runs if r["dt"] == dt)
    return r["rhs_evaluations"] / max(r["steps"], 1)


def main():
    d = Driver("stability_map", __doc__)
    cells = QUICK if d.quick else [(s, m, k, h) for s, (_, _, _, ms) in SCENES.items() for m in ms
                                   for k in KERNELS for h in RANGES]
    dt0, refine = (0.1, 3) if d.quick else (0.05, 4)
    ratio = 2.0 ** (1.0 / 2 ** refine)  # the final bracket's hi / lo
    reference = {(r["scene"], r["method"], r["kernel"], r["h"]): r for r in json.loads(REFERENCE.read_text())["results"]}
    d.log(f"{len(cells)} cells; dt0 {dt0:g}, {refine} bisections; blow-up threshold {BLOWUP:g}")
    bar = d.progress(len(cells), "cells", unit="cell")
    results = {}
    for cell in cells:
        lo, hi, runs = bracket(d, cell, dt0, refine, bar)
        results[cell] = {"scene": cell[0], "method": cell[1], "kernel": cell[2], "h": cell[3],
                         "dt_stable": lo, "dt_unstable": hi, "runs": runs}
        d.log(f"  -> {' '.join(map(str, cell))}: largest stable dt {lo}, first unstable {hi}, {len(runs)} runs")
        ref = reference.get(cell)
        if ref:
            d.figure("dt_stable", value=lo, seed=None, theory=None, label=":".join(map(str, cell)),
                     band=(ref["dt_stable"] / (ratio * 1.1), ref["dt_unstable"] * 1.1),
                     note=f"reference {ref['dt_stable']:.4g} .. {ref['dt_unstable']:.4g}")
    bar.close()
    done = sum(1 for r in results.values() if r["dt_stable"] and r["dt_unstable"] and r["dt_stable"] < r["dt_unstable"])
    d.figure("cells_bracketed", value=done, seed=None, theory=None, band=(len(cells), len(cells)))

    scene = "periodic36_isentropic"
    for kernel in KERNELS:
        for h in RANGES:
            lf, st, rk = (results.get((scene, m, kernel, h)) for m in ("leapfrog", "stoermer4", "rk4"))
            if not (lf and lf["dt_stable"]):
                continue
            key = f"{kernel}:{h:g}"
            w = omega_max(kernel, h)
            d.figure("leapfrog_omega_dt", value=w * lf["dt_stable"], seed=None, theory=None, label=key, band=(0.7, 1.3),
                     note=f"omega_max {w:.3f}: 2/omega_max = {2 / w:.3f} (linear bound), found {lf['dt_stable']:.3g}")
            if st and st["dt_stable"]:
                d.figure("stoermer4_over_leapfrog", value=st["dt_stable"] / lf["dt_stable"], seed=None,
                         theory=math.sqrt(0.5), label=key, band=(0.55, 0.95))
            if rk and rk["dt_stable"]:
                reach = [r["dt_stable"] / per_step(r["runs"], r["dt_stable"]) for r in (lf, rk)]
                d.figure("leapfrog_over_rk4_per_rhs", value=reach[0] / reach[1], seed=None, theory=None, label=key,
                         band=(1.2, 3.0))
    if d.rank == 0:
        picture(d, list(results.values()))
    return d.finish({"results": list(results.values()), "bracketed_all": done == len(cells),
                     "blowup_energy": BLOWUP, "dt0": dt0, "bisections": refine})


def picture(d, results):
    plt = d.pyplot()
    scenes = list(dict.fromkeys(r["scene"] for r in results))
    found = [math.log10(r["dt_stable"]) for r in results if r["dt_stable"]]
    lo, hi = (min(found), max(found)) if found else (-1, 0)
    fig, axes = plt.subplots(1, len(scenes), figsize=(5.6 * len(scenes), 4.4), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        rows = [r for r in results if r["scene"] == scene]
        methods = list(dict.fromkeys(r["method"] for r in rows))
        cols = list(dict.fromkeys((r["kernel"], r["h"]) for r in rows))
        grid = np.full((len(methods), len(cols)), np.nan)
        for r in rows:
            if r["dt_stable"]:
                grid[methods.index(r["method"]), cols.index((r["kernel"], r["h"]))] = np.log10(r["dt_stable"])
        im = ax.imshow(grid, cmap="viridis", aspect="auto", vmin=lo, vmax=hi)  # one scale for all scenes
        for i, j in zip(*np.nonzero(np.isfinite(grid))):
            ax.text(j, i, f"{10 ** grid[i, j]:.3g}", ha="center", va="center", fontsize=8,
                    color="k" if grid[i, j] > lo + 0.6 * (hi - lo) else "w")
        ax.set_yticks(range(len(methods)), methods)
        ax.set_xticks(range(len(cols)), [f"{k} h={h:g}" for k, h in cols], fontsize=7, rotation=60)
        _, _, t_end, _ = SCENES[scene]
        ax.set_title(f"{scene} (t = {t_end:g}): largest stable dt", fontsize=9)
        fig.colorbar(im, ax=ax, label="log10 dt")
    fig.suptitle(f"runs stop themselves as unstable (energy off by {BLOWUP:g}, NaN, escape, skin jump); "
                 "bracketed by doubling and bisection", fontsize=9)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
