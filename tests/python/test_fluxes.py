"""Irving-Kirkwood fluxes across planes (monitor/fluxes.c) and the hybrid channel (issue 14): the fluxes against
the walls' own figures, zero shear at rest, 2 ranks against 1, and the hybrid channel's balances and flux
continuity on short averaged runs (the long runs are drivers/python/hybrid_channel.py's).

    PYTHONPATH=BUILD/python /usr/bin/python3 -m pytest -q tests/python/test_fluxes.py
"""
import json
import math

import pytest

import spam
from conftest import SCENES, run_python

COUETTE = str(SCENES / "couette.opts")
HYBRID_COUETTE = str(SCENES / "hybrid_couette.opts")


def combined(*errs):
    return math.sqrt(sum(e * e for e in errs))


# In a steady all-SPAM Couette flow momentum is conserved pair by pair, so the time-averaged IK sigma_xy on every
# plane times the width is the walls' momentum transfer; both are time averages of the same run, each with its
# error from its own autocorrelation time.
def test_couette_ik_shear_is_the_walls_momentum_transfer():
    with spam.Simulation(COUETTE, ts_max_steps=4000, spam_average_after=50, spam_flux_planes=10) as sim:
        sim.solve()
        f = sim.figures()
    wall, wall_err = f["wall_momentum_transfer"], f["wall_momentum_transfer_err"]
    width = 24.0
    ik, ik_err = f["ik_momentum_transfer"], f["ik_momentum_transfer_err"]
    mid, mid_err = f["ik_sigma_xy_mid"] * width, f["ik_sigma_xy_mid_err"] * width
    assert 0 < wall_err < 0.05 * wall and 0 < ik_err < 0.05 * ik
    assert abs(ik - wall) <= 3 * combined(ik_err, wall_err), (ik, ik_err, wall, wall_err)
    assert abs(mid - wall) <= 3 * combined(mid_err, wall_err), (mid, mid_err, wall, wall_err)
    # the profile: every plane within its errors of the planes' mean plus a 3% allowance for the slow transient
    prof, err = f["sigma_xy_profile"], f["sigma_xy_profile_err"]
    assert len(prof) == len(err) == len(f["flux_profile_y"]) == 10
    for s, e in zip(prof, err):
        assert abs(s - f["ik_sigma_xy_mean"]) <= 3 * e + 0.03 * f["ik_sigma_xy_mean"], (prof, err)
    # the normal stress is a pressure, the same on every plane
    assert f["ik_sigma_yy_mean"] < 0


# A uniform periodic fluid with no mean flow carries no mean shear flux: a jittered 12 x 12 lattice of an inviscid
# ideal gas (e = 1) with random velocities (kinetic energy 36, no net momentum), planes over the whole periodic box;
# its pressure (rho e = 1 plus the kinetic part) the same on every plane. Inviscid, the motion stays: with viscosity
# it dies within a few time units and leaves the particles in a disordered arrangement that holds a small static
# shear stress of its own (5 errors from zero at rest from a jittered lattice), so the gas is kept moving.
def test_uniform_fluid_has_no_mean_shear():
    opts = dict(spam_scene="lattice", spam_dim=2, spam_lattice="square", spam_lattice_n=(12, 12), spam_lattice_spacing=1, spam_lattice_jitter=0.1, spam_kernel="lucy", spam_h=2, spam_eos="ideal",
                spam_e0=1, spam_kinetic_energy=36, spam_eta=0, spam_kappa=0, spam_seed=3, ts_type="rk", ts_rk_type=4, ts_dt=0.05, ts_max_steps=1000, spam_average_after=5, spam_flux_planes=6,
                spam_flux_range=(0, 12), spam_flux_every=2)
    with spam.Simulation(**opts) as sim:
        sim.solve()
        f = sim.figures()
    s, e = f["ik_sigma_xy_mean"], f["ik_sigma_xy_mean_err"]
    P = -f["ik_sigma_yy_mean"]
    assert P > 1.0  # rho e = 1 for this gas, plus the kinetic part
    assert e > 0 and abs(s) <= 3 * e and abs(s) < 0.01 * P, (s, e, P)
    # the pressure is the same on every plane, those whose pairs cross the periodic boundary (as images) included
    for v, ve in zip(f["sigma_yy_profile"], f["sigma_yy_profile_err"]):
        assert abs(v + P) <= 3 * ve + 0.01 * P, (f["sigma_yy_profile"], P)


# Serial = 2 ranks: a pair across the rank boundary is counted once (half on each side), so the profiles agree to
# rounding (1e-10 relative, the accumulated sums' order differing).
def test_fluxes_two_ranks_equal_serial(tmp_path):
    code = f"""
        import json, spam
        with spam.Simulation({HYBRID_COUETTE!r}, ts_max_steps=300, spam_average_after=2, spam_flux_every=5) as sim:
            sim.solve()
            f = sim.figures()
        if spam.comm_world()[0] == 0:
            json.dump({{k: f[k] for k in ("sigma_xy_profile", "sigma_yy_profile", "heat_flux_profile")}}, open("out.json", "w"))
    """
    runs = {}
    for n in (1, 2):
        run_python(tmp_path, code, nproc=n, timeout=120)
        runs[n] = json.loads((tmp_path / "out.json").read_text())
    for k in runs[1]:
        scale = max(abs(v) for v in runs[1][k])
        for a, b in zip(runs[1][k], runs[2][k]):
            assert abs(a - b) <= 1e-10 * scale, (k, runs[1][k], runs[2][k])


# The hybrid channel on a short averaged run: the walls' total momentum transfer equals the bulk's momentum change
# (pair by pair: atom-fluid and atom-wall pairs too), the energy accounting closes with the pair potential in the
# bulk's energy (E + wall work - heat extracted, to RK4's accuracy), and sigma_xy is continuous across both
# interfaces within the stated band (3 errors, or 5% of the mean).
def test_hybrid_couette_balances_and_continuity():
    with spam.Simulation(HYBRID_COUETTE, ts_max_steps=3000, spam_average_after=50) as sim:
        sim.solve()
        f = sim.figures()
    assert f["unstable"] == 0
    assert f["momentum_balance_error"] <= 1e-10
    assert f["energy_accounting_error_rel"] <= 1e-6
    for side in ("lower", "upper"):
        j, e = f[f"momentum_flux_jump_rel_{side}"], f[f"momentum_flux_jump_rel_{side}_err"]
        assert e > 0 and abs(j) <= max(3 * e, 0.05), (side, j, e)
    # the atoms are there and the strip's planes see them
    assert max(f["slab_density_atom"]) > 0.3 and f["slab_density_atom"][0] == 0


# Observing the fluxes runs the passes on the sequencer's own arrays: every other figure of a run is the same bits
# with and without the planes.
def test_planes_change_no_other_figure():
    figs = []
    for planes in (0, 6):
        with spam.Simulation(COUETTE, ts_max_steps=300, spam_average_after=2, spam_flux_planes=planes, spam_flux_every=3) as sim:
            sim.solve()
            figs.append(sim.figures())
    plain, with_planes = figs
    assert "sigma_xy_profile" in with_planes and "sigma_xy_profile" not in plain
    for k, v in plain.items():
        if k not in ("wall_seconds",) and not k.startswith("cost"):
            assert with_planes[k] == v, k
