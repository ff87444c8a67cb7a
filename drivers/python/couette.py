#!/usr/bin/env python3
"""couette: plane Couette flow between moving walls, the seed's section 6.2 and its figure 3.

share/scenes/couette.opts: the heat-flow channel (width 24, periodic in x, 72 + 72 wall particles 15
apart, 240 bulk smoothed particles of an ideal gas, eta = kappa = 1, Lucy h = 2, RK4 dt = 0.05) with both
walls at T = 1, the bottom one moving at -0.5 and the top one at +0.5 along x: a shear rate of 1/15.
Navier-Stokes: each wall passes 24 x eta / 15 = 1.6 units of x momentum per unit time; the seed observed
1.17 (and 1.28 with h = 1.5, couette_h15.opts), and the heat the walls extract, 2 x 0.58 = 1.17, equal to
the work they do.

Full: the scenes as they are: h = 2, 16,000 steps from the linear profiles (jittered), averages from the MSER
start after t = 200; h = 1.5, 48,000 steps, after t = 1500. --quick: h = 2 only, 6,000 steps, after t = 100.

Figures and bands (h = 2):
  wall_momentum_transfer   x momentum per unit time through each wall            0.995 .. 1.6
                           (seed 1.17, Navier-Stokes 1.6: SPAM may fall short, never exceed)
  heat_extracted_over_work heat out through the walls / their work: a steady    0.98 .. 1.02 (quick 0.97 .. 1.03)
                           state turns all the work into heat
  bulk_sigma_xy            bulk mean shear stress (Navier-Stokes 1/15)           0.03 .. 0.0667
  bulk_shear_rate          a fit of v_x(y) over 3 <= y <= 12 (reported; 1/15)
  sigma_over_eta_shear     bulk_sigma_xy / (eta x bulk_shear_rate)               0.8 .. 1.25
                           (~1: the bulk is Newtonian with the given eta; the shortfall is slip at
                           the walls)
  energy_accounting_error_rel, momentum_balance_error   the ledgers balance      <= 1e-5, <= 1e-9
  bulk_escaped             bulk particles outside the walls at the end           0
h = 1.5 (full only): wall_momentum_transfer beside the seed's 1.28               0.8 .. 1.6
                    heat_extracted_over_work (reported; ~1 once steady, after t ~ 1000-2500). At h = 1.5
                    the bulk freezes into a crystal the walls slide over (start_dependence.py): the figure
                    is friction on a crystal and depends on the start (0.86 to 1.24 over starts and seeds)

Picture (OUT/couette.png): the particles at the end coloured by v_x, walls as squares (the seed's figure
3); the time-averaged v_x(y) against the linear Navier-Stokes profile; T(y) against the Navier-Stokes
parabola of viscous heating, T = 1 + eta/(2 kappa) (1/15)^2 y (15 - y).

    /usr/bin/python3 drivers/python/couette.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver, draw_channel, escaped, fit_line, profile

WIDTH, GAP, V_WALL, ETA, KAPPA = 24.0, 15.0, 0.5, 1.0, 1.0
SHEAR = 2 * V_WALL / GAP


def main():
    d = Driver("couette", __doc__)
    quick = {"ts_max_steps": 6000, "spam_average_after": 100} if d.quick else {}
    summaries, snapshot = {}, None
    for scene in ["couette"] + ([] if d.quick else ["couette_h15"]):
        with d.simulation(scene, quick) as sim:
            s = summaries[scene] = d.run(sim)
            parts = d.particles(sim, "positions", "velocities", "types")
        label = None if scene == "couette" else "h15"
        if scene == "couette":
            snapshot = parts
            d.figure("wall_momentum_transfer", s, band=(0.995, 1.6))
            d.figure("heat_extracted", s, seed=1.17)
            d.figure("wall_work", s, seed=1.17)
            d.figure("heat_extracted_over_work", s, seed=1.0, band=(0.97, 1.03) if d.quick else (0.98, 1.02))
            sigma = d.figure("bulk_sigma_xy", s, band=(0.03, 0.0667))
            y, vx, c = profile(s, "vx")
            _, rate = fit_line(y, vx, c, 0.2 * GAP, 0.8 * GAP)
            d.figure("bulk_shear_rate", value=rate, theory=SHEAR)
            d.figure("sigma_over_eta_shear", value=sigma / (ETA * rate), theory=1.0, band=(0.8, 1.25))
            d.figure("energy_accounting_error_rel", s, band=(None, 1e-5))
            d.figure("momentum_balance_error", s, band=(None, 1e-9))
        else:
            d.figure("wall_momentum_transfer", s, label=label, band=(0.8, 1.6))
            d.figure("heat_extracted_over_work", s, label=label, seed=1.0)
        d.figure("bulk_escaped", value=escaped(parts, GAP), label=label, seed=0, band=(None, 0))
    if d.rank == 0:
        picture(d, summaries, snapshot)
    return d.finish()


def picture(d, summaries, parts):
    plt = d.pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 5.2), gridspec_kw={"width_ratios": [2.3, 0.9, 0.9]})
    left, mid, right = axes
    draw_channel(left, parts, parts["velocities"][:, 0], WIDTH, "coolwarm", -0.55, 0.55, "v_x")
    f = summaries["couette"]["figures"]
    left.set_title(f"{int((parts['types'] != 2).sum())} bulk + {int((parts['types'] == 2).sum())} wall particles, "
                   f"Lucy h = 2, walls moving at ±0.5, t = {f['time']:g}\nmomentum transfer {f['wall_momentum_transfer']:.3f} "
                   f"(seed 1.17, Navier-Stokes 1.6); heat out / work {f['heat_extracted_over_work']:.3f}", fontsize=9)
    yy = np.linspace(0, GAP, 61)
    mid.plot(-V_WALL + SHEAR * yy, yy, "k--", lw=1, label="Navier-Stokes")
    right.plot(1 + ETA / (2 * KAPPA) * SHEAR ** 2 * yy * (GAP - yy), yy, "k--", lw=1, label="Navier-Stokes")
    for (scene, s), colour in zip(summaries.items(), ("tab:blue", "tab:green")):
        name = "h = 2" if scene == "couette" else "h = 1.5"
        a, b = fit_line(*profile(s, "vx"), 0.2 * GAP, 0.8 * GAP)
        y, vx, c = profile(s, "vx", merge=2)
        mid.plot(vx, y, "o-", ms=3, lw=0.8, color=colour, label=f"{name}: v_x(y)")
        mid.plot(a + b * yy, yy, ":", color=colour, lw=1, label=f"{name}: bulk fit, {b:.4f}")
        y, T, c = profile(s, "T", merge=2)
        right.plot(T, y, "o-", ms=3, lw=0.8, color=colour, label=f"{name}: T(y)")
    mid.plot((-V_WALL, V_WALL), (0, GAP), "ks", ms=6, label="walls")
    right.plot((1, 1), (0, GAP), "ks", ms=6, label="walls")
    for ax in (mid, right):
        ax.set_ylim(left.get_ylim())
        ax.legend(fontsize=7, loc="upper left")
    mid.set_xlabel("v_x (time average)")
    mid.set_title(f"shear rate: Navier-Stokes {SHEAR:.4f}", fontsize=9)
    right.set_xlabel("temperature (time average)")
    right.set_title("viscous heating", fontsize=9)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
