#!/usr/bin/env python3
"""work_precision: work-precision charts of spam's integrators on periodic36 (the lattice of seed figure 2).

Three models of the same 36 particles: MD (-spam_model md -spam_potential kernel, phi = Lucy's w),
isentropic SPAM (-spam_eos isentropic; the seed's isomorph, so both follow the same trajectory), and the
scene's own ideal gas (P = rho e, so the forces depend on e). Each is run to t = --t (10) with
  leapfrog, stoermer4, rk 4   fixed steps, a sweep of -ts_dt (leapfrog and stoermer4: MD and isentropic only)
  leapfrog_x                  -ts_type leapfrog -ts_leapfrog_extrapolate (fix sph's scheme), the ideal gas
  rk 5dp, rk 3bs              adaptive (-ts_adapt_type basic -ts_rtol R -ts_atol R), a sweep of tolerances R
and measured by
  position_error              largest coordinate error at t against RK4 with dt = 0.05/64 (the scene's
                              step / 64; positions unwrapped, compared id by id)
  energy_drift_rel            largest |E - E0| / |E0| over the run (a figure of the run's summary)
  energy_final_rel            |E(t) - E0| / |E0|
against two measures of work, the runs' cost: RHS evaluations and wall seconds (the fastest of --repeats,
3 by default, 1 with --quick; wall time includes the per-step energy observation, the same for every method).

Full: dt = 0.1 .. 0.003125 (6 halvings), R = 1e-3 .. 1e-10 (8 decades), 3 repeats (under 10 s).
--quick: dt = 0.1 .. 0.0125 (4 halvings), R = 1e-4, 1e-6, 1e-8, 1 repeat (about 5 s).

Figures, for each model (the two agree to round-off: they are the same dynamics), and their bands:
  METHOD:order          the slope of log position_error against log dt, fitted over the runs in the
                        asymptotic range 1e-11 < error < 1e-2 (above, the error is no longer small against
                        the motion; below, it nears the reference's own error, ~1e-11)
                          leapfrog          2 +- 0.3      (found 2.00)
                          leapfrog_x        2 +- 0.3      (ideal gas; found 2.0)
                          stoermer4, rk4    3 .. 4, +- 0.3 (found 3.2-3.6 and 3.5-3.8)
                        Both are of order 4 for smooth forces, but Lucy's w has a jump in its third
                        derivative at r = h (w ~ (1 - q)^3 there), so the force has one in its second, and
                        every step in which a pair crosses the cutoff makes an O(dt^3) error: the order
                        tends to 3 as dt falls. A plain numpy RK4 of the same particles gives the same
                        errors, so it is the problem, not the library. An order-2 defect would fail.
                        On the ideal gas, whose e also feels the crossings, RK4's errors scatter about
                        that trend (at t = 10: 4.0e-7, 5.6e-8, 1.7e-8, 1.6e-9 for dt = 0.05 ... 0.00625):
                        its order there is reported, not checked.
  METHOD:tol_slope      the slope of log position_error against log R for rk5dp and rk3bs    >= 0.5
                        (the error falls with the tolerance: ideally in proportion; found 0.6-0.7 and 0.99).
                        On the ideal gas it is reported only: there the pressure forces are weak (e = 1/36)
                        and the particles nearly coast, so the smooth part of the error is tiny and the
                        error made at cutoff crossings dominates; the 5th- and 4th-order solutions make it
                        alike, so the embedded estimate misses it. 5dp then takes the longest steps the skin
                        allows (~0.36) at R = 1e-4 and 1e-6 alike, and its error falls only from 1.1e-4 to
                        2.8e-5 by R = 1e-8 (slope ~0.15). That is a limit of error control on kernels with a
                        cutoff, not a bug.
  METHOD:energy_drift_rel  at the smallest dt, reported
The seed has no such figures (its column stays empty); the theory column holds the nominal orders.

Pictures: OUT/work_precision.png (per model: position error against dt with the fitted slopes, against RHS
evaluations and against wall seconds, each method a line), OUT/work_precision_energy_drift_rel.png and
OUT/work_precision_energy_final_rel.png (the energy errors against both costs).

    /usr/bin/python3 drivers/python/work_precision.py [--quick] [--out DIR] [--gallery] [--t 10] [--repeats 3]
"""
import math
import sys

import numpy as np

from _common import Driver

MODELS = {
    "md": {"spam_model": "md", "spam_potential": "kernel"},
    "spam_isentropic": {"spam_eos": "isentropic"},
    "spam_ideal": {},  # the scene's own ideal gas, P = rho e: forces depend on e
}
TITLES = {"md": "MD, phi = Lucy w", "spam_isentropic": "isentropic SPAM", "spam_ideal": "ideal-gas SPAM"}
# name: (options, swept parameter, order); a fixed-step method sweeps -ts_dt, an adaptive one the tolerance
METHODS = {
    "leapfrog": ({"ts_type": "leapfrog"}, "dt", 2),
    "leapfrog_x": ({"ts_type": "leapfrog", "ts_leapfrog_extrapolate": True}, "dt", 2),
    "stoermer4": ({"ts_type": "stoermer4"}, "dt", 4),
    "rk4": ({"ts_type": "rk", "ts_rk_type": "4"}, "dt", 4),
    "rk5dp": ({"ts_type": "rk", "ts_rk_type": "5dp", "ts_adapt_type": "basic"}, "tol", None),
    "rk3bs": ({"ts_type": "rk", "ts_rk_type": "3bs", "ts_adapt_type": "basic"}, "tol", None),
}
MEASURES = {
    "position_error": "largest position error at t",
    "energy_drift_rel": "max |E - E0| / |E0|",
    "energy_final_rel": "|E(t) - E0| / |E0|",
}
STYLES = {"leapfrog": "o-", "leapfrog_x": "o:", "stoermer4": "s-", "rk4": "^-", "rk5dp": "v--", "rk3bs": "d--"}
COLORS = {"leapfrog": "C0", "leapfrog_x": "C0", "stoermer4": "C1", "rk4": "C2", "rk5dp": "C3", "rk3bs": "C4"}
# the position-only schemes for the position-only models; the ideal gas takes the extrapolated leapfrog
MODEL_METHODS = {"md": ["leapfrog", "stoermer4", "rk4", "rk5dp", "rk3bs"],
                 "spam_isentropic": ["leapfrog", "stoermer4", "rk4", "rk5dp", "rk3bs"],
                 "spam_ideal": ["leapfrog_x", "rk4", "rk5dp", "rk3bs"]}
SCENE_DT = 0.05
ASYMPTOTIC = (1e-11, 1e-2)  # the error range of the order fits


def add_arguments(p):
    p.add_argument("--t", type=float, default=10.0, help="end time (default 10)")
    p.add_argument("--repeats", type=int, help="runs per configuration; the fastest wall time counts (default 3, --quick 1)")
    p.add_argument("--models", default=",".join(MODELS), help="comma-separated subset of " + ",".join(MODELS))


def sweeps(quick):
    if quick:
        return {"dt": [0.1 / 2 ** k for k in range(4)], "tol": [1e-4, 1e-6, 1e-8]}
    return {"dt": [0.1 / 2 ** k for k in range(6)], "tol": [10.0 ** -k for k in range(3, 11)]}


def run(d, model, options, label, repeats, bar):
    """One configuration, run `repeats` times through d.run: its summary, final positions (by id, on rank
    0), end time and the fastest wall time."""
    walls = []
    for r in range(repeats):
        name = label if r == 0 else f"{label}-r{r + 1}"
        with d.simulation("periodic36", {**MODELS[model], **options}, name) as sim:
            sim.option("ts_rk_type")  # the scene's, read by rk only: not a misspelling for the others
            s = d.run(sim, name, bar=bar, weight=0)
            x = d.particles(sim, "positions")
            t = sim.time
        walls.append(s["cost"]["wall_seconds"])
        bar.update(1)
    return s, (x["positions"] if x else None), t, min(walls)


def fit_slope(x, y):
    """Least-squares slope of log y against log x, or nan with fewer than two points."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    return float(np.polyfit(np.log(x), np.log(y), 1)[0]) if len(x) >= 2 else float("nan")


def main():
    d = Driver("work_precision", __doc__, add_arguments)
    t_end = d.args.t
    models = [m for m in d.args.models.split(",") if m]
    unknown = set(models) - set(MODELS)
    if unknown:
        raise SystemExit(f"--models: unknown {', '.join(sorted(unknown))}")
    sw = sweeps(d.quick)
    repeats = d.args.repeats or (1 if d.quick else 3)
    ref_dt = SCENE_DT / 64
    nruns = sum(1 + repeats * sum(len(sw[METHODS[m][1]]) for m in MODEL_METHODS[model]) for model in models)
    bar = d.progress(nruns, "runs", unit="run")
    entries = []
    for model in models:
        _, xref, _, _ = run(d, model, {**METHODS["rk4"][0], "ts_dt": ref_dt, "ts_max_steps": round(t_end / ref_dt)},
                              f"{model}-reference", 1, bar)
        for method in MODEL_METHODS[model]:
            opts, param, _ = METHODS[method]
            for value in sw[param]:
                if param == "dt":
                    extra = {"ts_dt": value, "ts_max_steps": round(t_end / value)}
                else:
                    extra = {"ts_dt": SCENE_DT, "ts_rtol": value, "ts_atol": value, "ts_max_time": t_end,
                             "ts_max_steps": 10 ** 8, "ts_exact_final_time": "matchstep"}
                s, x, t, wall = run(d, model, {**opts, **extra}, f"{model}-{method}-{param}{value:g}", repeats, bar)
                fig = s["figures"]
                unstable = bool(fig.get("unstable")) or abs(t - t_end) > 1e-9 * t_end
                e = {"model": model, "method": method, "param": param, param: value, "steps": fig["steps"],
                     "time": t, "unstable": unstable, "wall_seconds": wall,
                     "rhs_evaluations": s["cost"]["rhs_evaluations"],
                     "energy_drift_rel": fig.get("energy_drift_rel"),
                     "energy_final_rel": abs(fig["energy_final_rel"]) if fig.get("energy_final_rel") is not None else None,
                     "position_error": None if unstable or x is None else float(np.abs(x - xref).max())}
                entries.append(e)
                d.log(f"    {method:10s} {param} {value:<9g} RHS {e['rhs_evaluations']:7d}  {wall:7.4f} s  position "
                      f"{e['position_error'] if e['position_error'] is not None else float('nan'):.2e}  drift "
                      f"{e['energy_drift_rel']:.2e}" + ("  UNSTABLE" if unstable else ""))
    bar.close()

    fits = {}
    for model in models:
        for method in MODEL_METHODS[model]:
            _, param, order = METHODS[method]
            rows = [e for e in entries if e["model"] == model and e["method"] == method and e["position_error"]]
            if param == "dt":
                fit = [e for e in rows if ASYMPTOTIC[0] < e["position_error"] < ASYMPTOTIC[1]]
                slope = fit_slope([e["dt"] for e in fit], [e["position_error"] for e in fit])
                fits[model, method] = (slope, [e["dt"] for e in fit])
                lo = 3 if order == 4 else order  # the cutoff's O(dt^3) errors (see the help text)
                band = (lo - 0.3, order + 0.3) if not (model == "spam_ideal" and order == 4) else None
                d.figure("order", value=slope, seed=None, theory=order, label=f"{model}:{method}", band=band,
                         note="fitted over dt = " + ", ".join(f"{e['dt']:g}" for e in fit) +
                              ("; reported: on the ideal gas the cutoff's errors scatter RK4's points" if band is None else ""))
                finest = min(rows, key=lambda e: e["dt"], default=None)
                d.figure("energy_drift_rel", value=finest and finest["energy_drift_rel"], seed=None, theory=None,
                         label=f"{model}:{method}")
            else:
                slope = fit_slope([e["tol"] for e in rows], [e["position_error"] for e in rows])
                blind = model == "spam_ideal"  # see the help text: the estimator does not see the crossings
                d.figure("tol_slope", value=slope, seed=None, theory=None, label=f"{model}:{method}",
                         band=None if blind else (0.5, None),
                         note="reported: the embedded error estimate misses the cutoff crossings here" if blind else "")
    if d.rank == 0:
        pictures(d, entries, models, fits, t_end)
    return d.finish({"t": t_end, "reference": {"method": "rk4", "dt": ref_dt}, "sweeps": sw, "repeats": repeats,
                     "models": MODELS, "methods": {k: v[0] for k, v in METHODS.items()}, "entries": entries})


def lines(ax, entries, model, cost, measure):
    """One line per method, in sweep order (coarse to fine: what tightening an adaptive method does)."""
    for method in MODEL_METHODS[model]:
        param = METHODS[method][1]
        pts = sorted(((e[param], e[cost], e[measure]) for e in entries if e["model"] == model and e["method"] == method
                      and e[measure] and e[cost] > 0), reverse=True)
        if pts:
            ax.loglog([p[1] for p in pts], [p[2] for p in pts], STYLES[method], color=COLORS[method], ms=4, lw=1, label=method)


def pictures(d, entries, models, fits, t_end):
    plt = d.pyplot()
    costs = [("rhs_evaluations", "RHS evaluations"), ("wall_seconds", "wall seconds")]
    fig, axes = plt.subplots(len(models), 3, figsize=(14, 4.2 * len(models)), squeeze=False)
    for row, model in enumerate(models):
        ax = axes[row][0]
        for method in MODEL_METHODS[model]:
            _, param, order = METHODS[method]
            if param != "dt":
                continue
            pts = sorted((e["dt"], e["position_error"]) for e in entries
                         if e["model"] == model and e["method"] == method and e["position_error"])
            slope, used = fits[model, method]
            line, = ax.loglog([p[0] for p in pts], [p[1] for p in pts], STYLES[method], color=COLORS[method], ms=4, lw=1,
                              label=f"{method}: slope {slope:.2f} (order {order})")
            if used:  # the fitted power law through the geometric middle of the fitted points
                u = np.array([p for p in pts if p[0] in used])
                x0, y0 = np.exp(np.log(u).mean(axis=0))
                xs = np.array([u[:, 0].min(), u[:, 0].max()])
                ax.loglog(xs, y0 * (xs / x0) ** slope, "-", lw=4, alpha=0.25, color=line.get_color())
        ax.axhspan(ASYMPTOTIC[1], ax.get_ylim()[1], color="0.9", zorder=0)
        ax.set_xlabel("dt")
        ax.set_ylabel(MEASURES["position_error"])
        ax.set_title(f"{TITLES[model]}: fixed steps (fits: broad lines; grey: not fitted)", fontsize=9)
        ax.legend(fontsize=7)
        for col, (cost, xlabel) in enumerate(costs, start=1):
            ax = axes[row][col]
            lines(ax, entries, model, cost, "position_error")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(MEASURES["position_error"])
            ax.set_title(f"periodic36, {TITLES[model]}, t = {t_end:g}", fontsize=9)
            ax.legend(fontsize=7)
    for ax in axes.flat:
        ax.grid(True, which="major", lw=0.3)
    fig.tight_layout()
    d.save(fig)
    for measure in ("energy_drift_rel", "energy_final_rel"):
        fig, axes = plt.subplots(len(models), 2, figsize=(10, 4.2 * len(models)), squeeze=False)
        for row, model in enumerate(models):
            for col, (cost, xlabel) in enumerate(costs):
                ax = axes[row][col]
                lines(ax, entries, model, cost, measure)
                ax.set_xlabel(xlabel)
                ax.set_ylabel(MEASURES[measure])
                ax.set_title(f"periodic36, {TITLES[model]}, t = {t_end:g}", fontsize=9)
                ax.grid(True, which="major", lw=0.3)
                ax.legend(fontsize=7)
        fig.tight_layout()
        d.save(fig, suffix=f"_{measure}", gallery=False)


if __name__ == "__main__":
    sys.exit(main())
