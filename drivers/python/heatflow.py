#!/usr/bin/env python3
"""heatflow: Fourier heat flow between two walls, the seed's section 6.2 (the geometry of its figure 3).

share/scenes/heatflow.opts: a channel 24 wide, periodic in x, between rows of 72 fixed wall particles at
y = 0 (T = 1.05) and y = 15 (T = 0.95); 240 bulk smoothed particles of an ideal gas (P = rho e, e = kT/m,
unit heat capacity), eta = kappa = 1, Lucy h = 2, RK4 dt = 0.05. Fourier: 24 x 0.1 / 15 = 0.16; the seed
observed 0.128 (and 0.06 with the cusp weight function, heatflow_cusp.opts).

Full: the scenes as they are, 12,000 steps from rest, averaged after t = 200; Lucy and cusp.
--quick: Lucy only, 4,000 steps from the linear conduction profile (-spam_channel_start linear), averaged
after t = 50 (a few seconds). Its heat flux lands within 1% of the full run's, so the flux bands are the
same; only the steady-state check is looser.

Figures and bands:
  heat_flux                  mean of the heat the walls give and take, per unit time   0.09 .. 0.16
                             (seed 0.128, Fourier 0.16; we get 0.103 and 0.109 +- 0.0045 over
                             seeds 1-5: the band runs from that mean - 4 sd up to Fourier, as the
                             C test heatflow does; SPAM may fall short, never exceed)
  heat_imbalance_rel         (heat into both walls) / heat flux: the steady state      -0.05 .. 0.05
                             (quick: -0.4 .. 0.4, the bulk still settles; we see ~0.3)
  energy_accounting_error_rel  bulk energy change - (wall work - heat out), relative     <= 1e-5
  bulk_escaped               bulk particles outside the walls at the end               0
  bulk_T_gradient            a fit of T(y) over 3 <= y <= 12 (reported; Fourier -0.1/15)
  flux_over_bulk_fourier     heat flux / (kappa x |bulk gradient| x width)             0.8 .. 1.25
                             (~1: the bulk conducts as Fourier says; the shortfall is a
                             temperature jump at the walls, the seed's "surface effect")
  cusp: heat_flux            (full only) reported beside the seed's 0.06              0.005 .. 0.16
  cusp: cusp_over_lucy       cusp flux / Lucy flux (the seed: "much worse", 0.47)     <= 0.6

Picture (OUT/heatflow.png): the particles at the end coloured by temperature, walls as squares (the
seed's figure 3); the time-averaged T(y) against the linear continuum solution between the walls.

    /usr/bin/python3 drivers/python/heatflow.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver, draw_channel, escaped, fit_line, profile

WIDTH, GAP, T_WALL = 24.0, 15.0, (1.05, 0.95)
FOURIER = WIDTH * (T_WALL[0] - T_WALL[1]) / GAP


def main():
    d = Driver("heatflow", __doc__)
    quick = {"ts_max_steps": 4000, "spam_channel_start": "linear", "spam_average_after": 50} if d.quick else {}
    summaries, snapshot = {}, None
    for scene in ["heatflow"] + ([] if d.quick else ["heatflow_cusp"]):
        with d.simulation(scene, quick) as sim:
            s = summaries[scene] = d.run(sim)
            parts = d.particles(sim, "positions", "internal_energy", "types")
            if scene == "heatflow":
                snapshot = parts
        label = None if scene == "heatflow" else "cusp"
        flux = d.figure("heat_flux", s, label=label, band=(0.09, 0.16) if scene == "heatflow" else (0.005, 0.16))
        if scene == "heatflow":
            d.figure("heat_imbalance_rel", value=s["figures"]["heat_imbalance"] / flux,
                     band=(-0.4, 0.4) if d.quick else (-0.05, 0.05),
                     note="quick: t = 50..200 after a linear start, the bulk still settles" if d.quick else "")
            d.figure("energy_accounting_error_rel", s, band=(None, 1e-5))
        y, T, c = profile(s, "T")
        _, slope = fit_line(y, T, c, 0.2 * GAP, 0.8 * GAP)
        d.figure("bulk_escaped", value=escaped(parts, GAP), label=label, seed=0, band=(None, 0))
        d.figure("bulk_T_gradient", value=slope, label=label, theory=-(T_WALL[0] - T_WALL[1]) / GAP)
        kappa = float(sim_option(s, "spam_kappa", 1.0))
        d.figure("flux_over_bulk_fourier", value=flux / (kappa * abs(slope) * WIDTH), label=label,
                 band=(0.8, 1.25) if scene == "heatflow" else None)
    if "heatflow_cusp" in summaries:
        d.figure("cusp_over_lucy", label="cusp", value=summaries["heatflow_cusp"]["figures"]["heat_flux"]
                 / summaries["heatflow"]["figures"]["heat_flux"], seed=0.06 / 0.128, band=(None, 0.6))
    if d.rank == 0:
        picture(d, summaries, snapshot)
    return d.finish()


def sim_option(summary, name, default):
    v = summary.get("options", {}).get(name)
    return default if v in (None, True) else v


def picture(d, summaries, parts):
    plt = d.pyplot()
    fig, (left, right, flux) = plt.subplots(1, 3, figsize=(15.5, 5.2), gridspec_kw={"width_ratios": [2.3, 1, 1]})
    mass = float(sim_option(summaries["heatflow"], "spam_mass", 1.0))
    T = mass * parts["internal_energy"]  # e = kT/m
    draw_channel(left, parts, T, WIDTH, "coolwarm", 0.93, 1.07, "temperature kT = m e")
    f = summaries["heatflow"]["figures"]
    left.set_title(f"{int((parts['types'] != 2).sum())} bulk + {int((parts['types'] == 2).sum())} wall particles, "
                   f"Lucy h = 2, walls at T = 1.05 and 0.95, t = {f['time']:g}\nheat flux {f['heat_flux']:.3f} ± {f['heat_flux_err']:.3f} "
                   f"(seed 0.128, Fourier {FOURIER:.2f})", fontsize=9)

    yy = np.linspace(0, GAP, 2)
    right.plot(T_WALL[0] + (T_WALL[1] - T_WALL[0]) * yy / GAP, yy, "k--", lw=1, label="continuum (Fourier)")
    for (scene, s), colour in zip(summaries.items(), ("tab:red", "tab:purple")):
        a, b = fit_line(*profile(s, "T"), 0.2 * GAP, 0.8 * GAP)
        y, Tp, c = profile(s, "T", merge=2)
        name = "Lucy" if scene == "heatflow" else "cusp"
        right.plot(Tp, y, "o-", ms=3, lw=0.8, color=colour, label=f"{name}: T(y), flux {s['figures']['heat_flux']:.3f}")
        right.plot(a + b * yy, yy, ":", color=colour, lw=1, label=f"{name}: bulk fit, dT/dy = {b:.4f}")
    right.plot(T_WALL, (0, GAP), "ks", ms=6, label="walls")
    right.set_ylim(left.get_ylim())
    right.set_xlabel("temperature (time average)")
    right.set_ylabel("y")
    right.set_title(f"dT/dy: Fourier {-(T_WALL[0] - T_WALL[1]) / GAP:.4f}", fontsize=9)
    right.legend(fontsize=7, loc="upper right")

    for (scene, s), colour in zip(summaries.items(), ("tab:red", "tab:purple")):
        w = s.get("wall_series")
        if not w:
            continue
        t = np.array(w["t"])
        q = 0.5 * (np.array(w["heat_top"]) - np.array(w["heat_bottom"]))
        name = "Lucy" if scene == "heatflow" else "cusp"
        flux.plot(t, q, color=colour, lw=1, label=f"{name}: heat through the channel")
        t0 = s["figures"]["average_from_time"]
        k0 = int(np.searchsorted(t, t0))
        flux.plot(t[k0:], q[k0] + s["figures"]["heat_flux"] * (t[k0:] - t[k0]), ":", color="k", lw=0.8)
    t = np.array(summaries["heatflow"]["wall_series"]["t"]) if summaries["heatflow"].get("wall_series") else np.array([0, 1])
    flux.plot(t, FOURIER * t, "k--", lw=1, label=f"Fourier, {FOURIER:.2f} per unit time")
    flux.plot(t, 0.128 * t, "--", color="0.5", lw=1, label="the seed's 0.128")
    flux.axvline(summaries["heatflow"]["figures"]["average_from_time"], color="0.7", lw=0.6)
    flux.set_xlabel("time")
    flux.set_title("heat through the walls, (top in - bottom out) / 2;\ndotted: the averaged rate from the grey line on", fontsize=9)
    flux.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
