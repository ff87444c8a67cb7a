#!/usr/bin/env python3
"""lyapunov: the Lyapunov spectrum of the seed's section 9 (figure 7) -- 16 smoothed particles of an ideal gas.

share/scenes/lyapunov16.opts: unit masses, Lucy h = 1.5, a perfect triangular lattice of spacing 1 in the
periodic area 4 x 12^(1/2), inviscid, RK4 dt = 0.05, all I = 80 tangent vectors (x, y, v_x, v_y, e of each
particle) integrated with the state and re-orthonormalised every step (CholeskyQR2), sums from t = 10. The
seed's figure gives two initial ratios of internal to kinetic energy, which its text does not state; this driver
runs ratio 1 (total kinetic energy 1, e = 1/16 each: flow as fast as sound) and ratio 10 (e = 0.625: sound three
times faster, nearer the seed's "two-dimensional solid").

The tangent dynamics use the exact Jacobian-vector product of the pair passes (lyapunov/jvp.c, the default);
ratio 1 is run a second time with the centred directional difference of the RHS (-spam_lyapunov_jvp fd), and
the two spectra compared.

Full: 8,000 steps per ratio (T = 390 of sums), cost runs of 400 steps (4,000 for K < 80). --quick: 1,000 steps
(T = 40), 200-step cost runs (2,000 for K < 80; about 30 s in all).

Figures, for each ratio, and their bands:
  lyapunov_max            the largest exponent                               0.05 .. 2 (chaos; reported)
  pairing_max             max_i |lambda_i + lambda_{81-i}| / lambda_max      <= 0.1, --quick 0.15 (the seed: 40
                          Smale pairs; finite-time pairing errors shrink like 1/T)
  sum_minus_compression   |sum of exponents - <tr J>| (Liouville; tr J from the densities alone)
                          <= 1% of the sum's statistical error (RK4's det of the tangent map against the
                          trapezoidal time integral of tr J: measured 2.5e-7 and 8.5e-6 with --quick)
  sweep_minus_log_density |<tr J> by the pair sweep (lyapunov/trace.c, trapezoid over the steps) - <tr J> by
                          the densities| <= 1% of the error (the trapezoid rule's O(dt^2): measured ~1e-6)
  lyapunov_sum            the sum itself, against its statistical error      |sum| <= 3 err (no net contraction)
  near_zero_5pct          exponents with |lambda| < 0.05 lambda_max          reported (the seed: 8 pairs, 16;
                          exactly 6 vanish in the limit: translations, momenta, time and energy)
  kaplan_yorke_dimension, ks_entropy                                         reported
  exact_minus_fd_max      max_i |lambda_i(exact) - lambda_i(fd)| / lambda_max, same start (ratio 1)
                          <= 1e-6 (the difference's own error; the seeds scatter by ~0.1 lambda_max)
  exact_minus_fd_sum, fd_lyapunov_max, fd_pairing_max                       reported beside the exact ones
Cost (ratio 1): wall seconds per unit of simulated time for K = 0, 1, 8, 80 vectors with each product, the
ratio to K = 0 (the directional difference costs 2K + 1 RHS evaluations per evaluation: the 2K + 1 line
drawn), and the exact/fd ratios of the whole run's wall time and of the products' own time (figure
lyapunov_jvp_seconds; at K = 80 the run's time is mostly the K^2 N re-orthonormalisation, shared by both):
<= 1 and <= 0.5 for K = 8 and 80; at K = 1 the fixed costs of a product weigh about one RHS evaluation (reported).
K = 1 and K = 0 at N = 10^4 (the same lattice, -spam_lattice_n 100,100, the same energies per particle: 100
steps, --quick 10), and their ratio.

Picture (OUT/lyapunov.png): left, lambda_i against i for both ratios with -lambda_{81-i} mirrored over it (the
pairing); right, the cost against K.

    /usr/bin/python3 drivers/python/lyapunov.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver

RATIOS = {"ratio1": 1.0 / 16.0, "ratio10": 0.625}  # e0 per particle; kinetic energy 1, 16 particles
LABEL = {"ratio1": "internal/kinetic = 1", "ratio10": "internal/kinetic = 10"}
COST_K = (0, 1, 8, 80)


def main():
    d = Driver("lyapunov", __doc__)
    steps = 1000 if d.quick else 8000
    cost_steps = 200 if d.quick else 400
    spectra = {}
    for label, e0 in RATIOS.items():
        with d.simulation("lyapunov16", {"ts_max_steps": steps, "spam_e0": e0}, label=label) as sim:
            s = d.run(sim)
        f = s["figures"]
        lam = np.array(f["exponents"])
        spectra[label] = lam
        lmax = d.figure("lyapunov_max", s, label=label, band=(0.05, 2.0))
        d.figure("pairing_max", value=float(np.max(np.abs(lam + lam[::-1])) / lmax), label=label,
                 band=(None, 0.15 if d.quick else 0.1),
                 note="the seed: 40 Smale pairs")
        err = f["lyapunov_sum_err"]
        d.figure("sum_minus_compression", value=abs(f["lyapunov_sum"] - f["compression_rate"]), label=label,
                 band=(None, 0.01 * err), note="Liouville: tr J = (1/2) d/dt sum ln rho")
        d.figure("sweep_minus_log_density", value=abs(f["compression_rate_sweep"] - f["compression_rate"]), label=label,
                 band=(None, 0.01 * f["compression_rate_err"]), note="the pair sweep's tr J against (1/2) d/dt sum ln rho")
        d.figure("lyapunov_sum", s, label=label, band=(-3 * err, 3 * err), note=f"+- 3 x {err:.2g}")
        d.figure("near_zero_5pct", value=int(np.sum(np.abs(lam) < 0.05 * lmax)), label=label, seed=16,
                 note="the seed: 8 vanishing pairs; 6 vanish exactly")
        d.figure("kaplan_yorke_dimension", s, label=label)
        d.figure("ks_entropy", s, label=label)
    # the same start with the directional difference: the trajectory is the same, so the spectra differ only by
    # the difference's error
    with d.simulation("lyapunov16", {"ts_max_steps": steps, "spam_e0": RATIOS["ratio1"], "spam_lyapunov_jvp": "fd"},
                      label="ratio1_fd") as sim:
        s = d.run(sim)
    fd = np.array(s["figures"]["exponents"])
    ex = spectra["ratio1"]
    d.figure("exact_minus_fd_max", value=float(np.max(np.abs(ex - fd)) / ex[0]), label="ratio1", band=(None, 1e-6),
             note="same start; the seeds scatter by ~0.1 lambda_max")
    d.figure("exact_minus_fd_sum", value=float(abs(ex.sum() - fd.sum())), label="ratio1")
    d.figure("fd_lyapunov_max", value=float(fd[0]), label="ratio1")
    d.figure("fd_pairing_max", value=float(np.max(np.abs(fd + fd[::-1])) / fd[0]), label="ratio1")
    cost, jvp = {}, {}
    for K in COST_K:
        for how in ("exact", "fd") if K else ("exact",):
            # runs of K < 80 are short: 10 times the steps, so that their wall time is not the timer's noise
            with d.simulation("lyapunov16", {"ts_max_steps": cost_steps * (1 if K == 80 else 10), "spam_lyapunov": K, "spam_lyapunov_transient": 0,
                                             "spam_lyapunov_jvp": how}, label=f"cost_K{K}_{how}") as sim:
                s = d.run(sim)
            cost[K, how] = s["cost"]["wall_seconds"] / s["figures"]["time"]
            jvp[K, how] = s["figures"].get("lyapunov_jvp_seconds", 0.0)
    cost[0, "fd"] = cost[0, "exact"]
    d.figure("seconds_per_time", value=cost[0, "exact"], label="K0")
    for K in COST_K[1:]:
        for how in ("exact", "fd"):
            d.figure("seconds_per_time", value=cost[K, how], label=f"K{K}_{how}")
            d.figure("cost_ratio", value=cost[K, how] / cost[0, "exact"], label=f"K{K}_{how}", note=f"2K + 1 = {2 * K + 1}")
        # at K = 1 a product's fixed costs (two ghost refreshes, their SFs after each list rebuild, the gather
        # of the vectors) weigh as much as an RHS evaluation: reported, not checked
        d.figure("exact_over_fd_wall", value=cost[K, "exact"] / cost[K, "fd"], label=f"K{K}", band=(None, 1.0) if K > 1 else None)
        d.figure("exact_over_fd_jvp", value=jvp[K, "exact"] / jvp[K, "fd"], label=f"K{K}", band=(None, 0.5) if K > 1 else None,
                 note="the products' own time (lyapunov_jvp_seconds)")
    big = {}
    for K in (0, 1):  # N = 10^4: 100 x 100 lattice points, kinetic energy 1/16 and e0 per particle as in the scene
        with d.simulation("lyapunov16", {"ts_max_steps": 10 if d.quick else 100, "spam_lyapunov": K, "spam_lyapunov_transient": 0,
                                         "spam_lattice_n": [100, 100], "spam_kinetic_energy": 10000 / 16.0}, label=f"cost_N1e4_K{K}") as sim:
            s = d.run(sim)
        big[K] = s["cost"]["wall_seconds"] / s["figures"]["time"]
        d.figure("seconds_per_time", value=big[K], label=f"N1e4_K{K}", note=f"{s['particles']} particles")
    d.figure("cost_ratio", value=big[1] / big[0], label="N1e4_K1", note="2K + 1 = 3")
    if d.rank == 0:
        picture(d, spectra, cost)
    return d.finish()


def picture(d, spectra, cost):
    plt = d.pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1.6, 1]})
    for (label, lam), colour in zip(spectra.items(), ("tab:blue", "tab:red")):
        i = np.arange(1, lam.size + 1)
        ax.plot(i, lam, "o", ms=3.5, color=colour, label=LABEL[label])
        ax.plot(i, -lam[::-1], "-", lw=0.7, color=colour, alpha=0.6, label=f"   -lambda(81 - i): Smale pairs")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("index i")
    ax.set_ylabel("Lyapunov exponent lambda_i")
    ax.set_title("16 smoothed particles, ideal gas, Lucy h = 1.5, periodic 4 x 12^(1/2): 80 exponents", fontsize=9)
    ax.legend(fontsize=8)
    K = np.array(COST_K[1:], dtype=float)
    for how, mark in (("exact", "o-"), ("fd", "s--")):
        bx.loglog(K, [cost[k, how] / cost[0, how] for k in COST_K[1:]], mark, label=f"{how} JVP: wall time / (K = 0)")
    bx.loglog(K, 2 * K + 1, "k:", label="2K + 1 RHS evaluations")
    bx.set_xlabel("tangent vectors K")
    bx.set_ylabel("cost relative to no vectors")
    bx.set_title("cost of the tangent vectors: exact and directional-difference JVP", fontsize=9)
    bx.legend(fontsize=8)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
