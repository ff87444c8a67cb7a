#!/usr/bin/env python3
"""lattice_stability: shear stability of square and triangular lattices of smoothed particles (seed 6.1).

The seed's section 5 isomorphism makes a homogeneous smoothed-particle fluid move like molecular dynamics
with the pair potential phi = w, so a lattice of smoothed particles is a spurious solid where that crystal
resists shear. The C program lattice_stability (drivers/lattice_stability.c, libspam/src/analysis/) sweeps
the square and triangular lattices at unit number density, the weight functions lucy, cusp and monaghan and
h = 1.0, 1.05, ..., 3.0: the energy change sum w_ij under simple shear 0.01 along and between the bonds (the
seed's test) with its verdict, and a second verdict from the quasi-harmonic phonons, the dynamical matrix
with phi = w on an nk x nk Brillouin-zone grid. This driver runs it, then checks the map by hand and by
dynamics: a 12x12 lattice of the isentropic fluid (P = rho^2/2, exactly isomorphic to MD with phi = w),
every point displaced by up to +-0.5% of the spacing, at rest, Lucy h = 1.5, RK4 dt = 0.05.

Full: nk = 128, 24x24 lattices for 800 steps. --quick: nk = 32, 12x12 lattices for 400 steps (a few seconds).

Figures and bands:
  verdict_agreement          share of the 246 cells where shear and phonons agree  >= 0.9 (0.935; the shear
                             test sees only k -> 0, the phonons also the zone boundary)
  phonon_stable_shear_unstable  cells stable by phonons but not by shear         0 (small k of the
                             transverse branch is omega^2 = G k^2: phonons stable imply G >= 0)
  one_lattice_stable_fraction  (kernel, h) with exactly one lattice stable (phonons)  >= 0.5 (seed:
                             "usually"); both_stable_fraction, neither_stable_fraction reported
  square_lucy_h1.5_modulus   2 dE / gamma^2 along the bonds                       < 0 (unstable)
  triangular_lucy_h1.5_modulus                                                    > 0 (stable)
  square_lucy_h1.5_de_check  |dE(C) / dE(numpy lattice sum of Lucy's w) - 1|      <= 1e-9
  triangular_lucy_h1.5_sound_ratio  sqrt(omega2_min) / |kmin| over sqrt(G)       0.98 .. 1.02 (the
                             transverse sound speed from the phonons at the grid's smallest k, against the
                             elastic constant; the acoustic branch bends by O((k h)^2) there)
  triangular_rms_growth      largest rms displacement / the jitter's rms          <= 3 (keeps its structure)
  square_rms_growth                                                               >= 20 (does not)
  square_growth_rate_ratio   fitted exponential growth over sqrt(-omega2_min)     0.85 .. 1.15 (the most
                             unstable phonon, k = (0, pi), is a mode of the periodic box)
  LATTICE:energy_drift_rel   of each dynamic run                                  <= 1e-6
  largest_stable_modulus     the largest G of a stable cell (the seed: "negligibly small"), reported

Outputs besides NAME.json: OUT/lattice_stability-map.json and -map.txt, the C program's summary and table.
Picture (OUT/lattice_stability.png): per lattice, the shear modulus against h for the three weight
functions and the two verdicts per cell; the rms displacement of the two dynamic runs against time.

    /usr/bin/python3 drivers/python/lattice_stability.py [--quick] [--out DIR] [--build-dir BUILD] [--gallery]
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from _common import Driver

A_TRIANGULAR = (2 / 3 ** 0.5) ** 0.5  # nearest-neighbour spacing of the triangular lattice at unit density
STRAIN, JITTER, H, EVERY = 0.01, 0.01, 1.5, 10
SPACING = {"square": 1.0, "triangular": A_TRIANGULAR}
MPI_JOB = ("PMIX_", "ORTE_", "OPAL_", "OMPI_MCA_", "OMPI_APP_", "OMPI_COMM_", "OMPI_FIRST_", "OMPI_UNIVERSE_")


def program(d):
    """The lattice_stability binary: in --build-dir, else in the build tree of the imported spam package."""
    builds = [Path(d.args.build_dir).resolve()] if d.args.build_dir else []
    builds.append(Path(d.spam.__file__).resolve().parents[2])
    for b in builds:
        for exe in (b / "lattice_stability", b / "drivers" / "lattice_stability"):
            if os.access(exe, os.X_OK):
                return exe
    raise SystemExit(f"no lattice_stability binary in {', '.join(map(str, builds))}: build it (make lattice_stability)")


def sweep(d, nk):
    """Run the C sweep on rank 0 (a clean environment: not part of this MPI job); its summary rows."""
    summary = d.out / f"{d.name}-map.json"
    cmd = [str(program(d)), "-strain", str(STRAIN), "-nk", str(nk), "-summary", str(summary)]
    env = {k: v for k, v in os.environ.items() if not k.startswith(MPI_JOB)}
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if proc.returncode:
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    (d.out / f"{d.name}-map.txt").write_text(proc.stdout)
    return json.loads(summary.read_text())


def cell(rows, lattice, kernel, h):
    return next(r for r in rows if r["lattice"] == lattice and r["kernel"] == kernel and abs(r["h"] - h) < 1e-9)


def lucy_shear_de(lattice, h, strain):
    """dE per particle under simple shear x' = x + strain y: (1/2) sum over R of w(|FR|) - w(|R|), numpy."""
    a = SPACING[lattice]
    a1, a2 = np.array([a, 0.0]), (np.array([a / 2, a * 3 ** 0.5 / 2]) if lattice == "triangular" else np.array([0.0, a]))
    n = int(h / (a * 0.8)) + 2
    i, j = np.meshgrid(np.arange(-n, n + 1), np.arange(-n, n + 1))
    R = np.outer(i.ravel(), a1) + np.outer(j.ravel(), a2)
    R = R[np.any(R != 0, axis=1)]
    FR = R + strain * np.outer(R[:, 1], [1.0, 0.0])

    def w(r):
        q = np.minimum(r / h, 1.0)
        return 5 / (np.pi * h * h) * (1 + 3 * q) * (1 - q) ** 3

    return 0.5 * float(np.sum(w(np.hypot(*FR.T)) - w(np.hypot(*R.T))))


def verdict_map(d, rows):
    """The verdicts as one line of characters per lattice and kernel: shear / phonons, S U or ."""
    char = {"stable": "S", "unstable": "U", "neutral": "."}
    hs = sorted({r["h"] for r in rows})
    d.log(f"\nverdicts for h = {hs[0]:g} .. {hs[-1]:g} (S stable, U unstable, . neutral), shear over phonons:")
    for lattice in dict.fromkeys(r["lattice"] for r in rows):
        for kernel in dict.fromkeys(r["kernel"] for r in rows):
            rs = sorted((r for r in rows if r["lattice"] == lattice and r["kernel"] == kernel), key=lambda r: r["h"])
            for what in ("shear", "dispersion"):
                d.log(f"  {lattice:10s} {kernel:8s} {what:10s} {''.join(char[r[what]] for r in rs)}")


def dynamics(d, lattice, n, steps):
    """A jittered lattice of the isentropic fluid at rest, Lucy h = 1.5: rms displacement against time."""
    opts = {"spam_name": f"{lattice}_h15", "spam_twin": "none", "spam_lattice": lattice, "spam_lattice_n": f"{n},{n}",
            "spam_lattice_spacing": SPACING[lattice], "spam_h": H, "spam_lattice_jitter": JITTER,
            "spam_kinetic_energy": 0, "ts_max_steps": steps}
    frames = []
    with d.simulation("isomorph", opts, label=lattice) as sim:
        s = d.run(sim, sample=lambda sm: frames.append(d.particles(sm, "positions")), every=EVERY)
    d.figure("energy_drift_rel", s, label=lattice, seed=None, band=(None, 1e-6))
    if d.rank != 0:
        return s, None, None
    x = np.array([f["positions"] for f in frames])
    rms = np.sqrt(np.mean(np.sum((x - x[0]) ** 2, axis=2), axis=1)) / (JITTER * SPACING[lattice] * (2 / 12) ** 0.5)
    return s, np.arange(len(rms)) * EVERY * s["figures"]["dt"], rms


# the map's figures: name, band, theory, note
MAP_FIGURES = [
    ("verdict_agreement", (0.9, None), None, "the shear test sees k -> 0 only; the phonons also the zone boundary"),
    ("phonon_stable_shear_unstable", (0, 0), None, ""),
    ("one_lattice_stable_fraction", (0.5, None), None, 'seed: "usually one or the other ... was stable"'),
    ("both_stable_fraction", None, None, 'seed: "occasionally both were stable"'),
    ("neither_stable_fraction", None, None, 'seed: "or neither was stable"'),
    ("square_lucy_h1.5_modulus", (None, 0), None, ""),
    ("triangular_lucy_h1.5_modulus", (0, None), None, ""),
    ("square_lucy_h1.5_de_check", (None, 1e-9), None, ""),
    ("triangular_lucy_h1.5_sound_ratio", (0.98, 1.02), 1, ""),
    ("largest_stable_modulus", None, None, 'seed: "negligibly small"; the isentropic fluid\'s bulk modulus is 1'),
]


def map_values(rows):
    """The values of MAP_FIGURES from the sweep's rows."""
    sq, tri = cell(rows, "square", "lucy", H), cell(rows, "triangular", "lucy", H)
    stable = {}
    for r in rows:
        stable.setdefault((r["kernel"], r["h"]), []).append(r["dispersion"])
    counts = [v.count("stable") for v in stable.values() if "neutral" not in v]
    return {
        "verdict_agreement": np.mean([r["shear"] == r["dispersion"] for r in rows]),
        "phonon_stable_shear_unstable": sum(r["dispersion"] == "stable" and r["shear"] == "unstable" for r in rows),
        "one_lattice_stable_fraction": counts.count(1) / len(counts),
        "both_stable_fraction": counts.count(2) / len(counts),
        "neither_stable_fraction": counts.count(0) / len(counts),
        "square_lucy_h1.5_modulus": 2 * sq["de"][0] / STRAIN ** 2,
        "triangular_lucy_h1.5_modulus": 2 * tri["de"][0] / STRAIN ** 2,
        "square_lucy_h1.5_de_check": abs(sq["de"][0] / lucy_shear_de("square", H, STRAIN) - 1),
        "triangular_lucy_h1.5_sound_ratio": np.sqrt(tri["omega2_min"]) / np.hypot(*tri["kmin"]) / np.sqrt(tri["modulus"][0]),
        "largest_stable_modulus": max(min(r["modulus"]) for r in rows if r["shear"] == "stable"),
    }


def main():
    d = Driver("lattice_stability", __doc__)
    nk, n, steps = (32, 12, 400) if d.quick else (128, 24, 800)
    summary = sweep(d, nk) if d.rank == 0 else None
    values, rate_theory = {}, None
    if d.rank == 0:
        verdict_map(d, summary["rows"])
        values = map_values(summary["rows"])
        rate_theory = np.sqrt(-cell(summary["rows"], "square", "lucy", H)["omega2_min"])
    for name, band, theory, note in MAP_FIGURES:
        d.figure(name, value=values.get(name), band=band, theory=theory, note=note)

    runs = {lattice: dynamics(d, lattice, n, steps) for lattice in ("triangular", "square")}
    rate = None
    if d.rank == 0:
        t, rms = runs["square"][1:]
        end = int(np.argmax(rms >= 25)) if rms.max() >= 25 else len(rms)  # the exponential phase, before saturation
        window = (rms > 4) & (np.arange(len(rms)) < end)
        rate = float(np.polyfit(t[window], np.log(rms[window]), 1)[0]) if window.sum() >= 3 else float("nan")
    d.figure("triangular_rms_growth", value=runs["triangular"][2].max() if d.rank == 0 else None, band=(None, 3))
    d.figure("square_rms_growth", value=runs["square"][2].max() if d.rank == 0 else None, band=(20, None))
    d.figure("square_growth_rate_ratio", value=rate and rate / rate_theory, theory=1, band=(0.85, 1.15),
             note=f"fitted {rate:.3f} against sqrt(-omega2_min) {rate_theory:.3f}" if d.rank == 0 else "")
    if d.rank == 0:
        picture(d, summary, runs, rate_theory)
    return d.finish()


COLOURS = {"lucy": "tab:blue", "cusp": "tab:orange", "monaghan": "tab:green"}
VERDICT = {"unstable": 0, "neutral": 1, "stable": 2}
DIAG_NAME = {"square": "45°", "triangular": "30°"}


def picture(d, summary, runs, rate_theory):
    plt = d.pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    verdict_colours = ListedColormap(["#d62728", "#d9d9d9", "#2ca02c"])
    rows, opts = summary["rows"], summary["options"]
    lattices = list(dict.fromkeys(r["lattice"] for r in rows))
    kernels = list(dict.fromkeys(r["kernel"] for r in rows))
    fig = plt.figure(figsize=(19, 8))
    grid = fig.add_gridspec(2, 3, height_ratios=[3, 1.3], width_ratios=[1, 1, 0.9], hspace=0.08, wspace=0.28,
                            left=0.07, right=0.98, top=0.92, bottom=0.15)
    for col, lattice in enumerate(lattices):
        top = fig.add_subplot(grid[0, col])
        strip = fig.add_subplot(grid[1, col], sharex=top)
        strips, labels = [], []
        for kernel in kernels:
            rs = sorted((r for r in rows if r["lattice"] == lattice and r["kernel"] == kernel), key=lambda r: r["h"])
            h = [r["h"] for r in rs]
            for o, style in ((0, "-"), (1, "--")):
                top.plot(h, [2.0 * r["de"][o] / r["strain"] ** 2 for r in rs], style, color=COLOURS.get(kernel),
                         lw=1.4 if o == 0 else 1.1)
            step = h[1] - h[0] if len(h) > 1 else 0.05
            for what in ("shear", "dispersion"):
                strips.append([VERDICT[r[what]] for r in rs])
                labels.append(f"{kernel} {'shear' if what == 'shear' else 'phonons'}")
            extent = (h[0] - step / 2, h[-1] + step / 2)
        top.axhline(0.0, color="k", lw=0.6)
        top.set_yscale("symlog", linthresh=1e-2)
        top.set_ylabel(r"shear modulus $2\,\Delta E/\gamma^2$ per particle")
        note = ", isotropic: dashed under solid" if lattice == "triangular" else ""
        top.set_title(f"{lattice} lattice (between bonds = {DIAG_NAME.get(lattice, 'diagonal')}{note})", fontsize=10)
        top.grid(True, which="major", alpha=0.3)
        top.axvline(H, color="0.4", lw=0.8, ls=":")  # the dynamic runs
        top.tick_params(labelbottom=False)
        strip.imshow(strips, aspect="auto", cmap=verdict_colours, vmin=0, vmax=2, interpolation="nearest",
                     extent=(extent[0], extent[1], len(strips) - 0.5, -0.5))
        strip.set_yticks(range(len(labels)))
        strip.set_yticklabels(labels, fontsize=8)
        for y in range(1, len(labels) // 2):
            strip.axhline(2 * y - 0.5, color="w", lw=2)
        strip.set_xlabel("range h of the weight function (lattice spacing 1 square, 1.075 triangular)")

    ax = fig.add_subplot(grid[:, 2])
    for lattice, colour in (("triangular", "tab:green"), ("square", "tab:red")):
        _, t, rms = runs[lattice]
        ax.semilogy(t[1:], rms[1:], color=colour, lw=1.4, label=f"{lattice}, Lucy h = {H}")
    t, rms = runs["square"][1:]
    i = int(np.argmin(np.abs(rms - 8)))
    tt = np.linspace(t[i] - 6, t[i] + 4, 2)
    ax.semilogy(tt, rms[i] * np.exp(rate_theory * (tt - t[i])), "k--", lw=1,
                label=r"$e^{t\sqrt{-\omega^2_{min}}}$ of the phonons")
    ax.axhline(3, color="tab:green", lw=0.7, ls=":")
    ax.axhline(20, color="tab:red", lw=0.7, ls=":")
    ax.set_ylim(0.3, None)
    ax.set_xlabel("time (RK4, dt = 0.05)")
    ax.set_ylabel("rms displacement / rms of the initial jitter")
    ax.set_title(f"jittered {runs['square'][0]['particles']}-particle lattices of the isentropic fluid at rest", fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(True, which="major", alpha=0.3)

    handles = [Line2D([], [], color=COLOURS.get(k), lw=1.4, label=k) for k in kernels]
    handles += [Line2D([], [], color="k", lw=1.4, label="along bonds"),
                Line2D([], [], color="k", lw=1.1, ls="--", label="between bonds")]
    handles += [Patch(color=verdict_colours(2), label="stable (resists shear: spurious solid)"),
                Patch(color=verdict_colours(0), label="unstable"),
                Patch(color=verdict_colours(1), label="neutral (no neighbours)")]
    fig.legend(handles=handles, loc="lower center", ncol=8, fontsize=9, frameon=False)
    fig.suptitle(f"Lattice shear stability (seed 6.1): simple shear $\\gamma$ = {opts['strain']:g}, phonons on a "
                 f"{opts['nk']}x{opts['nk']} zone grid, $\\phi = w$; {len(rows)} cases in {summary['wall_seconds']:.2f} s",
                 fontsize=11)
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
