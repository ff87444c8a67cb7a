#!/usr/bin/env python3
"""periodic36: the isolated 36-particle periodic ideal gas of the seed's section 5 (its figure 2).

A 6x6 square lattice in a periodic 6x6 box, Lucy's weight function with h = 1.5 and h = 2.5 (the range of
the seed's figure 2), ideal gas P = rho e, inviscid, RK4 dt = 0.05; kinetic energy 1, internal energy 1
(share/scenes/periodic36.opts and periodic36_h25.opts). The seed: the total energy is constant and the
internal energy fluctuates by ~3% with no drift over 10^4 steps.

Full: 10^4 steps for each range. --quick: 2,000 steps for each (a second or two).

Figures, for each range, and their bands:
  energy_drift_rel           max |E(t) - E(0)| / E(0)                        <= 1e-8
  momentum_max               max |P(t)|                                      <= 1e-12
  internal_energy_rms_rel    rms / mean of the internal energy after t = 10  0.01 .. 0.06 (seed ~0.03)
  internal_energy_drift_rel  a linear fit's change over the run / mean       -0.1 .. 0.1 (seed: no drift;
                             a short run's fit wanders by a few percent)

Picture (OUT/periodic36.png): the h = 2.5 particles at the end of the run in the periodic box, with their
recent paths and the range h around one particle (the seed's figure 2); the energies against time for
h = 1.5; the relative energy error of both runs.

    /usr/bin/python3 drivers/python/periodic36.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver

RANGES = {"periodic36": 1.5, "periodic36_h25": 2.5}


def main():
    d = Driver("periodic36", __doc__)
    steps = 2000 if d.quick else 10000
    summaries, paths = {}, {}
    for scene in RANGES:
        with d.simulation(scene, {"ts_max_steps": steps}) as sim:
            frames = []
            summaries[scene] = d.run(sim, sample=lambda s: frames.append(d.particles(s, "positions")), every=10)
        paths[scene] = np.array([f["positions"] for f in frames]) if d.rank == 0 else None
        s = summaries[scene]
        d.figure("energy_drift_rel", s, label=scene, band=(None, 1e-8))
        d.figure("momentum_max", s, label=scene, band=(None, 1e-12))
        d.figure("internal_energy_rms_rel", s, label=scene, band=(0.01, 0.06))
        d.figure("internal_energy_drift_rel", s, label=scene, band=(-0.1, 0.1))
    if d.rank == 0:
        picture(d, summaries, paths)
    return d.finish()


def picture(d, summaries, paths):
    plt = d.pyplot()
    fig = plt.figure(figsize=(12.5, 5.6))
    grid = fig.add_gridspec(2, 2, width_ratios=[1, 1.4], height_ratios=[2.2, 1], wspace=0.18, hspace=0.3,
                            left=0.04, right=0.98, top=0.9, bottom=0.09)
    box, h = 6.0, RANGES["periodic36_h25"]

    ax = fig.add_subplot(grid[:, 0])
    xy = paths["periodic36_h25"]                    # (frames, 36, 2), unwrapped
    shift = np.floor(xy[-1] / box) * box            # fold each particle's final position into the box
    tail = xy[-13:] - shift
    last = xy[-1] - shift
    centre = int(np.argmin(np.sum((last - box / 2) ** 2, axis=1)))
    neighbours = 0
    for ix in (-1, 0, 1):                           # periodic images, clipped by the axes
        for iy in (-1, 0, 1):
            off = np.array([ix, iy]) * box
            for p in range(last.shape[0]):
                ax.plot(tail[:, p, 0] + off[0], tail[:, p, 1] + off[1], lw=0.6, color="0.6")
            rel = last + off - last[centre]
            near = np.hypot(rel[:, 0], rel[:, 1]) < h
            neighbours = neighbours + int(near.sum()) - (ix == 0 and iy == 0)
            ax.scatter(*(last + off).T, s=36, c=np.where(near, "tab:orange", "k"), zorder=3)
    ax.add_patch(plt.Circle(last[centre], h, fill=False, ls="--", color="tab:orange"))
    ax.scatter(*last[centre], s=60, color="tab:red", zorder=4)
    ax.add_patch(plt.Rectangle((0, 0), box, box, fill=False, lw=1.2))
    ax.set_xlim(-0.4, box + 0.4)
    ax.set_ylim(-0.4, box + 0.4)
    ax.set_aspect("equal")
    t_end = summaries["periodic36_h25"]["figures"]["time"]
    ax.set_title(f"36 particles in the periodic box, Lucy h = {h}, t = {t_end:g}\npaths over the last "
                 f"{10 * summaries['periodic36_h25']['figures']['dt'] * (len(tail) - 1):g} time units; orange: the red one's {neighbours} neighbours within h", fontsize=9)

    top = fig.add_subplot(grid[0, 1])
    s = summaries["periodic36"]
    t = s["series"]["t"]
    for key in ("kinetic", "internal", "total"):
        top.plot(t, s["series"][key], lw=1.2 if key == "total" else 0.8, color="k" if key == "total" else None, label=key)
    f = s["figures"]
    top.set_title(f"h = 1.5: internal-energy fluctuation {100 * f['internal_energy_rms_rel']:.1f}% (seed ~3%), "
                  f"fitted drift {100 * f['internal_energy_drift_rel']:+.1f}%", fontsize=9)
    top.set_ylabel("energy")
    top.legend(fontsize=8, loc="center right")

    bottom = fig.add_subplot(grid[1, 1], sharex=top)
    for scene, hh in RANGES.items():
        ser = summaries[scene]["series"]
        e0 = ser["total"][0]
        bottom.semilogy(ser["t"], np.abs(np.array(ser["total"]) - e0) / abs(e0) + 1e-17, lw=0.7,
                        label=f"h = {hh}: drift {summaries[scene]['figures']['energy_drift_rel']:.1e}")
    bottom.set_ylabel("|E - E(0)| / E(0)")
    bottom.set_xlabel("time")
    bottom.legend(fontsize=8, loc="lower right")
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
