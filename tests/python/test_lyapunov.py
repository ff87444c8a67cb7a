"""The Lyapunov module (issue 13): tangent vectors integrated in the same TS solve, re-orthonormalised by
CholeskyQR2, on the seed's 16-particle ideal gas (share/scenes/lyapunov16.opts, section 9) and periodic36.

    PYTHONPATH=BUILD/python /usr/bin/python3 -m pytest -q tests/python/test_lyapunov.py
"""
import json

import numpy as np
import pytest

import spam
from conftest import PERIODIC36, SCENES, run_python

L16 = str(SCENES / "lyapunov16.opts")
STEPS = 2000  # t = 100 with dt = 0.05; the sums start after the transient t = 10: T = 90


def spectrum(**kw):
    with spam.Simulation(L16, **kw) as sim:
        sim.solve()
        f = sim.figures()
    return np.array(f["exponents"]), f


@pytest.fixture(scope="module")
def two_seeds():
    """The full spectrum (80 exponents) of two starts: seeds 1 and 2 (random velocity directions)."""
    return {seed: spectrum(ts_max_steps=STEPS, spam_seed=seed) for seed in (1, 2)}


# (a) the directional difference (-spam_lyapunov_jvp fd; the exact product is the default): two steps 100x apart
# give the same spectrum. Truncation is O(eps^2 |f'''|) and
# rounding O(1e-16 / eps); both are far below 1e-6 at eps = 1e-5 and 1e-7 (measured: 1.7e-9 over 200 steps)

def test_fd_step_does_not_matter():
    a, _ = spectrum(ts_max_steps=200, spam_lyapunov_transient=0, spam_lyapunov_fd_eps=1e-5, spam_lyapunov_jvp="fd")
    b, _ = spectrum(ts_max_steps=200, spam_lyapunov_transient=0, spam_lyapunov_fd_eps=1e-7, spam_lyapunov_jvp="fd")
    assert a.shape == (80,) and a[0] > 0.1
    assert np.max(np.abs(a - b)) < 1e-6 * np.max(np.abs(a)), np.max(np.abs(a - b))


# (a') the exact product (lyapunov/jvp.c, the default) against the directional difference: the same start, the
# same trajectory (the vectors do not disturb it), so the spectra differ only by the difference's error, far
# inside the statistical error, i.e. the spread between the two seeds (measured over 600 steps: max 1e-10; over
# 2000 steps max 1.0e-10 and mean 2.2e-11 against a seed spread of max 0.047 and mean 0.0086). The exact
# product costs a pair sweep per vector instead of two RHS evaluations: its count of pair evaluations is about
# half the difference's (the linearised sweep also skips the pair table and the EOS).

def test_exact_equals_fd(two_seeds):
    a, fa = spectrum(ts_max_steps=600)
    b, fb = spectrum(ts_max_steps=600, spam_lyapunov_jvp="fd")
    spread = np.abs(two_seeds[1][0] - two_seeds[2][0])
    diff = np.abs(a - b)
    assert fa["lyapunov_jvp_exact"] == 1 and fb["lyapunov_jvp_exact"] == 0
    assert diff.max() <= spread.max() and diff.mean() <= spread.mean(), (diff.max(), spread.max())
    assert diff.max() < 1e-7 * a[0], diff.max()
    assert fa["lyapunov_sum"] == pytest.approx(fb["lyapunov_sum"], abs=1e-8)
    assert fa["lyapunov_jvp_evaluations"] == 4 * 600 * 80  # one product per vector and RK4 stage
    assert fb["lyapunov_jvp_evaluations"] == 2 * 4 * 600 * 80  # two RHS evaluations per vector and stage


# (b) Smale pairing lambda_i + lambda_{81-i} = 0 (time-reversible equations). Finite-time exponents scatter
# between starts; the pairing error must be no larger than that scatter (measured at T = 90: pairing max 0.022
# and 0.015, mean 0.0068 and 0.0059; the seeds differ by up to 0.047, 0.0086 on average)

def test_smale_pairing(two_seeds):
    (a, fa), (b, fb) = two_seeds[1], two_seeds[2]
    spread = np.abs(a - b)
    for lam in (a, b):
        pair = np.abs(lam + lam[::-1])
        assert pair.max() <= spread.max(), (pair.max(), spread.max())
        assert pair.mean() <= spread.mean(), (pair.mean(), spread.mean())
        assert pair.max() < 0.1 * lam[0]
    assert np.all(np.diff(a) <= 0)  # largest first


# (c) vanishing exponents. Exactly zero in the limit: 2 (uniform translation, the periodic box) + 2 (their
# conjugates, total momentum) + 2 (the flow direction, time translation, and its conjugate, energy) = 6. The
# seed sees 8 vanishing pairs (16). At T = 90 the small exponents converge like 1/T and form a continuum near 0:
# measured, |lambda| < 2% of lambda_max: 5 and 4 exponents; < 5%: 14 and 15.

def test_near_zero_count(two_seeds):
    for seed, (lam, f) in two_seeds.items():
        assert 3 <= f["lyapunov_near_zero"] <= 8, (seed, f["lyapunov_near_zero"])
        n5 = int(np.sum(np.abs(lam) < 0.05 * lam[0]))
        assert 10 <= n5 <= 20, (seed, n5)
        assert f["lyapunov_near_zero"] == int(np.sum(np.abs(lam) < 0.02 * lam[0]))


# (d) Liouville: with all I = 80 vectors the sum of the exponents is the phase-volume growth, the time average
# of tr J; for the inviscid ideal gas tr J = (1/2) d/dt sum_i ln rho_i (lyapunov/lyapunov.c), computed from the
# densities alone. The two agree far inside the sum's statistical error (measured: 7e-8 against 0.04).

def test_sum_equals_compression(two_seeds):
    for seed, (lam, f) in two_seeds.items():
        assert f["lyapunov_sum"] == pytest.approx(lam.sum(), abs=1e-12)
        diff = abs(f["lyapunov_sum"] - f["compression_rate"])
        assert diff < 1e-3 * f["lyapunov_sum_err"], (seed, diff, f["lyapunov_sum_err"])
        assert diff < 1e-5
        # and both vanish within their errors: the gas neither contracts nor expands on average
        assert abs(f["compression_rate"]) < 3 * f["compression_rate_err"]
        assert f["ks_entropy"] == pytest.approx(lam[lam > 0].sum())
        assert 79 < f["kaplan_yorke_dimension"] <= 80


# (d') the pair sweep's tr J (lyapunov/trace.c, trapezoid over the steps) against the ln rho route, exact in time,
# for the inviscid ideal gas: they differ by the trapezoid rule's O(dt^2) alone (measured 5.6e-7 and 1.0e-6
# against errors 0.042 and 0.036 at T = 90)

def test_sweep_equals_log_density(two_seeds):
    for seed, (lam, f) in two_seeds.items():
        diff = abs(f["compression_rate"] - f["compression_rate_sweep"])
        assert diff < 1e-3 * f["compression_rate_err"], (seed, diff, f["compression_rate_err"])
        assert f["compression_rate_sweep_err"] == pytest.approx(f["compression_rate_err"], rel=1e-2)


# (d'') beyond the ideal gas: viscous (eta, eta_V), conducting (kappa), another EOS, walls, 3D. The sweep's
# diagonal of each particle against a centred difference of the RHS, sum over the particle's components of
# (f_c(u + h e_c) - f_c(u - h e_c)) / 2h (-spam_lyapunov_trace_check, h = 1e-5 (1 + |u_c|): truncation
# O(h^2 f''') and rounding O(1e-16 / h) both ~1e-11; measured 2e-13 .. 6e-11)

VISCOUS = dict(spam_eta=0.5, spam_kappa=0.7)


@pytest.mark.parametrize("extra", [
    {},  # the inviscid ideal gas
    VISCOUS,
    dict(VISCOUS, spam_eta_v=0.3, spam_rho_mean="arithmetic"),
    dict(VISCOUS, spam_eos="gamma"),
    dict(VISCOUS, spam_dim=3, spam_lattice="square", spam_lattice_n=[3, 3, 3], spam_lattice_spacing=1.2),
    "couette",  # fluid-wall pairs: the walls' gradients read the fluid's v and T
], ids=["ideal", "viscous", "bulk_arith", "gamma", "3d", "couette"])
def test_trace_against_difference(extra):
    scene, kw = (SCENES / "couette.opts", {}) if extra == "couette" else (L16, extra)
    with spam.Simulation(str(scene), ts_max_steps=2, spam_lyapunov=1, spam_lyapunov_transient=0,
                         spam_lyapunov_trace_check=True, spam_lyapunov_jvp="fd", **kw) as sim:
        sim.solve()
        f = sim.figures()
    assert f["lyapunov_trace_check_scale"] > 0.1  # something to compare
    assert f["lyapunov_trace_check_err"] < 1e-6 * max(1.0, f["lyapunov_trace_check_scale"]), f
    assert f["lyapunov_trace_check_total"] == pytest.approx(f["lyapunov_trace_check_total_fd"], abs=1e-6)
    if extra:
        assert f["lyapunov_trace_check_total"] < 0  # dissipation contracts phase space


# Liouville beyond the ideal gas: for a viscous conducting periodic system the sum of all 80 exponents is the
# time average of the sweep's tr J (measured over T = 9: -18.391883 and -18.391891, error 0.44: the difference is
# the integrators' (RK4's log det against the trapezoid sum), 8e-6)

def test_sum_equals_compression_viscous():
    lam, f = spectrum(ts_max_steps=200, spam_lyapunov_transient=1, **VISCOUS)
    assert lam.shape == (80,)
    assert f["compression_rate"] == f["compression_rate_sweep"]  # no ln rho route with viscosity
    diff = abs(f["lyapunov_sum"] - f["compression_rate"])
    assert diff < 1e-3 * f["compression_rate_err"], (diff, f["compression_rate_err"])
    assert diff < 1e-5 * abs(f["compression_rate"])
    assert f["compression_rate"] < -10 * f["compression_rate_err"]  # clearly contracting


# what the sweep does not cover is named
def test_trace_not_available_named():
    with spam.Simulation(L16, ts_max_steps=5, spam_lyapunov=1, spam_lyapunov_transient=0, spam_artvisc_alpha=1.0, spam_lyapunov_jvp="fd") as sim:
        sim.solve()
        f = sim.figures()
    assert "artvisc" in f["compression_rate"] and "not available" in f["compression_rate"]
    with pytest.raises(spam.Error, match="-spam_lyapunov_trace_check.*artvisc"):
        spectrum(ts_max_steps=2, spam_lyapunov=1, spam_artvisc_alpha=1.0, spam_lyapunov_trace_check=True, spam_lyapunov_jvp="fd")


# (e) the largest exponent against Benettin's renormalised twin: a second simulation offset by d0 along the
# tangent vector's own starting direction, pulled back to distance d0 after every interval. Linear response:
# they agree to O(d0) (measured 1e-8 relative), for renormalisation every step and every 5 steps.

@pytest.mark.parametrize("every", [1, 5])
def test_largest_against_twin(every):
    steps, d0, transient = 600, 1e-7, 10.0
    with spam.Simulation(L16, ts_max_steps=steps, spam_lyapunov=1, spam_lyapunov_every=every) as a, \
            spam.Simulation(L16, ts_max_steps=steps, spam_lyapunov=0) as b:
        order = np.argsort(a.ids)
        ids = a.ids[order]
        with a.view():
            d = a._state_view()[order][:, 5:10].copy()  # the tangent slots follow x, v, e (no ledgers, no history)
        d *= d0 / np.linalg.norm(d)

        def set_b(u):
            b.set_state(x=u[:, :2].copy(), v=u[:, 2:4].copy(), e=u[:, 4].copy(), id=ids)

        set_b(a.state[order] + d)
        total, t0 = 0.0, None
        while a.step_number < steps:
            a.step(every)
            b.step(every)
            diff = b.state[np.argsort(b.ids)] - a.state[np.argsort(a.ids)]
            dist = np.linalg.norm(diff)
            if a.time >= transient - 1e-9:
                if t0 is None:
                    t0 = a.time
                else:
                    total += np.log(dist / d0)
            set_b(a.state[np.argsort(a.ids)] + diff * (d0 / dist))
        a.solve()
        f = a.figures()
        T = a.time - t0
    twin = total / T
    assert f["lyapunov_time"] == pytest.approx(T)
    assert f["lyapunov_max"] > 0.1
    assert twin == pytest.approx(f["lyapunov_max"], rel=1e-5), (twin, f["lyapunov_max"])


# (f) serial = 2 ranks: a 100-step spectrum of periodic36 with 10 vectors (migration, halos and the Gram
# reduction across ranks); measured 1.8e-13

def test_two_ranks_equal_serial(tmp_path):
    code = f"""
        import json, spam
        rank, size = spam.comm_world()
        with spam.Simulation({str(PERIODIC36)!r}, ts_max_steps=100, spam_lyapunov=10) as sim:
            sim.solve()
            f = sim.figures()
            if rank == 0:
                print("EXP", json.dumps(f["exponents"]))
    """
    out = {n: run_python(tmp_path, code, nproc=n, timeout=120).stdout for n in (1, 2)}
    lam = {n: np.array(json.loads(o.split("EXP ")[1].split("\n")[0])) for n, o in out.items()}
    assert lam[1].shape == (10,) and lam[1][0] > 0.1
    assert np.max(np.abs(lam[1] - lam[2])) < 1e-10, lam


# the compression rate of a viscous, conducting system and of the walled Couette flow: 2 ranks = serial (the
# ghosts' densities by the halo, the sum by one reduction)

def test_compression_two_ranks(tmp_path):
    code = f"""
        import json, spam
        rank, size = spam.comm_world()
        out = []
        for scene, kw in (({str(PERIODIC36)!r}, dict(spam_eta=0.5, spam_kappa=0.7, ts_max_steps=100)),
                          ({str(SCENES / "couette.opts")!r}, dict(ts_max_steps=20))):
            with spam.Simulation(scene, spam_lyapunov=2, spam_lyapunov_transient=0, **kw) as sim:
                sim.solve()
                f = sim.figures()
                out.append([f["compression_rate"], f["compression_rate_err"], f["lyapunov_sum"]])
        if rank == 0:
            print("CR", json.dumps(out))
    """
    out = {n: run_python(tmp_path, code, nproc=n, timeout=120).stdout for n in (1, 2)}
    cr = {n: np.array(json.loads(o.split("CR ")[1].split("\n")[0])) for n, o in out.items()}
    assert np.all(cr[1][:, 0] < 0)
    assert np.max(np.abs(cr[1] - cr[2]) / np.abs(cr[1])) < 1e-10, cr


# the tangent vectors do not disturb the trajectory: with RK4 the state is bitwise the one without vectors, and
# with an adaptive pair the tangent slots stay out of the error norm (the same steps)

@pytest.mark.parametrize("adaptive", [False, True])
def test_trajectory_unchanged(adaptive):
    extra = dict(ts_rk_type="5dp", ts_adapt_type="basic", ts_rtol=1e-6, ts_atol=1e-6) if adaptive else {}
    out = {}
    for K in (0, 4):
        with spam.Simulation(str(PERIODIC36), ts_max_steps=150, spam_lyapunov=K, **extra) as sim:
            sim.solve()
            out[K] = (sim.time, sim.state[np.argsort(sim.ids)], sim.cost()["rhs_evaluations"])
    assert out[0][0] == out[4][0] and out[0][2] == out[4][2]
    assert np.array_equal(out[0][1], out[4][1])
    if adaptive:
        assert out[0][0] > 150 * 0.06  # the controller did take longer steps than the fixed 0.05


def test_bad_options():
    with pytest.raises(spam.Error, match="-ts_type leapfrog"):
        spectrum(spam_lyapunov=2, ts_type="leapfrog")
    with pytest.raises(spam.Error, match="exceeds the phase-space dimension 80"):
        spectrum(spam_lyapunov=81)
    with pytest.raises(spam.Error, match="-spam_lyapunov_jvp exact: -spam_eos tait provides no linearisation.*-spam_lyapunov_jvp fd"):
        spectrum(spam_eos="tait")
    with pytest.raises(spam.Error, match="the term artvisc provides no linearisation"):
        spectrum(spam_artvisc_alpha=1)
    with pytest.raises(spam.Error, match="Unknown option foo for -spam_lyapunov_jvp"):
        spectrum(spam_lyapunov_jvp="foo")
    with pytest.raises(spam.Error, match="-spam_lyapunov_every"):
        spectrum(spam_lyapunov_every=0)
