#!/usr/bin/env python3
"""isomorph: the SPAM/MD isomorphism of the seed's section 5 -- identical trajectories.

share/scenes/isomorph.opts: the 36-particle periodic lattice as an isentropic SPAM fluid, P = rho^2/(2 m^2),
so that P/rho^2 is the same constant for every particle, beside molecular dynamics of the same particles
under the pair potential phi = w (Lucy, h = 1.5), both RK4 dt = 0.05. The library runs the MD twin in
lockstep and records the largest coordinate difference every step. This driver also runs the two as
separate Simulations from Python (-spam_model md -spam_potential kernel for the second) and compares
their positions particle by particle, id by id.

Full: 2,000 steps. --quick: 500 steps (under a second).

Figures and bands:
  isomorph_max_position_diff      largest difference over the first 200 steps     <= 1e-10 (seed: identical)
  isomorph_max_position_diff_run  over the whole run                              <= 1e-6 (-spam_twin_tol)
  isomorph_steps_within_tol       steps before the difference first exceeds 1e-6  the whole run
  python_max_position_diff        the same from the two Python-side Simulations   <= 1e-10
  energy_drift_rel                of the SPAM run                                 <= 1e-4 (RK4's error;
                                  the sound speed is ~4x that of periodic36 at the same dt)

Picture (OUT/isomorph.png): the paths of a few particles, SPAM as lines and MD as dots; the difference
against the step number.

    /usr/bin/python3 drivers/python/isomorph.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver

MD = {"spam_twin": "none", "spam_model": "md", "spam_potential": "kernel", "spam_potential_eps": 1}
EVERY = 5


def main():
    d = Driver("isomorph", __doc__)
    steps = 500 if d.quick else 2000
    with d.simulation("isomorph", {"ts_max_steps": steps}) as sim:
        s = d.run(sim)
    d.figure("isomorph_max_position_diff", s, band=(None, 1e-10))
    d.figure("isomorph_max_position_diff_run", s, band=(None, 1e-6))
    d.figure("isomorph_steps_within_tol", s, band=(steps, None))
    d.figure("energy_drift_rel", s, band=(None, 1e-4),
             note="RK4's error: this gas's sound speed is ~4x periodic36's at the same dt")

    # the same pair as two independent simulations, stepped alternately from Python
    frames = {"spam": [], "md": []}
    sims = {"spam": d.simulation("isomorph", {"ts_max_steps": steps, "spam_twin": "none"}, label="spam"),
            "md": d.simulation("isomorph", dict(MD, ts_max_steps=steps), label="md")}
    bar = d.progress(steps, "spam | md")
    for k in range(0, steps + 1, EVERY):
        for name, sm in sims.items():
            if k:
                sm.step(EVERY)
            frames[name].append(d.particles(sm, "positions"))
        bar.update(EVERY if k else 0)
    bar.close()
    for name, sm in sims.items():
        d.run(sm, label=name)  # nothing left to step: the figures and the summary
        sm.close()
    diff = None
    if d.rank == 0:
        paths = {n: np.array([f["positions"] for f in fr]) for n, fr in frames.items()}
        diff = np.abs(paths["spam"] - paths["md"]).max(axis=(1, 2))
    d.figure("python_max_position_diff", value=float(diff.max()) if diff is not None else None, seed=0, band=(None, 1e-10))
    if d.rank == 0:
        picture(d, s, paths, diff)
    return d.finish()


def picture(d, s, paths, diff):
    plt = d.pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [1, 1.3]})
    chosen = [0, 7, 14, 21, 28, 35]
    for c, p in enumerate(chosen):
        colour = f"C{c}"
        left.plot(paths["spam"][:, p, 0], paths["spam"][:, p, 1], lw=1.0, color=colour)
        left.plot(paths["md"][::4, p, 0], paths["md"][::4, p, 1], ".", ms=3.5, color="k")
        left.plot(*paths["spam"][0, p], "o", ms=6, mfc="none", color=colour)
    left.plot([], [], "-", color="C0", label="SPAM, isentropic gas")
    left.plot([], [], ".", color="k", label="MD, phi = w (every 20th step)")
    left.add_patch(plt.Rectangle((0, 0), 6, 6, fill=False, lw=1.0, ls="--", color="0.5"))
    left.set_aspect("equal")
    left.set_title(f"six of the 36 particles over {len(diff) * EVERY - EVERY} steps (paths unwrapped; box dashed)", fontsize=9)
    left.legend(fontsize=8, loc="upper right")

    floor = 1e-18
    ser = s["series"]
    right.semilogy(ser["step"], np.maximum(np.array(ser["twin_separation"], dtype=float), floor), lw=1.2,
                   label="library twin, every step")
    right.semilogy(np.arange(len(diff)) * EVERY, np.maximum(diff, floor), ".", ms=3,
                   label=f"two Python Simulations, every {EVERY} steps")
    right.axhline(1e-10, color="tab:red", lw=0.8, ls="--", label="band: 1e-10")
    right.set_ylim(floor / 3, 1e-2)
    biggest = max(float(np.max(ser["twin_separation"])), float(diff.max()))
    right.set_title("largest coordinate difference SPAM - MD: " +
                    ("exactly 0 at every step (plotted at 1e-18)" if biggest == 0 else f"at most {biggest:.2g}"), fontsize=9)
    right.set_xlabel("time step (dt = 0.05)")
    right.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
