"""A Lyapunov run says whether its exponents have converged: exponents_drift is the spectrum at the end less the
spectrum half way through the averaging window, so the spectrum of a run stopped at that half-way time is the end's
less the drift; lyapunov_unconverged counts the exponents that moved more than 1% of lyapunov_max in the second half,
and lyapunov_not_converged names the figures that rest on them (lyapunov16 over t = 50 is far from converged)."""
import numpy as np
import pytest

import spam
from conftest import SCENES

SCENE = str(SCENES / "lyapunov16.opts")  # dt 0.05, transient t = 10


def figures(steps):
    with spam.Simulation(options_file=SCENE, ts_max_steps=steps) as sim:
        sim.solve()
        return sim.figures()


def test_drift_is_the_second_half_of_the_window():
    end, half = figures(1200), figures(700)  # window 10..60, its middle at t = 35 (step 700)
    assert end["lyapunov_half_time"] == pytest.approx(35.0, abs=1e-9)
    e_end, drift, e_half = np.array(end["exponents"]), np.array(end["exponents_drift"]), np.array(half["exponents"])
    assert drift.shape == e_end.shape == e_half.shape
    assert np.abs(e_end - drift - e_half).max() < 1e-12
    moved = int(np.sum(np.abs(drift) > 0.01 * abs(end["lyapunov_max"])))
    assert moved > 0 and end["lyapunov_unconverged"] == moved
    assert "lyapunov_near_zero" in end["lyapunov_not_converged"] and "run longer" in end["lyapunov_not_converged"]
