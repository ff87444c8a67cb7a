#!/usr/bin/env python3
"""Draw the lattice shear-stability map of seed section 6.1 from lattice_stability's JSON summary
(lattice_stability -summary FILE): for each lattice, the shear modulus 2 dE / gamma^2 of the finite shear
against the range h for the three weight functions, along the bonds (solid) and between them (dashed), and
under it the two verdicts per weight function: the shear test and the phonons over the Brillouin zone
(green stable, i.e. a spurious solid; red unstable; grey neutral, no neighbours in range).

    plot_lattice_stability.py SUMMARY.json PICTURE.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

COLOURS = {"lucy": "tab:blue", "cusp": "tab:orange", "monaghan": "tab:green"}
VERDICT = {"unstable": 0, "neutral": 1, "stable": 2}
VERDICT_MAP = ListedColormap(["#d62728", "#d9d9d9", "#2ca02c"])
DIAG_NAME = {"square": "45°", "triangular": "30°"}


def main(summary_path, picture_path):
    with open(summary_path) as f:
        summary = json.load(f)
    rows, opts = summary["rows"], summary["options"]
    lattices = list(dict.fromkeys(r["lattice"] for r in rows))
    kernels = list(dict.fromkeys(r["kernel"] for r in rows))
    fig, axes = plt.subplots(2, len(lattices), figsize=(6.5 * len(lattices), 8), squeeze=False, sharex=True,
                             gridspec_kw={"height_ratios": [3, 1.3], "hspace": 0.08})
    for col, lattice in enumerate(lattices):
        top, strip = axes[0][col], axes[1][col]
        grid, labels = [], []
        for kernel in kernels:
            rs = sorted((r for r in rows if r["lattice"] == lattice and r["kernel"] == kernel), key=lambda r: r["h"])
            if not rs:
                continue
            h = [r["h"] for r in rs]
            for o, style in ((0, "-"), (1, "--")):
                g = [2.0 * r["de"][o] / r["strain"] ** 2 for r in rs]
                top.plot(h, g, style, color=COLOURS.get(kernel), lw=1.4 if o == 0 else 1.1)
            step = h[1] - h[0] if len(h) > 1 else 0.05
            for what in ("shear", "dispersion"):
                grid.append([VERDICT[r[what]] for r in rs])
                labels.append(f"{kernel} {'shear' if what == 'shear' else 'phonons'}")
            extent = (h[0] - step / 2, h[-1] + step / 2)
        top.axhline(0.0, color="k", lw=0.6)
        top.set_yscale("symlog", linthresh=1e-2)
        top.set_ylabel(r"shear modulus $2\,\Delta E/\gamma^2$ per particle")
        note = ", isotropic: dashed under solid" if lattice == "triangular" else ""
        top.set_title(f"{lattice} lattice (between bonds = {DIAG_NAME.get(lattice, 'diagonal')}{note})", fontsize=10)
        top.grid(True, which="major", alpha=0.3)
        strip.imshow(grid, aspect="auto", cmap=VERDICT_MAP, vmin=0, vmax=2, interpolation="nearest",
                     extent=(extent[0], extent[1], len(grid) - 0.5, -0.5))
        strip.set_yticks(range(len(labels)))
        strip.set_yticklabels(labels, fontsize=8)
        for y in range(1, len(labels) // 2):
            strip.axhline(2 * y - 0.5, color="w", lw=2)
        strip.set_xlabel("range h of the weight function (lattice spacing 1 square, 1.075 triangular)")
    handles = [Line2D([], [], color=COLOURS.get(k), lw=1.4, label=k) for k in kernels]
    handles += [Line2D([], [], color="k", lw=1.4, label="along bonds"),
                Line2D([], [], color="k", lw=1.1, ls="--", label="between bonds")]
    handles += [Patch(color=VERDICT_MAP(2), label="stable (resists shear: spurious solid)"),
               Patch(color=VERDICT_MAP(0), label="unstable"), Patch(color=VERDICT_MAP(1), label="neutral (no neighbours)")]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, frameon=False)
    fig.suptitle(f"Lattice shear stability (seed 6.1): simple shear $\\gamma$ = {opts['strain']:g}, phonons on a "
                 f"{opts['nk']}x{opts['nk']} zone grid, $\\phi = w$; {len(rows)} cases in {summary['wall_seconds']:.2f} s",
                 fontsize=11)
    fig.subplots_adjust(left=0.1, right=0.98, top=0.92, bottom=0.15, wspace=0.28)
    fig.savefig(picture_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
