#!/usr/bin/env python3
"""integrator_agreement: does the steady Couette figure (seed section 6.2) depend on the integrator?

share/scenes/couette.opts from the linear shear profile (-spam_channel_start linear, the scene's jitter 1,
seed 1), one long run each (seed 1; full: also seeds 2 and 3 at dt 0.05, to set the within-run errors beside
the spread between jitters of the same start) of RK4 (-ts_type rk -ts_rk_type 4) and the extrapolated leapfrog (-ts_type
leapfrog -ts_leapfrog_extrapolate: second order, one force evaluation a step, its velocities and e
extrapolated by an Euler step for the velocity-dependent viscous forces) at dt = 0.05 and 0.025.
Full: t = 2400 each (48,000 and 96,000 steps), -spam_average_after 200 (the library picks the averaging
start by MSER at or after it); 8 runs, about 2 min on one core. --quick: t = 200 (averaged after 50), ~10 s.

Figures and bands (A, B two runs; z = |A - B| / sqrt(err_A^2 + err_B^2), err the library's error of the
run's mean from its integrated autocorrelation time):
  RUN:wall_momentum_transfer         each run's figure, with error and tau, reported
  RUN:heat_extracted_over_work       heat out / work of the walls, reported (1 when steady)
  dt0.05:rk4_vs_leapfrog_z           the integrators at dt 0.05                    <= 3 (full)
  dt0.025:rk4_vs_leapfrog_z          the integrators at dt 0.025                   <= 3 (full)
  rk4:dt_z, leapfrog:dt_z            each integrator, dt 0.05 against 0.025        <= 3 (full)
  dt0.05:sK:rk4_minus_leapfrog       seeds 1-3 under both integrators (full; reported)
  RK:dt0.05:seed_scatter             the spread over seeds 1-3 (full; reported)
  dt0.05:rk4_vs_leapfrog_seedmean_z  the seed means (full; reported: the comparison at the real uncertainty)
  --quick: the same z reported, and the relative differences checked within 0.1 (t = 200 is inside the
  transient; the runs only have to be the same flow).
The within-run error of a chaotic run's mean measures that run's fluctuation, not the spread between
runs that settle into different long-lived layered states of the 240-particle bulk (start_dependence.py):
so beside each run's figure its final structure (layer count, S_layer, S_cryst of _common.ChannelStructure)
and the figure in windows of 200 time units are recorded; runs in different structures are not expected to
agree, and a FAIL with different structures says that, not that an integrator is wrong.

What the full run shows (t = 2400, 125 s): the checks FAIL, and the failure is not an integrator's. At dt
0.05 RK4 and the leapfrog agree (1.2118 +- 0.0009 and 1.2139 +- 0.0005, z = 2.1), but RK4 at dt 0.025 gives
1.2215 +- 0.0021 (z = 4.7 against the leapfrog's 1.2110, 4.2 against its own dt 0.05), and the leapfrog's
two steps differ by z = 3.5 (0.003). Seeds 2 and 3 show why: the same start under both integrators lands
within 0.001-0.005 (1.2126/1.2116, 1.1801/1.1846), while the seeds differ by 0.03 (scatter 0.016-0.019,
20x the within-run errors), and the seed means agree (z = 0.13). Every run ends in the same coarse
structure (10 sliding layers, S_layer ~190-207), but the 240-particle bulk settles into one of several
long-lived layered states (different layer occupancies, start_dependence.py) that live longer than the
run; a change of dt is a change of trajectory, so it can pick another. (RK4 at dt 0.025 spends t ~ 200-900
in a state transferring up to 1.34 per window, MSER starts its average at 900, and its windows after that,
1.213-1.230, still relax.) The within-run error measures a
run's noise about its own state, not this spread: compare integrators at the seeds' scatter (~0.01 of a
3-seed mean), where they agree. The old 1.236 (RK4) against 1.218 (leapfrog) from the jittered start is
the same effect: that start's seed-1 RK4 run sits in the highest state seen (1.236, start_dependence.py),
after a ~600 time-unit transient.
(The scene's -ts_rk_type is unread by the leapfrog runs; the library warns of it.)

Picture (OUT/integrator_agreement.png): the windowed wall_momentum_transfer against time for each run,
with each run's mean +- 3 err over its averaging range.

    /usr/bin/python3 drivers/python/integrator_agreement.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import ChannelStructure, Driver, channel_state, channel_windows

WIDTH, GAP, LATTICE = 24.0, 15.0, (24, 10)
METHODS = {"rk4": {"ts_type": "rk", "ts_rk_type": 4},
           "leapfrog": {"ts_type": "leapfrog", "ts_leapfrog_extrapolate": True}}
DTS = (0.05, 0.025)


def z(a, b):
    """|A - B| / combined error (infinite when the library gives no error: a run too short to estimate one)."""
    diff = abs(a["wall_momentum_transfer"] - b["wall_momentum_transfer"])
    err = float(np.hypot(a["wall_momentum_transfer_err"], b["wall_momentum_transfer_err"]))
    return diff / err if err > 0 else (0.0 if diff == 0 else float("inf"))


def main():
    d = Driver("integrator_agreement", __doc__)
    t_end, window = (200.0, 25.0) if d.quick else (2400.0, 200.0)
    res, extra = {}, {}
    plan = [(m, dt, 1) for m in METHODS for dt in DTS] + ([] if d.quick else [(m, DTS[0], k) for m in METHODS for k in (2, 3)])
    for method, dt, seed in plan:
        label = f"{method}-dt{dt:g}" + (f"-s{seed}" if seed != 1 else "")
        steps = int(round(t_end / dt))
        opts = dict(METHODS[method], ts_dt=dt, ts_max_steps=steps, spam_channel_start="linear", spam_seed=seed,
                    spam_average_after=50 if d.quick else 200)
        st = ChannelStructure(d, WIDTH, GAP, LATTICE)
        with d.simulation("couette", opts, label=label) as sim:
            s = d.run(sim, sample=st.sample, every=int(round(10.0 / dt)))
        if d.rank != 0:
            continue
        f = s["figures"]
        end = st.window(f["time"] - window, f["time"])
        w = channel_windows(s, window)
        r = (res if seed == 1 else extra)[(method, dt) if seed == 1 else (method, dt, seed)] = {
            "method": method, "dt": dt, "seed": seed, "seconds": d.runs[label]["seconds"],
            "average_from_time": f["average_from_time"], "end": end, "state": channel_state(end),
            "windows": {k: w[k] for k in ("t_lo", "t_hi", "wall_momentum_transfer")},
            "window_states": [channel_state(st.window(a, b)) for a, b in zip(w["t_lo"], w["t_hi"])]}
        for n in ("wall_momentum_transfer", "heat_extracted_over_work"):
            r[n], r[n + "_err"], r[n + "_tau"] = f.get(n), f.get(n + "_err"), f.get(n + "_tau")
        r["err_lower_bound"] = bool(f.get("average_err_lower_bound"))
        d.figure("wall_momentum_transfer", s, label=label,
                 note=f"+- {r['wall_momentum_transfer_err']:.4f}, tau {r['wall_momentum_transfer_tau']:.1f}, "
                      f"from t = {r['average_from_time']:g}; end: {r['state']}, S_cryst {end['S_crystal']:.0f}, "
                      f"S_layer {end['S_layering']:.0f}, layer spacing {end['layer_spacing'] or 0:.3f}; "
                      f"{d.runs[label]['seconds']:.0f} s")
        d.figure("heat_extracted_over_work", s, label=label, seed=1.0)
    if d.rank != 0:
        return d.finish()

    pairs = [(f"dt{dt:g}:rk4_vs_leapfrog", res[("rk4", dt)], res[("leapfrog", dt)]) for dt in DTS] + \
            [(f"{m}:dt", res[(m, DTS[0])], res[(m, DTS[1])]) for m in METHODS]
    for key, a, b in pairs:
        same = a["state"] == b["state"]
        note = (f"{a['wall_momentum_transfer']:.4f} +- {a['wall_momentum_transfer_err']:.4f} vs "
                f"{b['wall_momentum_transfer']:.4f} +- {b['wall_momentum_transfer_err']:.4f}; "
                f"structures {'the same' if same else 'differ'}: {a['state']} / {b['state']}")
        if d.quick:
            d.figure("z", value=float(z(a, b)), key=f"{key}_z", seed=None, note=note)
            rel = abs(a["wall_momentum_transfer"] / b["wall_momentum_transfer"] - 1)
            d.figure("rel_difference", value=float(rel), key=f"{key}_rel", seed=None, band=(None, 0.1))
        else:
            d.figure("z", value=float(z(a, b)), key=f"{key}_z", seed=None, theory=0, band=(None, 3.0), note=note)
    if extra:  # the spread between seeds (other jitters of the same start) at dt 0.05, against the within-run errors
        means = {}
        for m in METHODS:
            v = np.array([res[(m, DTS[0])]["wall_momentum_transfer"]] +
                         [extra[(m, DTS[0], k)]["wall_momentum_transfer"] for k in (2, 3)])
            e = np.array([res[(m, DTS[0])]["wall_momentum_transfer_err"]] +
                         [extra[(m, DTS[0], k)]["wall_momentum_transfer_err"] for k in (2, 3)])
            means[m] = {"wall_momentum_transfer": float(v.mean()),
                        "wall_momentum_transfer_err": float(max(v.std(ddof=1), np.sqrt((e ** 2).sum())) / np.sqrt(len(v)))}
            d.figure("seed_scatter", value=float(v.std(ddof=1)), key=f"{m}:dt{DTS[0]:g}:seed_scatter", seed=None,
                     note=f"seeds 1-3: {', '.join(f'{x:.4f}' for x in v)}; within-run errors {', '.join(f'{x:.4f}' for x in e)}")
        for k in (1, 2, 3):  # the same start (seed) under both integrators
            ra, rb = (res[(m, DTS[0])] if k == 1 else extra[(m, DTS[0], k)] for m in METHODS)
            d.figure("rk4_minus_leapfrog", key=f"dt{DTS[0]:g}:s{k}:rk4_minus_leapfrog", seed=None,
                     value=ra["wall_momentum_transfer"] - rb["wall_momentum_transfer"], note=f"z = {z(ra, rb):.2f}")
        a, b = means["rk4"], means["leapfrog"]
        d.figure("z", value=float(z(a, b)), key=f"dt{DTS[0]:g}:rk4_vs_leapfrog_seedmean_z", seed=None,
                 note=f"seed means {a['wall_momentum_transfer']:.4f} +- {a['wall_momentum_transfer_err']:.4f} vs "
                      f"{b['wall_momentum_transfer']:.4f} +- {b['wall_momentum_transfer_err']:.4f} "
                      f"(error: the larger of the seeds' scatter and the propagated error, / sqrt 3)")
    picture(d, res)
    return d.finish({"integrators": list(res.values()) + list(extra.values())})


def picture(d, res):
    plt = d.pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 4.8), gridspec_kw={"width_ratios": [2, 1]})
    colours = {("rk4", 0.05): "tab:blue", ("rk4", 0.025): "tab:cyan", ("leapfrog", 0.05): "tab:red",
               ("leapfrog", 0.025): "tab:orange"}
    for i, (k, r) in enumerate(res.items()):
        w = r["windows"]
        tm = 0.5 * (np.asarray(w["t_lo"]) + np.asarray(w["t_hi"]))
        c = colours[k]
        ax.plot(tm, w["wall_momentum_transfer"], "o-", ms=3, lw=1, color=c,
                label=f"{k[0]} dt {k[1]:g}: {r['wall_momentum_transfer']:.4f} ± {r['wall_momentum_transfer_err']:.4f}")
        m, e = r["wall_momentum_transfer"], r["wall_momentum_transfer_err"]
        ax.fill_between([r["average_from_time"], tm[-1]], m - 3 * e, m + 3 * e, color=c, alpha=0.15)
        bx.errorbar([i], [m], yerr=[3 * e], fmt="o", color=c, capsize=4)
        bx.annotate(r["state"], (i, m), fontsize=6, rotation=90, xytext=(4, 6), textcoords="offset points")
    ax.set_xlabel("time")
    ax.set_ylabel("wall momentum transfer (per window)")
    ax.set_title("couette from the linear profile: windowed figure; bands: mean ± 3 err over the averaging range", fontsize=9)
    ax.legend(fontsize=7)
    bx.set_xticks(range(len(res)))
    bx.set_xticklabels([f"{k[0]}\n{k[1]:g}" for k in res], fontsize=8)
    bx.set_title("means ± 3 err", fontsize=9)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
