#!/usr/bin/env python3
"""lyapunov_couette: the leading Lyapunov exponent and a partial spectrum (K = 20) of the viscous Couette flow,
beside the nonequilibrium expectation (issue 13, beyond the seed).

share/scenes/couette.opts: 240 smoothed particles of an ideal gas between walls moving at -0.5 and +0.5 (width
24, gap 15, both walls at T = 1, eta = kappa = 1, Lucy h = 2, RK4 dt = 0.05). Phase space: 240 x 5 = 1200
dimensions (the 144 wall particles are prescribed: none). K = 20 tangent vectors give the 20 largest exponents;
compression_rate is <tr J> over all 1200 dimensions, from the equations (lyapunov/trace.c: a pair sweep of the
Jacobian's diagonal, integrated over the steps), which is the sum of all 1200 exponents (Liouville; the tests
check that identity with the full spectrum of small viscous systems, tests/python/test_lyapunov.py).

The expectation. For a thermostatted molecular system in a steady state, the sum of all exponents is the mean
phase-space compression and equals -Q/(kT): the heat Q the thermostat (here: the walls) removes per unit time at
temperature T, in units of k. This SPAM model is not such a system: its particles' internal energy e holds the
molecular degrees of freedom, and the continuum's own viscosity and conduction are dissipative terms of its
equations of motion. Its compression is the relaxation of velocity and temperature differences between
neighbours by the smoothed viscous and conductive fluxes, per particle
    tr J_i = [eta (dim + 1 - 2/dim) + eta_V + kappa dT/de] Sigma_i + (dP/de / 2 rho^2) drho_i/dt,
    Sigma_i ~ -(m^2 / rho^3) sum_j w'(r_ij)^2   (transport.h states Sigma_i exactly),
with the pressure part averaging to zero in a steady state. It does not depend on the shear: it is there at rest.
The driver reports it beside -Q/(kT), beside the estimate of the sum over a triangular lattice of the fluid's
density (theory), and beside the same channel with the walls at rest; the difference shear - rest is the only
part that could be compared with -Q/(kT).

Measured (full, T = 300 of sums from t = 100): lambda_1 = 0.058 +- 0.015, 8 of the 20 positive, their sum -0.006
(Kaplan-Yorke 19.8 from these 20); <tr J> = -397.7 +- 0.12 per unit time (-1.66 per particle), the lattice
estimate -460; Q = 1.21 (the seed 1.17), so -Q/kT = -1.21: the model's compression is 329 times the entropy
production. With the walls at rest <tr J> = -400.3 +- 0.17: shear - rest = +2.6 +- 0.2, of the size of Q/kT but of
the other sign. The shear changes the particles' arrangement (Sigma_i is a sum over the neighbours' distances),
and that, not the heat removed, is what moves the compression. --quick (T = 8, the start still relaxing): lambda_1
0.24, <tr J> -402.2, rest -402.8, Q 1.77.

Full: 8,000 steps (sums and averages after t = 100, T = 300), the rest run with K = 1 likewise. --quick: 200
steps (after t = 2, T = 8), about 12 s.

Figures and bands:
  lyapunov_max                the largest exponent                          0.02 .. 5 (chaos)
  lyapunov_partial_sum        the sum of the 20 largest                      reported (--quick 3.5, full -0.006)
  compression_rate            <tr J>, all 1200 dimensions                    < 0 (contracting)
  compression_over_lattice    compression / the lattice estimate (theory)    0.7 .. 1.3
  heat_extracted              Q, both walls (the seed 1.17)                  reported
  minus_Q_over_kT             -Q / (k T_wall), T_wall = 1                    reported
  compression_over_minus_Q_kT compression_rate / (-Q/kT)                     > 50 (the model's compression is not
                              the entropy production)
  compression_rest            <tr J> with the walls at rest (K = 1)         within 10% of compression_rate
  compression_shear_minus_rest  beside -Q/kT, with the two runs' errors       reported (+2.6 against -1.2)
  seconds_per_time, cost_ratio  K = 0, 1, 20; the ratio to K = 0 (2K + 1 RHS evaluations per evaluation)

Picture (OUT/lyapunov_couette.png): left, the 20 exponents against their index; middle, the running leading
exponent and partial sum against time; right, the compression rates against -Q/kT on a symmetric log scale.

    /usr/bin/python3 drivers/python/lyapunov_couette.py [--quick] [--out DIR] [--gallery]
"""
import json
import math
import sys

import numpy as np

from _common import Driver

K = 20
WIDTH, GAP, NFLUID, H, ETA, ETA_V, KAPPA, MASS, T_WALL = 24.0, 15.0, 240, 2.0, 1.0, 0.0, 1.0, 1.0, 1.0


def lucy_dw(r, h):
    """w'(r) of Lucy's 2D weight function (5 / (pi h^2)) (1 + 3 r/h) (1 - r/h)^3."""
    return -(60.0 * r / (math.pi * h ** 4)) * (1.0 - r / h) ** 2 if r < h else 0.0


def lucy_w(r, h):
    return (5.0 / (math.pi * h * h)) * (1.0 + 3.0 * r / h) * (1.0 - r / h) ** 3 if r < h else 0.0


def lattice_estimate():
    """sum_i tr J_i for NFLUID particles on a triangular lattice of the bulk's number density (the shear's
    velocities do not enter Sigma_i; A_i = 0 by symmetry): -(2 eta + eta_V + kappa m) m^2 / rho^3 sum_j w'^2."""
    n = NFLUID / (WIDTH * GAP)
    s = math.sqrt(2.0 / (math.sqrt(3.0) * n))
    dw2, rho = 0.0, 0.0
    for i in range(-8, 9):
        for j in range(-8, 9):
            r = math.hypot(i * s + (j % 2) * s / 2.0, j * s * math.sqrt(3.0) / 2.0)
            rho += MASS * lucy_w(r, H)
            if r > 0:
                dw2 += lucy_dw(r, H) ** 2
    cv = ETA * (2 + 1 - 2.0 / 2) + ETA_V + KAPPA * MASS  # dT/de = m for the ideal gas (kT = m e)
    return -NFLUID * cv * MASS ** 2 * dw2 / rho ** 3, rho


def main():
    d = Driver("lyapunov_couette", __doc__)
    steps, transient = (200, 2.0) if d.quick else (8000, 100.0)
    common = {"ts_max_steps": steps, "spam_lyapunov_transient": transient, "spam_average_after": transient}
    with d.simulation("couette", dict(common, spam_lyapunov=K), label="shear") as sim:
        s = d.run(sim)
    f = s["figures"]
    lam = np.array(f["exponents"])
    series = json.loads(open(d.summary_path("shear")).read()).get("lyapunov", {}) if d.rank == 0 else {}
    d.figure("lyapunov_max", s, band=(0.02, 5.0), note=f"+- {f['lyapunov_max_err']:.2g}")
    d.figure("lyapunov_partial_sum", value=float(lam.sum()), note=f"the {K} largest of {f['lyapunov_phase_dimension']:g}")
    d.figure("kaplan_yorke_dimension", s, note=f"a lower bound when every partial sum of the {K} is >= 0")
    comp = d.figure("compression_rate", s, band=(None, 0.0), note=f"+- {f['compression_rate_err']:.2g}: sum of all 1200 exponents")
    est, rho = lattice_estimate()
    d.figure("compression_over_lattice", value=comp / est, theory=1.0, band=(0.7, 1.3),
             note=f"lattice estimate {est:.1f} (rho = {rho:.3f}, (2 eta + kappa m) m^2/rho^3 sum w'^2 per particle)")
    Q = d.figure("heat_extracted", s, seed=1.17)
    mq = d.figure("minus_Q_over_kT", value=-Q / T_WALL, note="the thermostatted-MD expectation for the sum of all exponents")
    d.figure("compression_over_minus_Q_kT", value=comp / (-Q / T_WALL), band=(50.0, None),
             note="the SPAM equations' own dissipation, not the entropy production Q/kT")

    with d.simulation("couette", dict(common, spam_lyapunov=1, spam_wall_velocity=[0.0, 0.0]), label="rest") as sim:
        r = d.run(sim)
    rest = d.figure("compression_rest", value=r["figures"]["compression_rate"], band=(1.1 * comp, 0.9 * comp), note=f"+- {r['figures']['compression_rate_err']:.2g}: the walls at rest")
    err = math.hypot(f["compression_rate_err"], r["figures"]["compression_rate_err"])
    d.figure("compression_shear_minus_rest", value=comp - rest, theory=mq, note=f"+- {err:.2g} (two runs' errors)")
    d.figure("heat_extracted_rest", value=r["figures"].get("heat_extracted"), note="no shear: the start relaxing (to 0 in a long run)")

    cost = {}
    for k in (0, 1, K):
        if k == K:
            cost[k] = s["cost"]["wall_seconds"] / s["figures"]["time"]
            continue
        with d.simulation("couette", {"ts_max_steps": 50 if d.quick else 400, "spam_lyapunov": k, "spam_lyapunov_transient": 0},
                          label=f"cost_K{k}") as sim:
            c = d.run(sim)
        cost[k] = c["cost"]["wall_seconds"] / c["figures"]["time"]
    for k in (0, 1, K):
        d.figure("seconds_per_time", value=cost[k], label=f"K{k}")
        if k:
            d.figure("cost_ratio", value=cost[k] / cost[0], label=f"K{k}", note=f"2K + 1 = {2 * k + 1} RHS evaluations")
    if d.rank == 0:
        picture(d, lam, series, comp, f["compression_rate_err"], rest, mq, est)
    return d.finish()


def picture(d, lam, series, comp, comp_err, rest, mq, est):
    plt = d.pyplot()
    fig, (ax, bx, cx) = plt.subplots(1, 3, figsize=(15, 4.6))
    i = np.arange(1, lam.size + 1)
    ax.plot(i, lam, "o-", ms=4)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("index i")
    ax.set_ylabel("lambda_i")
    ax.set_title(f"Couette flow, 240 particles: the {lam.size} largest of 1200 exponents", fontsize=9)
    t = np.array(series.get("t", []))
    run = np.array(series.get("exponents", []))
    if run.size:
        bx.plot(t, run[:, 0], label="lambda_1 (running)")
        bx.plot(t, run.sum(axis=1), label=f"sum of {run.shape[1]} (running)")
        bx.set_xlabel("time")
        bx.legend(fontsize=8)
        bx.set_title("convergence", fontsize=9)
    names = ["<tr J> shear", "<tr J> rest", "lattice estimate", "shear - rest", "-Q/kT"]
    vals = [comp, rest, est, comp - rest, mq]
    cx.barh(names, vals, color=["tab:blue", "tab:green", "tab:gray", "tab:purple", "tab:red"])
    for y, v in enumerate(vals):
        cx.text(v, y, f" {v:.3g} ", va="center", ha="right" if v < 0 else "left", fontsize=8)
    cx.set_xscale("symlog", linthresh=1.0)
    cx.errorbar([comp], [0], xerr=[comp_err], fmt="none", color="k")
    cx.axvline(0.0, color="k", lw=0.6)
    cx.set_title("phase-space compression per unit time (symlog)", fontsize=9)
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
