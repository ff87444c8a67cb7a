#!/usr/bin/env python3
"""transport_resolution: the heat-flow and Couette figures against resolution and cost (a driver, not a test).

The seed's channel (width 24, gap 15; share/scenes/heatflow.opts and couette.opts) filled with 240, 960,
3,840 and 15,360 bulk particles: the linear spacing shrinks by f = 1, 2, 4, 8 and with it
  h = 2/f, the Verlet skin (0.2 h, the default), the wall rows (72 f particles each, still three times
  the bulk's linear density) and the time step dt = 0.05/f;
and the same continuum fluid fills the same box: mass 1/f^2 per particle (the density stays 2/3), the
walls' and the bulk's kT scaled by 1/f^2 (so e = kT/m, the pressure P = rho e and the sound speed stay),
kappa scaled by f^2 (the library's heat flux is -kappa grad kT, so kappa m, the conductivity for e, stays)
and eta unchanged. Fourier's 0.16 and Navier-Stokes' 1.6 hold at every resolution.

Time step: dt = 0.05/f keeps the sound-speed limit (~h/c) the same fraction at every size. The viscous
limit shrinks like h^2: the library's estimate 0.125 rho h^2/eta falls below dt at f = 8 (dt is 1.77 times
it), yet f = 8 ran 2,000 steps stably, and halving dt at f = 2 changed the heat flux by 5e-5. Every run's
"unstable" figure and energy balance are checked.

Physical time, the same at every size: heat flow from the linear profile to t = 200, averaged after
t = 50; Couette from rest to t = 300, averaged after t = 100. --quick: 240 and 960 only, heat flow to
t = 100 (averaged after 30), Couette to t = 200 (after 80): about 15 s. Full: ~25 min on one
core, most of it the 15,360 case (--sizes 240,960,3840 leaves it out; mpiexec -n N splits the work).

Figures: for each transport and size, its value, the relative error against Fourier / Navier-Stokes and
the cost; for each transport the exponent p of a fit error ~ N^p (the seed attributes its errors to
surface effects of order N^(-1/2)) and the error ratio finest / coarsest. The full run gave (one core):
  N                      240     960     3840    15360
  heat flux              0.111   0.126   0.135   0.143    (Fourier 0.16; error ~ N^-0.25)
  momentum transfer      1.309   1.553   1.603   1.638    (Navier-Stokes 1.6; it crosses 1.6 near 3840)
  wall time, both [s]    7       32      305     1396     (a busy machine)
Bands: error ratio finest / coarsest <= 1 and p <= 0 (the error falls with N); unstable = 0 and
energy_accounting_error_rel <= 1e-5 for every run.

Picture (OUT/transport_resolution.png): value / continuum against N (with the seed's points at N = 240),
the relative error against N and against wall time (log-log) with the fitted exponents.

    /usr/bin/python3 drivers/python/transport_resolution.py [--quick] [--sizes 240,960,...] [--out DIR]
"""
import sys

import numpy as np

from _common import Driver

SIZES = (240, 960, 3840, 15360)
TRANSPORTS = {  # scene: (figure, continuum value, the seed's value at N = 240, wall kT)
    "heatflow": ("heat_flux", 0.16, 0.128, (1.05, 0.95)),
    "couette": ("wall_momentum_transfer", 1.6, 1.17, (1.0, 1.0)),
}
TIMES = {  # scene: (run to, average after), full and quick
    "heatflow": {False: (200.0, 50.0), True: (100.0, 30.0)},
    "couette": {False: (300.0, 100.0), True: (200.0, 80.0)},
}
SECONDS_PER_PARTICLE_STEP = 1.1e-6  # one core, measured; for the estimate printed first


def arguments(p):
    p.add_argument("--sizes", help="bulk particle counts, from 240,960,3840,15360 (default: all; --quick: 240,960)")


def options(scene, f, quick):
    """The scene at refinement f: particles, range, walls, mass, temperatures, kappa, dt, run length."""
    t_end, t_avg = TIMES[scene][quick]
    dt = 0.05 / f
    twall = TRANSPORTS[scene][3]
    o = {"spam_channel_n": (24 * f, 10 * f), "spam_wall_n": 72 * f, "spam_h": 2.0 / f,
         "spam_mass": 1.0 / f ** 2, "spam_kappa": float(f ** 2), "spam_bulk_temperature": 1.0 / f ** 2,
         "spam_wall_temperature": (twall[0] / f ** 2, twall[1] / f ** 2),
         "ts_dt": dt, "ts_max_steps": int(round(t_end / dt)), "spam_average_after": t_avg}
    if scene == "heatflow":
        o["spam_channel_start"] = "linear"
    return o


def main():
    d = Driver("transport_resolution", __doc__, arguments)
    sizes = [int(s) for s in d.args.sizes.split(",")] if d.args.sizes else list(SIZES[:2] if d.quick else SIZES)
    for n in sizes:
        if n not in SIZES:
            raise SystemExit(f"--sizes: {n} is not one of {', '.join(map(str, SIZES))}")
    plan = []
    for n in sizes:  # size by size: an interrupted run still has both transports at the smaller sizes
        for scene in TRANSPORTS:
            f = int(round((n / 240) ** 0.5))
            o = options(scene, f, d.quick)
            work = (n + 144 * f) * o["ts_max_steps"]
            plan.append((scene, n, f, o, work))
    total = sum(p[-1] for p in plan)
    d.log(f"{len(plan)} runs, {total:.3g} particle-steps, estimated {total * SECONDS_PER_PARTICLE_STEP / d.size / 60:.1f} min:")
    for scene, n, f, o, work in plan:
        d.log(f"  {scene:8s} N = {n:5d}: h = {o['spam_h']:.3g}, dt = {o['ts_dt']:.4g}, {o['ts_max_steps']} steps, "
              f"~{work * SECONDS_PER_PARTICLE_STEP / d.size:.0f} s")

    rows, done = [], 0
    bar = d.progress(total, "all runs", unit="particle-step", unit_scale=True)
    for k, (scene, n, f, o, work) in enumerate(plan):
        label = f"{scene}_{n}"
        with d.simulation(scene, o, label=label) as sim:
            s = d.run(sim, label=label, bar=bar, weight=work / o["ts_max_steps"])
        done += work
        figure, theory, seed, _ = TRANSPORTS[scene]
        value = s["figures"][figure]
        c = s["cost"]
        rows.append({"scene": scene, "bulk": n, "f": f, "h": o["spam_h"], "dt": o["ts_dt"], "steps": o["ts_max_steps"],
                     "value": value, "err": s["figures"].get(figure + "_err"), "theory": theory,
                     "error_rel": abs(value - theory) / theory, "wall_seconds": c["wall_seconds"],
                     "pair_evaluations": c["pair_evaluations"], "rhs_evaluations": c["rhs_evaluations"],
                     "dt_over_estimate": s["figures"].get("dt_over_estimate")})
        d.figure(figure, s, label=label, seed=seed if n == 240 else None)
        d.figure("unstable", s, label=label, seed=None, band=(None, 0))
        d.figure("energy_accounting_error_rel", s, label=label, band=(None, 1e-5))
        left = total - done
        rate = sum(r["wall_seconds"] for r in rows) / done
        d.log(f"  [{k + 1}/{len(plan)}] {label}: {figure} {value:.4f} (continuum {theory}), error {rows[-1]['error_rel']:.3f}; "
              f"{c['wall_seconds']:.1f} s" + (f"; about {left * rate / 60:.1f} min left" if left else ""))
    bar.close()

    fits = {}
    for scene, (figure, theory, seed, _) in TRANSPORTS.items():
        rs = sorted((r for r in rows if r["scene"] == scene), key=lambda r: r["bulk"])
        N, err, wall = (np.array([r[k] for r in rs], dtype=float) for k in ("bulk", "error_rel", "wall_seconds"))
        p = np.polyfit(np.log(N), np.log(err), 1)[0] if len(N) > 1 else float("nan")
        q = np.polyfit(np.log(wall), np.log(err), 1)[0] if len(N) > 1 else float("nan")
        fits[scene] = {"error_vs_N_exponent": float(p), "error_vs_wall_exponent": float(q)}
        values = np.array([r["value"] for r in rs])
        crossing = bool(np.any(values > theory) and np.any(values < theory))
        note = "the seed: surface effects of order N^(-1/2)"
        if crossing:
            above = [int(r["bulk"]) for r in rs if r["value"] > theory]
            note = (f"the value crosses the continuum's {theory} (above it at N = {', '.join(map(str, above))}): "
                    "|error| is not a power law there, the fit only says it falls")
        fits[scene]["crosses_continuum"] = crossing
        d.figure("error_vs_N_exponent", value=float(p), label=scene, seed=-0.5, band=(None, 0), note=note)
        d.figure("error_vs_wall_exponent", value=float(q), label=scene, seed=None)
        d.figure("error_ratio_finest_coarsest", value=float(err[-1] / err[0]), label=scene, band=(None, 1))
    if d.rank == 0:
        picture(d, rows, fits)
    return d.finish(extra={"rows": rows, "fits": fits, "sizes": sizes})


def picture(d, rows, fits):
    plt = d.pyplot()
    fig, (val, byn, byt) = plt.subplots(1, 3, figsize=(15, 4.8))
    style = {"heatflow": ("tab:red", "o", "heat flux / Fourier 0.16"),
             "couette": ("tab:blue", "s", "wall momentum transfer / Navier-Stokes 1.6")}
    for scene, (figure, theory, seed, _) in TRANSPORTS.items():
        colour, marker, text = style[scene]
        rs = sorted((r for r in rows if r["scene"] == scene), key=lambda r: r["bulk"])
        N = np.array([r["bulk"] for r in rs], dtype=float)
        v = np.array([r["value"] for r in rs]) / theory
        e = np.array([r["err"] or 0.0 for r in rs]) / theory
        err = np.array([r["error_rel"] for r in rs])
        wall = np.array([r["wall_seconds"] for r in rs])
        val.errorbar(N, v, yerr=e, color=colour, marker=marker, ms=5, capsize=3, label=text)
        val.plot([240], [seed / theory], marker, mfc="none", color=colour, ms=9, label=f"the seed ({seed})")
        p, q = fits[scene]["error_vs_N_exponent"], fits[scene]["error_vs_wall_exponent"]
        name = "heat flow" if scene == "heatflow" else "Couette"
        byn.loglog(N, err, "-", color=colour, lw=0.8)
        if len(N) > 1:
            slope, icpt = np.polyfit(np.log(N), np.log(err), 1)
            byn.loglog(N, np.exp(icpt) * N ** slope, "--", color=colour, lw=1.2, label=f"{name}: fit N^{p:.2f}")
        byt.loglog(wall, err, "-", color=colour, label=f"{name}: fit (wall time)^{q:.2f}")
        above = v > 1
        for ax, x in ((byn, N), (byt, wall)):
            ax.loglog(x[~above], err[~above], marker, color=colour, ms=6)
            ax.loglog(x[above], err[above], marker, color=colour, mfc="white", ms=7)
        for x, y, n in zip(wall, err, N):
            byt.annotate(f"{int(n)}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7, color=colour)
    N = np.array(sorted({r["bulk"] for r in rows}), dtype=float)
    e0 = max(r["error_rel"] for r in rows if r["bulk"] == N[0])
    byn.loglog(N, e0 * (N / N[0]) ** -0.5, "k:", lw=1, label="N^(-1/2) (the seed's surface effects)")
    val.axhline(1.0, color="k", lw=0.8, ls="--")
    val.set_xscale("log")
    val.set_xlabel("bulk particles N")
    val.set_ylabel("value / continuum")
    val.set_title("figures against resolution (same box, h and spacing ~ N^(-1/2))", fontsize=9)
    val.legend(fontsize=7)
    byn.set_xlabel("bulk particles N")
    byn.set_ylabel("|value - continuum| / continuum")
    byn.set_title("error against N (open: above the continuum)", fontsize=9)
    byn.legend(fontsize=7)
    byt.set_xlabel("wall time of the run [s]")
    byt.set_title("error against cost (labels: N)", fontsize=9)
    byt.legend(fontsize=7)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
