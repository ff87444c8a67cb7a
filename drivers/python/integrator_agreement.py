#!/usr/bin/env python3
"""integrator_agreement: does the steady Couette figure (seed section 6.2) depend on the integrator?

share/scenes/couette.opts from the linear shear profile (the scene's start, jitter 1) under RK4 (-ts_type rk
-ts_rk_type 4) and the extrapolated leapfrog (-ts_type leapfrog -ts_leapfrog_extrapolate: second order, one force
evaluation a step, its velocities and e extrapolated by an Euler step for the velocity-dependent viscous forces),
each at dt = 0.05 and 0.025, t = 2400 (48,000 and 96,000 steps), averages from the MSER start after t = 200:
  - one run each from seed 1, with its final structure (layer count, S_layer, S_cryst of _common.ChannelStructure)
    and the figure in windows of 200 time units;
  - an ensemble of 4 starts each (-spam_ensemble 4, seeds 1-4): the mean and its between-start error.
Full: about 10 min on one core (half on 2 ranks). --quick: the single runs to t = 200 (averaged after 50), ~10 s.

Figures and bands (A, B two results; z = |A - B| / sqrt(err_A^2 + err_B^2)):
  RUN:wall_momentum_transfer            each single run's figure, with its within-run error and tau, reported
  RUN:heat_extracted_over_work          heat out / work of the walls, reported (1 when steady)
  dtX:rk4_vs_leapfrog_z, M:dt_z         the single runs compared with their within-run errors: reported
  M-dtX-ensemble:wall_momentum_transfer the ensemble means with their between-start errors
  dtX:rk4_vs_leapfrog_ensemble_z        the integrators at each step, ensemble means      <= 3 (full)
  M:dt_ensemble_z                       each integrator, dt 0.05 against 0.025           <= 3 (full)
  --quick: the single-run z reported and the relative differences checked within 0.1 (t = 200 is inside the
  transient; the runs only have to be the same flow).
Why the single runs are only reported: a run's within-run error measures its fluctuation about the long-lived
layered state its bulk settles into (start_dependence.py), not the spread between such states, which is 10-20
times larger; a change of dt is a change of trajectory and can pick another state. The integrators are compared
where that spread is the error: ensemble means of independent starts.

What the full run shows (t = 2400, 2 ranks, 520 s): the ensembles agree. At dt 0.05 RK4 1.2051 +- 0.0084
against the leapfrog's 1.2064 +- 0.0073 (z = 0.12); at dt 0.025 1.2106 +- 0.0060 against 1.2083 +- 0.0076
(z = 0.24); each converged in dt (z = 0.54 and 0.19). The single runs, compared by their within-run errors,
disagree by up to z = 3 (a leapfrog run at dt 0.025 sat in a state transferring 1.284): each run's error is
0.0005-0.0008, the starts' scatter ~0.015.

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
ENSEMBLE = 4  # starts per integrator and step in the full run


def z(a, b):
    """|A - B| / combined error (infinite when the library gives no error: a run too short to estimate one)."""
    diff = abs(a["wall_momentum_transfer"] - b["wall_momentum_transfer"])
    err = float(np.hypot(a["wall_momentum_transfer_err"], b["wall_momentum_transfer_err"]))
    return diff / err if err > 0 else (0.0 if diff == 0 else float("inf"))


def main():
    d = Driver("integrator_agreement", __doc__)
    t_end, window = (200.0, 25.0) if d.quick else (2400.0, 200.0)
    res, extra = {}, {}
    plan = [(m, dt, 1) for m in METHODS for dt in DTS]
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
    ens = {}
    if not d.quick:  # the comparison at the real uncertainty: K starts of each, their scatter the error (collective)
        for method in METHODS:
            for dt in DTS:
                label = f"{method}-dt{dt:g}-ensemble"
                opts = dict(METHODS[method], ts_dt=dt, ts_max_steps=int(round(t_end / dt)), spam_channel_start="linear",
                            spam_average_after=200, spam_ensemble=ENSEMBLE)
                with d.simulation("couette", opts, label=label) as sim:
                    f = d.solve(sim)["figures"]
                ens[(method, dt)] = {"wall_momentum_transfer": f["wall_momentum_transfer_ensemble_mean"],
                                     "wall_momentum_transfer_err": f["wall_momentum_transfer_ensemble_err"],
                                     "members": f["wall_momentum_transfer_members"],
                                     "within_err": f.get("wall_momentum_transfer_within_err")}
                d.figure("wall_momentum_transfer_ensemble_mean", value=ens[(method, dt)]["wall_momentum_transfer"],
                         key=f"{label}:wall_momentum_transfer", seed=None,
                         note=f"+- {ens[(method, dt)]['wall_momentum_transfer_err']:.4f} between {ENSEMBLE} starts "
                              f"(members {', '.join(f'{x:.4f}' for x in ens[(method, dt)]['members'])})")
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
            d.figure("z", value=float(z(a, b)), key=f"{key}_z", seed=None, theory=0, note=note + " (one start: reported)")
    if ens:
        extra["ensembles"] = {f"{m}-dt{dt:g}": v for (m, dt), v in ens.items()}
        pairs = [(f"dt{dt:g}:rk4_vs_leapfrog_ensemble", ens[("rk4", dt)], ens[("leapfrog", dt)]) for dt in DTS] + \
                [(f"{m}:dt_ensemble", ens[(m, DTS[0])], ens[(m, DTS[1])]) for m in METHODS]
        for key, a, b in pairs:
            d.figure("z", value=float(z(a, b)), key=f"{key}_z", seed=None, theory=0, band=(None, 3.0),
                     note=f"{a['wall_momentum_transfer']:.4f} +- {a['wall_momentum_transfer_err']:.4f} vs "
                          f"{b['wall_momentum_transfer']:.4f} +- {b['wall_momentum_transfer_err']:.4f} ({ENSEMBLE} starts each)")
    picture(d, res)
    return d.finish({"integrators": list(res.values()), **extra})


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
