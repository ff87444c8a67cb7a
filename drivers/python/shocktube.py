#!/usr/bin/env python3
"""shocktube: Sod's shock tube with Monaghan's artificial viscosity against the exact Riemann solution.

share/scenes/shocktube.opts (-spam_scene tube): a periodic box of length 2 holding two mirrored Sod problems,
(rho, P, v) = (1, 1, 0) in the middle half and (0.125, 0.1, 0) outside, gamma-law gas with gamma = 1.4
(-spam_eos gamma), equal masses (spacings 1/N and 8/N for N particles in the dense half), Lucy's weight
function with h = 2.5 sparse spacings = 20/N (one h for all particles: the sparse side needs about two of its
spacings to have neighbours), Monaghan's viscosity alpha = beta = 0.5 (his alpha = 1, beta = 2 for a
smoothing length h/2), RK4 with dt = 0.04 h, to t = 0.2. Both tubes are folded onto x' in [0, 1] (diaphragm
at 0.5; velocities of the mirrored tube reversed) and compared with Toro's exact solution (riemann.py).

L1 errors: the integral over the tube of |q - q_exact|, as the particle sum (1/2) sum_i (m / rho_i) |q_i -
q_exact(x'_i)| over both tubes, for q = rho (SPH sum), v and P = (gamma - 1) rho e.

Full: N = 200, 400, 800, 1600, 3200 (~10 s). --quick: N = 200 and 400 (~1 s). Both: one run at N = 200
without viscosity.

Figures and bands (measured L1(rho) = 0.028, 0.016, 0.0081, 0.0041, 0.0022 for N = 200 ... 3200, ~6.4 / N;
the L1 bands allow 1.6x that):
  N:l1_rho, N:l1_p      L1 density and pressure errors                  <= 10 / N
  N:l1_v                L1 velocity error (the spread shock dominates)  <= 25 / N
  N:energy_drift_rel    RK4 alone: the viscous pair terms conserve E    <= 1e-6 (we see ~1e-8)
  N:time                the final time                                  0.2
  order_rho, order_v, order_p  fitted -d log L1 / d log N over all N    0.5 .. 1.5 (shocks and contacts
                        limit any scheme to first order; we see 0.84 from N = 200, 400 and 0.93 over
                        200 ... 3200: the error falls with N)
  u_star, p_star, rho_star_left, rho_star_right   medians over x' in [0.55, 0.78] (u, P), [0.55, 0.62] and
                        [0.75, 0.80] (rho) at the largest N, beside Toro's 0.92745, 0.30313, 0.42632,
                        0.26557: within 2, 5, 3, 6 % at N = 400 (quick; we see +1.0, -3.1, -1.8, -4.3 %)
                        and within 1, 1, 1, 1.5 % at N = 3200 (+0.09, -0.1, -0.07, +0.2 %)
  shock_position        where v falls through u*/2 past the contact, beside 0.85043: within 0.025 at
                        N = 400 (we see +0.017: the shock is spread ahead over ~h), 0.005 at N = 3200
                        (+0.0015)
  noav_over_av_ringing  rms of v - u* between contact and shock (x' 0.70 .. 0.82) without viscosity over
                        that with, N = 200: >= 3 (we see 6.5; at N = 400 the run without viscosity
                        becomes unstable: particles interpenetrate at the shock)
  noav_over_av_l1_rho   the same for L1(rho), reported: ~1, the smoothing over h dominates it

Picture (OUT/shocktube.png): density, velocity and pressure of every particle of the largest N (both tubes
folded) on the exact profiles, with the N = 200 run without viscosity; the L1 errors against N with the
fitted slopes.

    /usr/bin/python3 drivers/python/shocktube.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver
from riemann import RiemannProblem

T_END = 0.2
H_SPARSE = 2.5  # h in sparse spacings
DT_H = 0.04     # dt / h


def tube_options(n, length=2.0, ratio=8, artvisc=True):
    """Options of one run: h and dt scaled with the resolution, steps to T_END."""
    h = H_SPARSE * (0.5 * length) / (n / ratio)
    steps = int(round(T_END / (DT_H * h)))
    opts = {"spam_tube_n": n, "spam_h": repr(h), "ts_dt": repr(T_END / steps), "ts_max_steps": steps}
    if not artvisc:
        opts.update({"spam_artvisc_alpha": 0, "spam_artvisc_beta": 0})
    return opts


def fold(parts, length, gamma, mass):
    """Both mirrored tubes on x' in [0, L/2] (diaphragm at L/4): x', v, rho, P and particle volumes."""
    x = np.mod(parts["positions"][:, 0], length)
    v = parts["velocities"][:, 0]
    right = x >= 0.5 * length
    xp = np.where(right, x - 0.5 * length, 0.5 * length - x)
    vp = np.where(right, v, -v)
    rho = parts["density"]
    p = (gamma - 1.0) * rho * parts["internal_energy"]
    order = np.argsort(xp)
    return {"x": xp[order], "v": vp[order], "rho": rho[order], "p": p[order], "vol": (mass / rho)[order]}


def l1_errors(f, rp, t, x0):
    rho, v, p = rp.profile(f["x"], t, x0)
    return {q: 0.5 * float(np.sum(f["vol"] * np.abs(f[q] - e))) for q, e in (("rho", rho), ("v", v), ("p", p))}


def median_in(f, q, lo, hi):
    m = (f["x"] >= lo) & (f["x"] <= hi)
    return float(np.median(f[q][m])) if m.any() else float("nan")


def shock_position(f, u_star, contact):
    """First x' past the contact where v falls below u*/2 (linear interpolation between particles)."""
    x, v = f["x"], f["v"]
    idx = np.nonzero((x > contact) & (v < 0.5 * u_star))[0]
    if not len(idx) or idx[0] == 0:
        return float("nan")
    k = idx[0]
    return float(x[k - 1] + (x[k] - x[k - 1]) * (v[k - 1] - 0.5 * u_star) / (v[k - 1] - v[k]))


def main():
    d = Driver("shocktube", __doc__)
    sizes = [200, 400] if d.quick else [200, 400, 800, 1600, 3200]
    results, folded = {}, {}
    rp = None
    for n in sizes + ["noav"]:
        label = f"N{n}" if n != "noav" else "noav_N200"
        with d.simulation("shocktube", tube_options(200 if n == "noav" else n, artvisc=n != "noav"), label=label) as sim:
            s = d.run(sim)
            parts = d.particles(sim, "positions", "velocities", "internal_energy", "density")
            gamma = float(sim.option("spam_eos_gamma_gamma"))
            length = float(sim.option("spam_tube_length"))
            left = [float(a) for a in sim.option("spam_tube_left").split(",")]
            right = [float(a) for a in sim.option("spam_tube_right").split(",")]
            nn = int(sim.option("spam_tube_n"))
            t = sim.time
        if d.rank != 0:
            continue
        if rp is None:
            rp = RiemannProblem((left[0], 0.0, left[1]), (right[0], 0.0, right[1]), gamma=gamma)
            waves = rp.waves()
            reach = T_END * max(abs(waves.get("left_head", waves.get("left_shock"))), abs(waves.get("right_shock", waves.get("right_head"))))
            if reach >= 0.25 * length:
                d.log(f"  WARNING: by t = {T_END} a wave has travelled {reach:.3g}, past the mirror planes at L/4 = {0.25 * length:g}")
        mass = left[0] * length / (2 * nn)
        f = folded[label] = fold(parts, length, gamma, mass)
        err = results[label] = l1_errors(f, rp, t, 0.25 * length)
        err["time"] = t
        if n == "noav":
            continue
        d.figure("l1_rho", value=err["rho"], label=label, band=(None, 10.0 / n), theory=0.0)
        d.figure("l1_v", value=err["v"], label=label, band=(None, 25.0 / n), theory=0.0)
        d.figure("l1_p", value=err["p"], label=label, band=(None, 10.0 / n), theory=0.0)
        d.figure("energy_drift_rel", s, label=label, band=(None, 1e-6))
        d.figure("time", value=t, label=label, band=(T_END - 1e-9, T_END + 1e-9), theory=T_END)

    fits = {}
    if d.rank == 0:
        ns = np.array(sizes, dtype=float)
        for q in ("rho", "v", "p"):
            e = np.array([results[f"N{n}"][q] for n in sizes])
            slope, icpt = np.polyfit(np.log(ns), np.log(e), 1)
            fits[q] = (float(-slope), float(np.exp(icpt)))
            d.figure(f"order_{q}", value=-slope, band=(0.5, 1.5), theory=1.0,
                     note="fitted over N = " + ", ".join(str(n) for n in sizes) if q == "rho" else "")
        f = folded[f"N{sizes[-1]}"]
        tag = f"N{sizes[-1]}"
        # relative bands of u*, p*, rho*L, rho*R and the shock's band: at N = 400 (quick) we measure +1.0%,
        # -3.1%, -1.8%, -4.3% and +0.017; at N = 3200 +0.09%, -0.1%, -0.07%, +0.2% and +0.0015
        bands = (0.02, 0.05, 0.03, 0.06, 0.025) if d.quick else (0.01, 0.01, 0.01, 0.015, 0.005)
        star = (("u_star", "v", 0.55, 0.78, rp.u_star), ("p_star", "p", 0.55, 0.78, rp.p_star),
                ("rho_star_left", "rho", 0.55, 0.62, rp.rho_star_l), ("rho_star_right", "rho", 0.75, 0.80, rp.rho_star_r))
        for (name, q, lo, hi, exact), b in zip(star, bands):
            d.figure(name, value=median_in(f, q, lo, hi), label=tag, theory=exact, band=((1 - b) * exact, (1 + b) * exact))
        x_shock = 0.25 * length + T_END * rp.waves()["right_shock"]
        d.figure("shock_position", value=shock_position(f, rp.u_star, 0.25 * length + T_END * rp.u_star), label=tag,
                 theory=x_shock, band=(x_shock - bands[4], x_shock + bands[4]))
        ring = {k: float(np.sqrt(np.mean((folded[k]["v"][(folded[k]["x"] >= 0.70) & (folded[k]["x"] <= 0.82)] - rp.u_star) ** 2)))
                for k in ("N200", "noav_N200")}
        results["noav_N200"]["v_ringing"], results["N200"]["v_ringing"] = ring["noav_N200"], ring["N200"]
        d.figure("noav_over_av_ringing", value=ring["noav_N200"] / ring["N200"], band=(3.0, None),
                 note="N = 200: rms of v - u* between contact and shock (x' 0.70-0.82), without viscosity / with")
        d.figure("noav_over_av_l1_rho", value=results["noav_N200"]["rho"] / results["N200"]["rho"],
                 note="reported: the L1 of rho is dominated by the smoothing over h, not by the ringing")
        picture(d, rp, folded, results, sizes, fits, length)
    return d.finish({"l1": results, "fits": {q: {"order": o, "constant": c} for q, (o, c) in fits.items()},
                     "exact": {"p_star": rp.p_star if rp else None, "u_star": rp.u_star if rp else None,
                               "rho_star_left": rp.rho_star_l if rp else None,
                               "rho_star_right": rp.rho_star_r if rp else None,
                               "waves": rp.waves() if rp else None}})


def picture(d, rp, folded, results, sizes, fits, length):
    plt = d.pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11.5, 7.5))
    xx = np.linspace(0.0, 0.5 * length, 2000)
    exact = dict(zip(("rho", "v", "p"), rp.profile(xx, T_END, 0.25 * length)))
    big = f"N{sizes[-1]}"
    names = {"rho": "density", "v": "velocity", "p": "pressure"}
    for ax, q in zip((axes[0, 0], axes[0, 1], axes[1, 0]), ("rho", "v", "p")):
        ax.plot(xx, exact[q], "k-", lw=1.0, label="exact (Toro)", zorder=3)
        f = folded["noav_N200"]
        ax.plot(f["x"], f[q], ".", ms=2.5, color="0.65", label="N = 200, no viscosity")
        f = folded[big]
        ax.plot(f["x"], f[q], ".", ms=2, color="tab:blue", label=f"N = {sizes[-1]}: L1 {results[big][q]:.2g}")
        ax.set_xlabel("x' (both tubes folded; diaphragm at 0.5)")
        ax.set_ylabel(names[q])
        ax.legend(fontsize=8, loc="best")
    axes[0, 0].set_title(f"Sod, gamma = {rp.gamma:g}, t = {T_END:g}: SPH (Lucy, h = 20/N, Monaghan AV) vs exact", fontsize=9)
    ax = axes[1, 1]
    ns = np.array(sizes, dtype=float)
    for q, mk in (("rho", "o"), ("v", "s"), ("p", "^")):
        e = [results[f"N{n}"][q] for n in sizes]
        order, c = fits[q]
        ax.loglog(ns, e, mk, label=f"{names[q]}: order {order:.2f}")
        ax.loglog(ns, c * ns ** (-order), "-", lw=0.7, color=ax.lines[-1].get_color())
    ax.set_xlabel("N (particles in the dense half)")
    ax.set_ylabel("L1 error")
    ax.set_title("convergence", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
