#!/usr/bin/env python3
"""dense_md: the seed's dense fluid (section 8) by molecular dynamics, its pressure and energy at rho = 1, kT = eps.

Atoms in 2D with phi = 100 eps (1 - (r/sigma)^2)^4 (eps = sigma = m = 1) at unit number density N sigma^2 = V and
kT = eps (share/scenes/dense_md.opts): a square lattice with K = N kT melted and equilibrated by the Gaussian
isokinetic thermostat (K held at N kT) to t = 10, then Newtonian (NVE) for the averages, RK4 dt = 0.002. The NVE
temperature is the one the switch-off leaves (atom_kT, within ~1/sqrt(N) of 1): the seed's quadratic expansions
give the slopes dE/N = 1.5 d(kT) and d(PV/N) = 2.5 d(E/N) at the state. A Nose-Hoover run (tau = 0.2) at N = 256
samples the canonical state at kT = 1 exactly.

Figures, with their bands (the seed: PV/(N eps) = 5.04, E/(N eps) = 1.44):
  N{n}:pv_over_n_eps   P V / (N eps), P V = N kT + (1/2) sum_pairs r.F, time average after t = 10, +- err  4.7 .. 5.4
  N{n}:e_over_n_eps    (K + Phi) / (N eps), the kinetic plus the potential energy per particle           1.35 .. 1.6
  N{n}:atom_kT         the NVE kinetic temperature (reported)
  N{n}:pv_over_n_eps_at_kT1, e_over_n_eps_at_kT1   the two moved to kT = 1 along the seed's slopes
                       (- 3.75 (kT - 1) and - 1.5 (kT - 1))                                           4.85 .. 5.25, 1.40 .. 1.48
  N{n}:energy_drift_rel   E + R (R the thermostat's reservoir) over the run                            <= 1e-5
  nosehoover:pv_over_n_eps, e_over_n_eps, atom_kT at kT = 1 (N = 256)                           4.8 .. 5.3, 1.38 .. 1.5, 0.97 .. 1.03
  collision_diameter   the r with phi(r) = kT = eps, sigma sqrt(1 - 0.01^(1/4))                      0.8269 +- 1e-4 (seed 0.8269)
The size dependence: the same figures at N = 256, 1024 and 4096 (full) or 256 and 1024 (quick, shorter runs).

Picture (OUT/dense_md.png): pv_over_n_eps and e_over_n_eps against 1/N with their errors and the seed's values;
the potential with the collision diameter.

    /usr/bin/python3 drivers/python/dense_md.py [--quick] [--out DIR] [--gallery]
"""
import math
import sys

import numpy as np

from _common import Driver


def main():
    d = Driver("dense_md", __doc__)
    sizes = (256, 1024) if d.quick else (256, 1024, 4096)
    t_end = 30.0 if d.quick else 60.0
    dt = 0.002
    rows = []
    for n in sizes:
        side = int(round(math.sqrt(n)))
        label = f"N{n}"
        opts = {"spam_lattice_n": f"{side},{side}", "spam_kinetic_energy": n, "ts_max_steps": int(round(t_end / dt))}
        with d.simulation("dense_md", opts, label=label) as sim:
            s = d.run(sim, label=label)
        f = s["figures"]
        d.figure("pv_over_n_eps", s, label=label, band=(4.7, 5.4), note=f"+- {f.get('pv_over_n_eps_err', float('nan')):.3g}")
        d.figure("e_over_n_eps", s, label=label, band=(1.35, 1.6), note=f"+- {f.get('e_over_n_eps_err', float('nan')):.2g}")
        d.figure("atom_kT", s, label=label)
        d.figure("energy_drift_rel", s, label=label, band=(None, 1e-5))
        # to kT = 1 along the seed's expansions (d(E/N) = 1.5 d(kT), d(PV/N) = 2.5 d(E/N))
        dkT = f["atom_kT"] - 1.0
        d.figure("pv_over_n_eps_at_kT1", value=f["pv_over_n_eps"] - 3.75 * dkT, seed=5.04, label=label, band=(4.85, 5.25))
        d.figure("e_over_n_eps_at_kT1", value=f["e_over_n_eps"] - 1.5 * dkT, seed=1.44, label=label, band=(1.40, 1.48))
        rows.append((n, f.get("pv_over_n_eps"), f.get("pv_over_n_eps_err"), f.get("e_over_n_eps"), f.get("e_over_n_eps_err"), f.get("atom_kT")))
    # the canonical state at kT = 1 exactly
    nh_steps = 10000 if d.quick else 30000
    with d.simulation("dense_md", {"spam_thermostat": "nosehoover", "spam_thermostat_until": 1e30, "spam_average_after": 4,
                                   "ts_max_steps": nh_steps}, label="nosehoover") as sim:
        s = d.run(sim, label="nosehoover")
    f = s["figures"]
    d.figure("pv_over_n_eps", s, label="nosehoover", band=(4.8, 5.3), note=f"+- {f.get('pv_over_n_eps_err', float('nan')):.3g} (N = 256, kT = 1)")
    d.figure("e_over_n_eps", s, label="nosehoover", band=(1.38, 1.5), note=f"+- {f.get('e_over_n_eps_err', float('nan')):.3g}")
    d.figure("atom_kT", s, label="nosehoover", band=(0.97, 1.03), note=f"+- {f.get('atom_kT_err', float('nan')):.2g}")
    d.figure("thermostat_conserved_drift_rel", s, label="nosehoover", band=(None, 1e-5))
    nh = (f.get("pv_over_n_eps"), f.get("pv_over_n_eps_err"), f.get("e_over_n_eps"), f.get("e_over_n_eps_err"))
    diameter = math.sqrt(1.0 - 0.01 ** 0.25)  # 100 (1 - r^2)^4 = 1
    d.figure("collision_diameter", value=diameter, seed=0.8269, band=(0.8268, 0.8270))
    if d.rank == 0:
        picture(d, rows, nh, diameter)
    return d.finish({"sizes": [dict(zip(("N", "pv", "pv_err", "e", "e_err", "kT"), r)) for r in rows]})


def picture(d, rows, nh, diameter):
    plt = d.pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    inv = np.array([1.0 / r[0] for r in rows])
    for ax, k, ref, name in ((axes[0], 1, 5.04, "P V / (N eps)"), (axes[1], 3, 1.44, "E / (N eps)")):
        y = np.array([r[k] for r in rows], dtype=float)
        e = np.array([r[k + 1] or 0.0 for r in rows], dtype=float)
        ax.errorbar(inv, y, yerr=e, marker="o", label="NVE after isokinetic")
        ax.errorbar([1.0 / 256], [nh[k - 1]], yerr=[nh[k] or 0.0], marker="s", color="tab:green", label="Nose-Hoover, kT = 1")
        ax.axhline(ref, color="tab:red", ls="--", label="seed")
        ax.set_xlabel("1 / N")
        ax.set_title(name)
        ax.legend(fontsize=8)
    r = np.linspace(0.5, 1.0, 200)
    axes[2].plot(r, 100 * (1 - r * r) ** 4)
    axes[2].axhline(1.0, color="0.5", ls=":")
    axes[2].axvline(diameter, color="tab:red", ls="--", label=f"phi = kT at r = {diameter:.4f}")
    axes[2].set_yscale("log")
    axes[2].set_ylim(1e-2, 100)
    axes[2].set_xlabel("r / sigma")
    axes[2].set_title("phi / eps")
    axes[2].legend(fontsize=8)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
