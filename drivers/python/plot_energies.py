#!/usr/bin/env python3
"""Draw a run's energies from its JSON summary (spam -spam_summary FILE): kinetic, internal and total
energy against time, with the run's figures beside the paper's in the title.

    plot_energies.py SUMMARY.json PICTURE.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(summary_path, picture_path):
    with open(summary_path) as f:
        summary = json.load(f)
    series, figures, reference = summary["series"], summary["figures"], summary.get("reference", {})
    t = series["t"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    top.plot(t, series["kinetic"], lw=0.8, label="kinetic")
    top.plot(t, series["internal"], lw=0.8, label="internal")
    if any(abs(p) > 0 for p in series["potential"]):
        top.plot(t, series["potential"], lw=0.8, label="potential")
    top.plot(t, series["total"], lw=1.2, color="k", label="total")
    top.set_ylabel("energy")
    top.legend(loc="center right", fontsize=8)
    rms = figures.get("internal_energy_rms_rel")
    title = f"{summary.get('name', summary['scene'])}: {summary['particles']} particles"
    if rms is not None:
        ref = reference.get("internal_energy_rms_rel")
        title += f", internal-energy fluctuation {100 * rms:.1f}%" + (f" (paper ~{100 * ref:.0f}%)" if ref else "")
    top.set_title(title, fontsize=10)
    e0 = series["total"][0]
    bottom.semilogy(t, [abs(e - e0) / abs(e0) + 1e-17 for e in series["total"]], lw=0.8, color="k")
    bottom.set_ylabel("|E - E0| / E0")
    bottom.set_xlabel("time")
    cost = summary["cost"]
    bottom.set_title(f"energy drift {figures['energy_drift_rel']:.1e}; cost {cost['wall_seconds']:.2f} s, "
                     f"{cost['rhs_evaluations']} RHS, {cost['pair_evaluations']:.2e} pairs", fontsize=8)
    fig.tight_layout()
    fig.savefig(picture_path, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
