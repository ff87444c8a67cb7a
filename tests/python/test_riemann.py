"""drivers/python/riemann.py, the exact Riemann solver the shock-tube driver compares with (no C library
involved): Toro's star-region values (Riemann Solvers and Numerical Methods for Fluid Dynamics, 3rd ed.,
table 4.3, gamma = 1.4) for Sod's problem and his tests 2-5, the wave positions, and the sampled solution
conserving mass and energy and changing momentum by the pressure difference (p_L - p_R) t."""
import sys

import numpy as np
import pytest

from conftest import SOURCE_DIR

sys.path.insert(0, str(SOURCE_DIR / "drivers" / "python"))
from riemann import SOD, RiemannProblem  # noqa: E402

# (left rho, u, p), (right rho, u, p), Toro's p*, u* (table 4.3, five digits)
TORO = [
    (SOD[0], SOD[1], 0.30313, 0.92745),
    ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 0.00189, 0.0),
    ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 460.894, 19.5975),
    ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), 46.0950, -6.19633),
    ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 1691.64, 8.68975),
]


@pytest.mark.parametrize("left,right,p_star,u_star", TORO)
def test_star_region_matches_toro(left, right, p_star, u_star):
    rp = RiemannProblem(left, right, gamma=1.4)
    assert rp.p_star == pytest.approx(p_star, rel=5e-5, abs=5e-6)
    assert rp.u_star == pytest.approx(u_star, rel=5e-5, abs=5e-6)


def test_sod_profile():
    rp = RiemannProblem(*SOD, gamma=1.4)
    assert round(rp.p_star, 5) == 0.30313 and round(rp.u_star, 5) == 0.92745
    assert rp.rho_star_l == pytest.approx(0.42632, abs=5e-6) and rp.rho_star_r == pytest.approx(0.26557, abs=5e-6)
    w = rp.waves()
    assert set(w) == {"left_head", "left_tail", "contact", "right_shock"}
    assert 0.5 + 0.2 * w["right_shock"] == pytest.approx(0.85043, abs=5e-5)
    assert 0.5 + 0.2 * w["left_head"] == pytest.approx(0.26336, abs=5e-5)
    rho, u, p = rp.profile([0.1, 0.6, 0.8, 0.95], 0.2, x0=0.5)
    np.testing.assert_allclose(rho, [1.0, rp.rho_star_l, rp.rho_star_r, 0.125])
    np.testing.assert_allclose(u, [0.0, rp.u_star, rp.u_star, 0.0])
    np.testing.assert_allclose(p, [1.0, rp.p_star, rp.p_star, 0.1])
    # the fan joins the states on both sides continuously
    for s in (w["left_head"], w["left_tail"]):
        a = np.array(rp.sample([s - 1e-9, s + 1e-9]))
        assert np.all(np.abs(a[:, 0] - a[:, 1]) < 1e-7)


def test_sod_conservation():
    """Over [0, 1] at t = 0.2 no wave has left: mass and energy are those of the initial state, momentum
    has grown by (p_L - p_R) t (midpoint rule on 2 x 10^6 cells; the jumps cost O(1/n))."""
    g, t, n = 1.4, 0.2, 2_000_000
    rp = RiemannProblem(*SOD, gamma=g)
    x = (np.arange(n) + 0.5) / n
    rho, u, p = rp.profile(x, t, x0=0.5)
    assert rho.mean() == pytest.approx(0.5 * (1.0 + 0.125), rel=1e-6)
    assert (rho * u).mean() == pytest.approx((1.0 - 0.1) * t, rel=1e-5)
    energy = (0.5 * rho * u * u + p / (g - 1.0)).mean()
    assert energy == pytest.approx(0.5 * (1.0 + 0.1) / (g - 1.0), rel=1e-6)


def test_gamma_two_and_errors():
    """gamma = 2 (spam's ideal EOS P = rho e) solves too; vacuum and bad input are refused."""
    rp = RiemannProblem(*SOD, gamma=2.0)
    fl = rp._f(rp.p_star, rp.rho_l, rp.p_l, rp.c_l)[0]
    fr = rp._f(rp.p_star, rp.rho_r, rp.p_r, rp.c_r)[0]
    assert abs(fl + fr) < 1e-12
    with pytest.raises(ValueError, match="vacuum"):
        RiemannProblem((1.0, -10.0, 0.4), (1.0, 10.0, 0.4))
    with pytest.raises(ValueError):
        RiemannProblem((1.0, 0.0, -1.0), (1.0, 0.0, 1.0))
    with pytest.raises(ValueError):
        RiemannProblem(*SOD, gamma=1.0)
