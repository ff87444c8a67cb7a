"""SIGINT (Ctrl-C) and SIGTERM during solve(), run() and step(): the run stops after a whole step on every rank,
KeyboardInterrupt follows with the simulation consistent (its energy still the conserved one, its step count where
it stopped), it can go on (step(), a further solve()), the summary says "stopped", and Python's own handler is back
afterwards."""
import json
import os
import signal
import threading
import time

import pytest

import spam
from conftest import run_python


def sigint_later(seconds):
    t = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_solve_stops_on_sigint_and_continues(tmp_path, periodic36):
    before = signal.getsignal(signal.SIGINT)
    summary = tmp_path / "s.json"
    with spam.Simulation(periodic36, ts_max_steps=10**8, spam_summary=str(summary)) as sim:
        sim.setup()
        e0 = sim.energies()["total"]
        sigint_later(0.3)
        with pytest.raises(KeyboardInterrupt, match="SIGINT"):
            sim.solve()
        k = sim.step_number
        assert 0 < k < 10**8
        assert signal.getsignal(signal.SIGINT) is before  # Python's handler restored
        # the state is a whole step's: the energy is the conserved one (RK4 at dt 0.05 keeps it to ~1e-8)
        assert abs(sim.energies()["total"] - e0) < 1e-6 * abs(e0)
        fig = json.loads(summary.read_text())["figures"]
        assert fig["stopped"] == f"SIGINT at step {k}" and int(fig["steps"]) == k
        # where a reader looks: the top-level status (the figure stays, for compatibility)
        for s in (spam.read_summary(summary), sim.summary()):
            assert s["status"] == "stopped" and s["stopped"] == f"SIGINT at step {k}"
        sim.step(3)
        assert sim.step_number == k + 3
        sigint_later(0.2)  # a further solve continues from there, and stops again
        with pytest.raises(KeyboardInterrupt):
            sim.solve()
        assert sim.step_number > k + 3
    assert signal.getsignal(signal.SIGINT) is before


def test_run_stops_before_the_next_step_on_a_signal_in_a_callback(periodic36):
    def callback(s):
        if s.step_number == 5:
            os.kill(os.getpid(), signal.SIGINT)

    with spam.Simulation(periodic36) as sim:
        with pytest.raises(KeyboardInterrupt):
            sim.run(1e6, callback=callback)
        assert sim.step_number == 5  # the signal came between steps: no further step was taken
        sim.step(2)
        assert sim.step_number == 7
    with pytest.raises(KeyboardInterrupt):  # Python's handler again: an ordinary KeyboardInterrupt
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1.0)


def test_signal_on_one_rank_stops_every_rank(tmp_path, periodic36):
    code = f"""
        import os, signal
        import spam
        rank, size = spam.comm_world()
        sim = spam.Simulation({periodic36!r})
        def callback(s):
            if rank == 1 and s.step_number == 12:
                os.kill(os.getpid(), signal.SIGTERM)  # this rank alone
        try:
            sim.run(1e6, callback=callback)
            got = "no interrupt"
        except KeyboardInterrupt as e:
            got = str(sim.step_number) + (" SIGTERM" if "SIGTERM" in str(e) else "")
        sim.step(1)
        open(f"rank{{rank}}.txt", "w").write(got + f" {{sim.step_number}}")
    """
    run_python(tmp_path, code, nproc=2, timeout=60)
    assert [(tmp_path / f"rank{r}.txt").read_text() for r in (0, 1)] == ["12 SIGTERM 13"] * 2
