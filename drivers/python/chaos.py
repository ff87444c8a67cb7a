#!/usr/bin/env python3
"""chaos: the twin run of the seed's section 5 -- how fast a 1e-12 offset grows in the 36-particle gas.

share/scenes/chaos36.opts: the periodic36 gas (Lucy h = 1.5, RK4 dt = 0.05) beside a twin whose particle 0
starts 1e-12 away, both stepped in lockstep; the separation is the largest coordinate difference. The
seed: the offset "becomes macroscopic [10^0] after several hundred time steps". The seed gives no
internal energy for this test, so both choices run: e = 1/36 per particle (total internal energy 1, the
scenes' default) and e = 1 (-spam_e0 1, a sound speed six times faster).

Full: 10^4 steps each. --quick: 3,000 steps each (about a second).

Figures, for each energy, and their bands:
  chaos_steps_to_unity     the first step with separation >= 1       1 .. the run's length (it gets there)
  lyapunov_rate            slope of ln(separation) while 1e-10 < separation < 1e-2, per unit time (reported)
  energy_drift_rel         of the main run                            <= 1e-8 (e = 1/36), <= 1e-4 (e = 1: the
                           same dt at six times the sound speed)
We measure about 2,300 (e = 1/36) and 1,900 (e = 1) steps, several times the seed's "several hundred"
(stored as -spam_ref_chaos_steps_to_unity 300): reported beside it, not forced into its band.

Picture (OUT/chaos.png): the separation against the step number on a log scale for both energies, with
the fitted exponential growth, the unity line and the seed's "several hundred steps".

    /usr/bin/python3 drivers/python/chaos.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver

ENERGIES = {"e1_36": 1.0 / 36.0, "e1": 1.0}
LABEL = {"e1_36": "e = 1/36 (internal energy 1)", "e1": "e = 1 (internal energy 36)"}


def lyapunov(series):
    t, sep = np.array(series["t"]), np.array(series["twin_separation"], dtype=float)
    grow = (sep > 1e-10) & (sep < 1e-2)
    if grow.sum() < 5:
        return None, None
    slope, icpt = np.polyfit(t[grow], np.log(sep[grow]), 1)
    return float(slope), float(icpt)


def main():
    d = Driver("chaos", __doc__)
    steps = 3000 if d.quick else 10000
    summaries = {}
    for label, e0 in ENERGIES.items():
        with d.simulation("chaos36", {"ts_max_steps": steps, "spam_e0": e0}, label=label) as sim:
            s = summaries[label] = d.run(sim)
        d.figure("chaos_steps_to_unity", s, label=label, band=(1, steps),
                 note="the seed: several hundred steps" if label == "e1_36" else "")
        d.figure("lyapunov_rate", value=lyapunov(s["series"])[0], label=label, seed=None)
        d.figure("energy_drift_rel", s, label=label, band=(None, 1e-8 if label == "e1_36" else 1e-4),
                 note="" if label == "e1_36" else "RK4's truncation error at six times the sound speed, same dt")
    if d.rank == 0:
        picture(d, summaries)
    return d.finish()


def picture(d, summaries):
    plt = d.pyplot()
    fig, ax = plt.subplots(figsize=(8.5, 5))
    for (label, s), colour in zip(summaries.items(), ("tab:blue", "tab:orange")):
        ser, figs = s["series"], s["figures"]
        step, sep = np.array(ser["step"]), np.maximum(np.array(ser["twin_separation"], dtype=float), 1e-17)
        unity = figs["chaos_steps_to_unity"]
        rate, icpt = lyapunov(ser)
        text = f"{LABEL[label]}: unity after {unity:.0f} steps" if unity > 0 else f"{LABEL[label]}: not within the run"
        ax.semilogy(step, sep, lw=0.9, color=colour, label=text)
        if rate is not None:
            dt = (ser["t"][1] - ser["t"][0]) / (step[1] - step[0])
            ts = np.array([0.0, unity if unity > 0 else step[-1]]) * dt
            ax.semilogy(ts / dt, np.exp(icpt + rate * ts), ls=":", color=colour,
                        label=f"   exp({rate:.3f} t) fit")
        if unity > 0:
            ax.axvline(unity, color=colour, lw=0.6, ls="--")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.axvspan(200, 900, color="0.85", zorder=0, label='the seed: "several hundred time steps"')
    ax.set_ylim(1e-13, 1e2)
    ax.set_xlabel("time step (dt = 0.05)")
    ax.set_ylabel("twin separation (largest coordinate difference)")
    ax.set_title("36-particle gas, Lucy h = 1.5: a 1e-12 offset of one particle grows to order one", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
