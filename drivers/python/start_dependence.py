#!/usr/bin/env python3
"""start_dependence: which state the channel scenes (seed section 6.2) end in from which start, how long
it lives, and what it does to their figures.

Scenes heatflow, heatflow_cusp, couette, couette_h15 (240 bulk particles, a 24 x 10 staggered lattice
between wall rows 15 apart, periodic width 24), each from five starts:
  rest0    -spam_channel_jitter 0 (the perfect lattice, at rest)
  j0.05    jitter 0.05, at rest         j0.3   jitter 0.3, at rest         j1   jitter 1 (the scenes' own)
  linear   -spam_channel_start linear with jitter 1 (the linear conduction / shear profile)
Full: seeds 1, 2, 3 of every jittered start, seeds 1 and 2 of rest0 (the seed enters only through the
jitter: the two must give the same figure to the last bit); t = 1600 (32,000 RK4 steps of 0.05) per run,
couette_h15 t = 4800 (96,000 steps) to see whether it becomes steady; -spam_average_after 200 (the
library then picks the averaging start by MSER at or after it). About 18 min on one core (56 runs).
--quick: heatflow (rest0 seeds 1 and 2, j0.05, j1) and couette (j1, linear), seed 1, t = 200 (4,000 steps),
averaged after t = 50, windows of 25; about 15 s.

Per run: the headline figure (heat_flux; for Couette wall_momentum_transfer and
heat_extracted_over_work) with its error, tau and average_from_time; the figures in consecutive windows
of 200 time units (25 quick) from the summary's cumulative wall series (change over the window / its
length); the bulk's structure, sampled every 10 time units (200 steps) and pooled per window:
  layers       the number of peaks of the histogram of bulk y positions over 0..15, bins of 0.25: a peak
               is a bin that is the largest within +-2 bins, holds >= 1.5 x the mean count per bin, and
               is separated from the previous peak by a dip below 0.7 x the smaller of the two
  S(k)         |sum_j exp(i k.r_j)|^2 / N over the N = 240 bulk particles: ~N for a crystal, O(1) for a
               fluid. At the initial lattice's vectors (G+- = (2 pi, +-2 pi/3), rows (0, 4 pi/3)) and as
               the largest value over k = (2 pi m/24, pi n/15), 3 <= |k| <= 8, split into kx = 0 (S_layer:
               rows parallel to the walls, at whatever spacing they settled) and kx > 0 (S_cryst: the
               rows in register with each other, a crystal, at whatever k)
  rms v_y      of the bulk: ~0 (< 1e-3) when it has come to rest, no thermal motion left
  state        from S_cryst / N and S_layer / N (_common.channel_state): 'crystal' (S_cryst >= 0.6 N; the
               perfect register gives 0.97 N), 'layered, partly in register' (S_cryst >= 0.25 N),
               'layered' (S_layer >= 0.2 N: rows parallel to the walls, not in register), else
               'disordered'; prefixed 'static' when rms v_y < 1e-3; with the layer count
  occupancy    particles nearest each layer in the last sample (min-max over the layers)
and a snapshot at the end of seed 1 of every (scene, start). A state's lifetime: from the first window
after which every window has the final state's label to the end of the run (or 'switches at t' when the
label changes).

What the full run shows (and why the checks are what they are): the heat-flow bulk always comes to rest
(rms v_y ~ 1e-6..1e-4: the ideal gas's thermal energy is e, not motion), in a static configuration chosen by
the start; its heat flux is that configuration's and fluctuates by ~1e-7, so the library's error (~1e-8) is
not the figure's uncertainty: the spread over seeds (~0.005 for jitter 1) is. The perfect and nearly perfect
lattice (jitter 0, and 0.05 for 2 of 3 seeds) freezes into one crystal (S_cryst 233 of 240, the rows in
register: the staggered halves decoupled), flux 0.0557, forever; larger jitters and the linear start end in
static layered states, 0.098-0.112. The Couette bulk keeps moving and ends in 10 strongly layered rows from
every start (heat out / work 1.000 from t ~ 400); the figure spreads over 1.18-1.24 between seeds (10x the
within-run error): the lattice starts keep 24 particles in every layer (1.211-1.221), the jittered and linear
starts end with uneven layers (22-26) and spread wider. couette_h15 (Lucy h = 1.5) does become steady (heat
out / work 1.000 and a windowed figure flat to 1e-3 by t ~ 1000-2500; 16,000 steps, t = 800, is too short),
but not as a flow: its bulk freezes into a static crystal of 10-13 rows (S_cryst 170-205, rms v_y 1e-4)
that moves as a rigid plug (its time-averaged v_x is uniform across the channel), the walls sliding over it;
its figure, 0.86-1.24 by start and seed, is the friction of that crystal on the walls.

Figures and bands (exit 1 outside):
  SCENE:rest0_seed_difference     |figure(seed 1) - figure(seed 2)| at jitter 0, and the    0 (exactly)
                                  largest difference of the final positions (the seed only
                                  enters through the jitter)
  heatflow:crystal_over_j1        heat flux of the runs ending a crystal / the jitter-1     <= 0.75
                                  mean (the frozen lattice conducts poorly: 0.0557 against
                                  ~0.104; a state, not a transient: it lasts the whole run)
  heatflow:crystal_flux_spread    max - min flux over the runs ending a crystal (full)     <= 1e-3
                                  (they all reach one and the same state; we see 0 to 4 digits)
  heatflow:j0.05_s1_S_cryst_rel   S_cryst / N at the end of jitter 0.05, seed 1             >= 0.6
  heatflow:linear_vs_j1_z         |linear - j1| / combined error of the seed means (full)   <= 3
                                  (the error of a mean: the larger of the propagated error
                                  and the seeds' scatter / sqrt(seeds); the scatter rules)
  heatflow:static_runs            heatflow runs whose bulk is at rest at the end (reported)
  SCENE:seed_scatter_over_err     the spread of the figure over the jittered and linear
                                  runs / their median within-run error (reported: >> 1
                                  says the state, not the run's noise, sets the figure)
  SCENE:START:seed:FIGURE         each run's figure, reported, its state in the note
The results JSON (OUT/start_dependence.json) holds, under "study", every run's figure with error, tau,
averaging start, windowed figures, windowed structure and state segments, and under "classification"
the long-lived states per scene.

Picture (OUT/start_dependence.png): per scene the windowed headline figure against time for every run
(colour: start; line style: seed), and snapshots of the distinct final states (coloured by T or v_x).

    /usr/bin/python3 drivers/python/start_dependence.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import ChannelStructure, Driver, channel_state, channel_windows, draw_channel

WIDTH, GAP, LATTICE = 24.0, 15.0, (24, 10)
STARTS = {"rest0": {"spam_channel_jitter": 0},
          "j0.05": {"spam_channel_jitter": 0.05},
          "j0.3": {"spam_channel_jitter": 0.3},
          "j1": {"spam_channel_jitter": 1},
          "linear": {"spam_channel_jitter": 1, "spam_channel_start": "linear"}}
COLOURS = {"rest0": "k", "j0.05": "tab:blue", "j0.3": "tab:green", "j1": "tab:red", "linear": "tab:orange"}
STYLES = {1: "-", 2: "--", 3: ":"}


def headline(scene):
    return "heat_flux" if scene.startswith("heatflow") else "wall_momentum_transfer"


def plan(quick):
    """[(scene, start, seed, steps)]."""
    if quick:
        return [("heatflow", "rest0", 1, 4000), ("heatflow", "rest0", 2, 4000), ("heatflow", "j0.05", 1, 4000),
                ("heatflow", "j1", 1, 4000), ("couette", "j1", 1, 4000), ("couette", "linear", 1, 4000)]
    runs = []
    for scene in ("heatflow", "heatflow_cusp", "couette", "couette_h15"):
        steps = 96000 if scene == "couette_h15" else 32000
        for start in STARTS:
            for seed in ((1, 2) if start == "rest0" else (1, 2, 3)):
                runs.append((scene, start, seed, steps))
    return runs


def segments(labels, t_lo, t_hi):
    """[(label, from, to)] of consecutive windows with the same label."""
    out = []
    for lab, a, b in zip(labels, t_lo, t_hi):
        if out and out[-1][0] == lab:
            out[-1][2] = b
        else:
            out.append([lab, a, b])
    return [tuple(s) for s in out]


def one_run(d, scene, start, seed, steps, window, average_after):
    label = f"{scene}-{start}-s{seed}"
    opts = dict(STARTS[start], spam_seed=seed, ts_max_steps=steps, spam_average_after=average_after)
    st = ChannelStructure(d, WIDTH, GAP, LATTICE)
    with d.simulation(scene, opts, label=label) as sim:
        s = d.run(sim, sample=st.sample, every=200)
    if d.rank != 0:
        return None, None
    f = s["figures"]
    names = [headline(scene)] + (["heat_extracted_over_work"] if scene.startswith("couette") else [])
    rec = {"scene": scene, "start": start, "seed": seed, "t_end": f["time"], "average_from_time": f["average_from_time"],
           "average_rule": f.get("average_rule")}
    for n in names:
        rec[n] = f.get(n)
        rec[n + "_err"] = f.get(n + "_err")
        rec[n + "_tau"] = f.get(n + "_tau")
    w = channel_windows(s, window)
    rec["windows"] = {k: w[k] for k in ["t_lo", "t_hi"] + names} if w else {}
    struct = [st.window(a, b) for a, b in zip(w["t_lo"], w["t_hi"])] if w else []
    rec["structure"] = struct
    labels = [channel_state(x) for x in struct]
    rec["state_windows"] = labels
    rec["segments"] = segments(labels, list(w["t_lo"]), list(w["t_hi"])) if w else []
    last = st.window(f["time"] - window, f["time"])
    rec["end"] = last
    rec["state"] = channel_state(last)
    seg = rec["segments"][-1] if rec["segments"] else (rec["state"], 0, f["time"])
    rec["state_from"] = seg[1]
    rec["switches"] = [(a[0], b[0], b[1]) for a, b in zip(rec["segments"], rec["segments"][1:])]
    parts = st.snapshot
    rec["positions_end"] = parts["positions"][parts["types"] != 2]
    return rec, parts


def mean_of(recs, name):
    """(mean over seeds, its error): the larger of the propagated error and the seeds' scatter / sqrt(n)."""
    v = np.array([r[name] for r in recs], dtype=float)
    e = np.array([r[name + "_err"] for r in recs], dtype=float)
    prop = np.sqrt((e ** 2).sum()) / len(v)
    scatter = v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else 0.0
    return float(v.mean()), float(max(prop, scatter))


def main():
    d = Driver("start_dependence", __doc__)
    window = 25.0 if d.quick else 200.0
    average_after = 50 if d.quick else 200
    study, snaps = [], {}
    for scene, start, seed, steps in plan(d.quick):
        rec, parts = one_run(d, scene, start, seed, steps, window, average_after)
        if rec is None:
            continue
        study.append(rec)
        if seed == 1:
            snaps[(scene, start)] = (parts, rec)
        h = headline(scene)
        d.log(f"    {scene} {start} seed {seed}: {h} {rec[h]:.4f} +- {rec[h + '_err']:.4f} (tau {rec[h + '_tau']:.1f}) "
              f"from t = {rec['average_from_time']:g}; end: {rec['state']}, S_cryst {rec['end']['S_crystal']:.0f}, "
              f"S_layer {rec['end']['S_layering']:.0f}; segments {[(a, round(b), round(c)) for a, b, c in rec['segments']]}")
    if d.rank != 0:
        return d.finish()

    by = {}
    for r in study:
        by.setdefault((r["scene"], r["start"]), []).append(r)
    # the figures, each reported
    for r in study:
        key = f"{r['scene']}:{r['start']}:s{r['seed']}"
        h = headline(r["scene"])
        d.figure(h, value=r[h], key=f"{key}:{h}", seed=None, theory=None,
                 note=f"+- {r[h + '_err']:.4f}, tau {r[h + '_tau']:.1f}, from t = {r['average_from_time']:g}; {r['state']} "
                      f"(since t = {r['state_from']:g}), S_cryst {r['end']['S_crystal']:.0f}, S_layer {r['end']['S_layering']:.0f}")
        if "heat_extracted_over_work" in r:
            d.figure("heat_extracted_over_work", value=r["heat_extracted_over_work"], key=f"{key}:heat_out_over_work",
                     seed=None, theory=1.0)
    # the checks
    for scene in sorted({r["scene"] for r in study}):
        rest = by.get((scene, "rest0"), [])
        if len(rest) >= 2:
            h = headline(scene)
            diff = max(abs(rest[0][n] - rest[1][n]) for n in (h, "heat_extracted_over_work") if n in rest[0])
            diff = max(diff, float(np.abs(rest[0]["positions_end"] - rest[1]["positions_end"]).max()))
            d.figure("rest0_seed_difference", value=diff, key=f"{scene}:rest0_seed_difference", seed=None, theory=0,
                     band=(None, 0.0), note="jitter 0: seeds 1 and 2, figures and final positions")
    hf = [r for r in study if r["scene"] == "heatflow"]
    cryst = [r for r in hf if r["state"].split(", ")[0].endswith("crystal")]
    if ("heatflow", "j1") in by:
        b, _ = mean_of(by[("heatflow", "j1")], "heat_flux")
        a = float(np.mean([r["heat_flux"] for r in cryst])) if cryst else None
        d.figure("crystal_over_j1", value=a / b if cryst else None, key="heatflow:crystal_over_j1", seed=0.057 / 0.10,
                 band=(None, 0.75), note=f"the runs ending a crystal ({', '.join(r['start'] + ' s' + str(r['seed']) for r in cryst)}) "
                                         "against the jitter-1 mean: the frozen lattice conducts poorly")
        if cryst and not d.quick:
            d.figure("crystal_flux_spread", value=max(r["heat_flux"] for r in cryst) - min(r["heat_flux"] for r in cryst),
                     key="heatflow:crystal_flux_spread", seed=None, band=(None, 1e-3),
                     note="every start that freezes into the crystal reaches the same state (the same flux)")
    if ("heatflow", "j0.05") in by:
        d.figure("j0.05_s1_S_cryst_rel", key="heatflow:j0.05_s1_S_cryst_rel", seed=None, band=(0.6, None),
                 value=by[("heatflow", "j0.05")][0]["end"]["S_crystal"] / by[("heatflow", "j0.05")][0]["end"]["n"],
                 note="jitter 0.05, seed 1 ends a crystal (rows in register)")
    d.figure("static_runs", key="heatflow:static_runs", seed=None, value=sum(r["end"]["vy_rms"] < 1e-3 for r in hf),
             note=f"of {len(hf)} heatflow runs, the bulk at rest (rms v_y < 1e-3) at the end")
    for scene in sorted({r["scene"] for r in study}):
        h = headline(scene)
        runs = [r for r in study if r["scene"] == scene and r["start"] != "rest0"]
        if len(runs) > 2:
            v = np.array([r[h] for r in runs])
            e = np.array([r[h + "_err"] for r in runs])
            d.figure("seed_scatter_over_err", key=f"{scene}:seed_scatter_over_err", seed=None, value=float(v.std(ddof=1) / max(np.median(e), 1e-300)),
                     note=f"the spread of {h} over the jittered and linear runs, {v.std(ddof=1):.4g}, against their median "
                          f"within-run error {np.median(e):.3g}: the run's error bar does not cover the choice of state")
    for scene in sorted({r["scene"] for r in study}):
        h = headline(scene)
        if (scene, "linear") in by and (scene, "j1") in by:
            a, ea = mean_of(by[(scene, "linear")], h)
            b, eb = mean_of(by[(scene, "j1")], h)
            z = abs(a - b) / np.hypot(ea, eb)
            checked = scene == "heatflow" and not d.quick
            d.figure("linear_vs_j1_z", value=float(z), key=f"{scene}:linear_vs_j1_z", seed=None, theory=0,
                     band=(None, 3.0) if checked else None,
                     note=f"linear {a:.4f} +- {ea:.4f}, j1 {b:.4f} +- {eb:.4f}")
    classification = classify(by)
    table = print_table(d, study)
    picture(d, study, snaps)
    return d.finish({"study": study, "classification": classification, "table": table})


def classify(by):
    """Per scene: the distinct final states, which starts end in each, the figure there (mean over those
    runs), and when they were reached (the earliest and latest 'state_from')."""
    out = {}
    for (scene, start), recs in by.items():
        h = headline(scene)
        for r in recs:
            c = out.setdefault(scene, {}).setdefault(r["state"], {"starts": [], "runs": 0, "values": [], "from": [],
                                                                   "S_crystal": [], "S_layering": [], "switches": []})
            if start not in c["starts"]:
                c["starts"].append(start)
            c["runs"] += 1
            c["values"].append(r[h])
            c["from"].append(r["state_from"])
            c["S_crystal"].append(r["end"]["S_crystal"])
            c["S_layering"].append(r["end"]["S_layering"])
            c["switches"] += [f"{start} s{r['seed']}: {a} -> {b} at t = {t:g}" for a, b, t in r["switches"]]
    for scene, states in out.items():
        for lab, c in states.items():
            c["figure_mean"] = float(np.mean(c["values"]))
            c["figure_range"] = [float(min(c["values"])), float(max(c["values"]))]
            c["reached_at"] = [float(min(c["from"])), float(max(c["from"]))]
            c["S_crystal"] = float(np.mean(c["S_crystal"]))
            c["S_layering"] = float(np.mean(c["S_layering"]))
    return out


def print_table(d, study):
    rows = [("scene", "start", "seed", "figure +- err (tau)", "from t", "out/work", "layers", "occupancy", "S_lat", "S_cryst",
             "S_layer", "rms v_y", "state (since t)")]
    for r in study:
        h = headline(r["scene"])
        e = r["end"]
        rows.append((r["scene"], r["start"], str(r["seed"]), f"{r[h]:.4f} +- {r[h + '_err']:.4f} ({r[h + '_tau']:.1f})",
                     f"{r['average_from_time']:g}",
                     f"{r['heat_extracted_over_work']:.3f}" if "heat_extracted_over_work" in r else "-",
                     str(e["layers"]), f"{min(e['occupancy'], default=0)}-{max(e['occupancy'], default=0)}",
                     f"{e['S_lattice_max']:.0f}", f"{e['S_crystal']:.0f}", f"{e['S_layering']:.0f}", f"{e['vy_rms']:.2g}",
                     f"{r['state']} ({r['state_from']:g})"))
    widths = [max(len(x[c]) for x in rows) for c in range(len(rows[0]))]
    lines = ["  ".join(x[c].ljust(widths[c]) for c in range(len(x))) for x in rows]
    lines.insert(1, "-" * len(lines[0]))
    d.log("\n" + "\n".join(lines))
    return lines


def picture(d, study, snaps):
    plt = d.pyplot()
    scenes = list(dict.fromkeys(r["scene"] for r in study))
    states = {}
    for (scene, start), (parts, rec) in snaps.items():
        states.setdefault((scene, rec["state"]), (start, parts, rec))
    shown = list(states.items())[:8]
    ncol = max(len(scenes), 4)
    nrow = 1 + (len(shown) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 3.6 * nrow), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        h = headline(scene)
        for r in study:
            if r["scene"] != scene or not r["windows"]:
                continue
            w = r["windows"]
            tm = 0.5 * (np.array(w["t_lo"]) + np.array(w["t_hi"]))
            ax.plot(tm, w[h], STYLES.get(r["seed"], "-"), color=COLOURS[r["start"]], lw=1,
                    label=r["start"] if r["seed"] == 1 else None)
        ax.set_title(f"{scene}: {h} per window", fontsize=9)
        ax.set_xlabel("time")
        ax.legend(fontsize=7)
    for ax in axes[0][len(scenes):]:
        ax.axis("off")
    flat = [ax for row in axes[1:] for ax in row]
    for ax, ((scene, state), (start, parts, rec)) in zip(flat, shown):
        if scene.startswith("heatflow"):
            draw_channel(ax, parts, parts["internal_energy"], WIDTH, "coolwarm", 0.93, 1.07, "e (= T)", size=14)
        else:
            draw_channel(ax, parts, parts["velocities"][:, 0], WIDTH, "coolwarm", -0.55, 0.55, "v_x", size=14)
        ax.set_title(f"{scene}, {start}: {state}\nt = {rec['t_end']:g}, S_cryst {rec['end']['S_crystal']:.0f}, "
                     f"S_layer {rec['end']['S_layering']:.0f}", fontsize=8)
    for ax in flat[len(shown):]:
        ax.axis("off")
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
