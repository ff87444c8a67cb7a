#!/usr/bin/env python3
"""ensembles: each time-averaged scene run from K independent starts (-spam_ensemble K), for error bars that
cover what another start would give.

A within-run error bar (the statistics module's: MSER start, blocking, integrated autocorrelation time) says
how well one run pins down its own long-time average. Whether a second start reaches the same average is
another question: the channel scenes freeze into long-lived bulk structures (layers, lattices, see
start_dependence.py) that differ from start to start. Each scene here runs K starts, seeds -spam_seed + m
(the seed draws the initial velocities and the channel's jitter), on as many groups of ranks as there are,
and reports for each headline figure f:
  f_ensemble_mean    the mean over the starts
  f_ensemble_err     its standard error from the scatter between starts: the error bar to quote
  f_within_err       the error the members' own within-run errors predict for the same mean
  f_ensemble_chi2    the members' scatter about the mean in units of their own errors (reduced):
                     ~1 when the within-run errors cover the start-to-start spread, >> 1 when not

Full: K = 8 starts of each scene file as it is (periodic36 10^4 steps; heatflow, heatflow_cusp 12,000;
couette, couette_h15 16,000). --quick: K = 3, periodic36, heatflow and couette, shorter runs (~20 s).

Bands (on the ensemble means; the same as the single-run drivers'):
  periodic36  internal_energy_rms_rel 0.01 .. 0.06 (seed ~3 %), energy_drift_rel <= 1e-8
  heatflow    heat_flux 0.09 .. 0.16 (seed 0.128, Fourier 0.16)
  heatflow_cusp heat_flux 0.01 .. 0.08 (seed 0.06)
  couette     wall_momentum_transfer 0.995 .. 1.6 (seed 1.17, Navier-Stokes 1.6),
              heat_extracted_over_work 0.98 .. 1.02 (quick: 0.9 .. 1.1)
  couette_h15 wall_momentum_transfer 0.8 .. 1.6 (seed 1.28)
  and no member stopped as unstable. The ensemble errors and chi2 are reported, not checked: they are
  what this driver measures.

Outputs: OUT/ensembles.json (every ensemble figure, the members' values), OUT/ensembles-SCENE.summary.json,
and the picture OUT/ensembles.png: each headline figure's members with their within-run error bars, beside
the ensemble mean with its between-start error and the seed's value.

    /usr/bin/python3 drivers/python/ensembles.py [--quick] [--members K]
    mpiexec -n 2 /usr/bin/python3 drivers/python/ensembles.py        # two members at a time
"""
import sys

import numpy as np

from _common import Driver

FULL = ["periodic36", "heatflow", "heatflow_cusp", "couette", "couette_h15"]
QUICK = {"periodic36": {"ts_max_steps": 2000}, "heatflow": {"ts_max_steps": 3000, "spam_average_after": 50},
         "couette": {"ts_max_steps": 3000, "spam_average_after": 50}}
BANDS = {
    ("periodic36", "internal_energy_rms_rel"): (0.01, 0.06),
    ("periodic36", "energy_drift_rel"): (None, 1e-8),
    ("heatflow", "heat_flux"): (0.09, 0.16),
    ("heatflow_cusp", "heat_flux"): (0.01, 0.08),
    ("couette", "wall_momentum_transfer"): (0.995, 1.6),
    ("couette", "heat_extracted_over_work"): (0.98, 1.02),
    ("couette_h15", "wall_momentum_transfer"): (0.8, 1.6),
}
QUICK_BANDS = {("couette", "heat_extracted_over_work"): (0.9, 1.1), ("heatflow", "heat_flux"): (0.05, 0.16)}


def arguments(p):
    p.add_argument("--members", type=int, default=None, help="starts per scene (default: 8; --quick 3)")


def _g(v):
    """A figure that may be missing (None: JSON null, e.g. a chi2 with a zero member error) as text."""
    return "-" if v is None else f"{v:.3g}"


def bases(summary):
    """The headline figures an ensemble has statistics of, in the scene's order."""
    return [h[: -len("_ensemble_mean")] for h in summary["headline"] if h.endswith("_ensemble_mean")]


def main():
    d = Driver("ensembles", __doc__, arguments)
    K = d.args.members or (3 if d.quick else 8)
    scenes = list(QUICK) if d.quick else FULL
    results, rows = {}, []
    for scene in scenes:
        opts = dict(QUICK.get(scene, {}) if d.quick else {})
        opts["spam_ensemble"] = K
        with d.simulation(scene, opts) as sim:
            s = d.solve(sim)
        f = s["figures"]
        results[scene] = s
        d.figure("ensemble_unstable_members", s, label=scene, seed=0, band=(None, 0))
        for b in bases(s):
            band = (QUICK_BANDS.get((scene, b)) if d.quick else None) or BANDS.get((scene, b))
            mean, err = f[f"{b}_ensemble_mean"], f[f"{b}_ensemble_err"]
            within, chi2 = f.get(f"{b}_within_err"), f.get(f"{b}_ensemble_chi2")
            d.figure(f"{b}_ensemble_mean", s, label=scene, band=band,
                     note=f"+- {err:.2g} between starts" + (f", +- {within:.2g} within runs, chi2 {_g(chi2)}" if within is not None else ""))
            d.figure(f"{b}_ensemble_err", s, label=scene)
            if within is not None:
                d.figure(f"{b}_within_err", s, label=scene)
                d.figure(f"{b}_ensemble_chi2", s, label=scene)
            rows.append((scene, b, mean, err, within, chi2, s.get("reference", {}).get(f"{b}_ensemble_mean")))
    d.log("\nscene          figure                        mean +- between starts   within runs   chi2    seed")
    for scene, b, mean, err, within, chi2, seed in rows:
        w = f"{within:11.3g}" if within is not None else "          -"
        c = f"{_g(chi2):>7s}"
        d.log(f"{scene:14s} {b:28s} {mean:12.6g} +- {err:<9.3g} {w}   {c}   {seed if seed is not None else '-'}")
    if d.rank == 0:
        picture(d, results)
    return d.finish({"members": K})


def picture(d, results):
    plt = d.pyplot()
    panels = [(scene, b) for scene, s in results.items() for b in bases(s)
              if f"{b}_err_members" in s["figures"] and not b.startswith("energy_")]
    fig, axes = plt.subplots(1, len(panels), figsize=(2.6 * len(panels), 4.2), squeeze=False)
    for ax, (scene, b) in zip(axes[0], panels):
        f = results[scene]["figures"]
        x, e = np.array(f[f"{b}_members"]), np.array(f[f"{b}_err_members"])
        m = np.arange(len(x))
        ax.errorbar(m, x, yerr=e, fmt="o", ms=3, color="tab:blue", label="starts (within-run error)")
        ax.errorbar([len(x) + 1], [f[f"{b}_ensemble_mean"]], yerr=[f[f"{b}_ensemble_err"]], fmt="s", color="k",
                    capsize=4, label="mean (between-start error)")
        seed = results[scene].get("reference", {}).get(f"{b}_ensemble_mean")
        if seed is not None:
            ax.axhline(seed, color="tab:red", ls="--", lw=1, label="seed paper")
        ax.set_title(f"{scene}\n{b}\nchi2 {_g(f.get(f'{b}_ensemble_chi2'))}", fontsize=8)
        ax.set_xticks(list(m) + [len(x) + 1], [str(int(s)) for s in f["ensemble_seeds"]] + ["mean"], fontsize=6)
        ax.set_xlabel("seed", fontsize=7)
        ax.tick_params(labelsize=7)
    axes[0][0].legend(fontsize=6, loc="best")
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
