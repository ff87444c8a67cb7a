"""Runs that continue where they stopped (README "Continuing a run", libspam/src/sim/carry.c): a frame of the
HDF5 output is an initial condition that takes the options of the run that wrote it where none are given, and
continues its time and step; a checkpoint alone continues its run bit for bit, and refuses a physics or scene option
that differs from its own, naming the option and both values; run options are never carried. The README's table of
option classes is the library's."""
import os
import re
import subprocess

import numpy as np
import pytest

import spam
from conftest import PERIODIC36, SCENES, SOURCE_DIR, child_env

# a fluid of its own: not the default EOS, range, viscosity, conduction or step
PHYSICS = dict(spam_lattice_n="10,10", spam_eos="rho2m1", spam_h=1.8, spam_eta=0.2, spam_kappa=0.1, ts_dt=0.02)


def by_id(sim):
    o = np.argsort(sim.ids)
    return sim.state[o][:, : 2 * sim.dim + 1].copy()


def relative_difference(a, b):
    return float(np.abs(a - b).max() / np.abs(a).max())


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    """Run A: 200 steps with frames at steps 0, 100 and 200; its final state and time."""
    d = tmp_path_factory.mktemp("frames")
    path = d / "A.h5"
    with spam.Simulation(ts_max_steps=200, spam_output=str(path), spam_output_xyz=str(d / "A.xyz"), spam_output_every=100, **PHYSICS) as sim:
        sim.solve()
        return path, by_id(sim), sim.time


def test_frame_continues_the_run(frames):
    path, want, t_want = frames
    with spam.Simulation(particles=path, spam_particles_frame=1, ts_max_steps=200) as sim:
        assert sim.option("spam_eos") == "rho2m1" and float(sim.option("spam_h")) == 1.8  # taken from the file
        assert sim.option("spam_output") is None  # output options are never carried
        sim.setup()
        assert sim.step_number == 100 and sim.time == pytest.approx(2.0, abs=1e-12)  # the frame's time and step
        sim.solve()
        got, t_got = by_id(sim), sim.time
    assert t_got == pytest.approx(t_want, abs=1e-12)
    assert relative_difference(want, got) < 1e-10
    # the options it is given win: the same frame with the default equation of state goes elsewhere
    with spam.Simulation(particles=path, spam_particles_frame=1, ts_max_steps=200, spam_eos="ideal") as sim:
        sim.solve()
        assert relative_difference(want, by_id(sim)) > 1e-4


def test_xyz_frame_continues_the_run(frames):
    """Extended XYZ holds the wrapped positions to 17 digits and the options in the comment line (spam_options)."""
    path, want, t_want = frames
    with spam.Simulation(particles=path.with_suffix(".xyz"), spam_particles_frame=1, ts_max_steps=200) as sim:
        assert sim.option("spam_eos") == "rho2m1" and float(sim.option("spam_eta")) == 0.2
        sim.solve()
        assert sim.time == pytest.approx(t_want, abs=1e-12)
        got = by_id(sim)
    # positions modulo the box: the frame holds them wrapped
    L = 10.0
    dx = np.abs(want[:, :2] - got[:, :2])
    dx = np.minimum(dx, np.abs(dx - L))
    assert dx.max() / L < 1e-10 and relative_difference(want[:, 2:], got[:, 2:]) < 1e-10


def test_frame_time_reset(frames):
    path, want, _ = frames
    with spam.Simulation(particles=path, spam_particles_frame=1, ts_max_steps=100, spam_particles_time="reset") as sim:
        sim.setup()
        assert sim.step_number == 0 and sim.time == 0.0
        sim.solve()
        assert sim.time == pytest.approx(2.0, abs=1e-12)
        assert relative_difference(want, by_id(sim)) < 1e-10  # the same 100 steps of the same physics


@pytest.fixture(scope="module")
def couette_checkpoint(tmp_path_factory):
    """A Couette run's checkpoint at step 30 and the uninterrupted run's state and figures at step 60."""
    d = tmp_path_factory.mktemp("ckpt")
    opts = str(SCENES / "couette.opts")
    with spam.Simulation(options_file=opts, ts_max_steps=60) as ref:
        ref.solve()
        want, figures = by_id(ref), ref.figures()
    path = d / "half.h5"
    with spam.Simulation(options_file=opts, ts_max_steps=60) as sim:
        sim.step(30)
        sim.checkpoint(path)
    return path, want, figures


def test_restart_alone_bit_for_bit(couette_checkpoint):
    path, want, figures = couette_checkpoint
    with spam.Simulation(restart=path, ts_max_steps=60) as sim:
        assert sim.option("spam_scene") == "channel" and float(sim.option("spam_eta")) == 1.0
        sim.solve()
        assert np.array_equal(by_id(sim), want)
        assert sim.figures() == figures


@pytest.mark.parametrize("given,message", [
    (dict(spam_eta=5), r"was written with -spam_eta 1, this run has -spam_eta 5"),
    (dict(spam_wall_velocity="-2,2"), r"was written with -spam_wall_velocity -0\.5,0\.5, this run has -spam_wall_velocity -2,2"),
    (dict(spam_skin=0.9), r"was written by a run that did not set -spam_skin \(it ran with the default\), this run has -spam_skin 0\.9"),
    (dict(spam_gravity="0,-1"), r"was written by a run that did not set -spam_gravity \(it ran with the default\), this run has -spam_gravity 0,-1"),
    (dict(spam_scene="lattice"), r"was written with -spam_scene channel, this run has -spam_scene lattice"),
])
def test_restart_refuses_changed_options(couette_checkpoint, given, message):
    path, _, _ = couette_checkpoint
    with pytest.raises(spam.Error, match=re.escape(path.name) + r" " + message):
        with spam.Simulation(restart=path, ts_max_steps=60, **given) as sim:
            sim.setup()


def test_restart_accepts_agreeing_and_run_options(couette_checkpoint, tmp_path):
    path, want, _ = couette_checkpoint
    out = tmp_path / "more.h5"
    with spam.Simulation(restart=path, ts_max_steps=60, spam_eta="1.0", spam_h=2, spam_output=str(out), spam_monitor=0) as sim:
        sim.solve()
        assert np.array_equal(by_id(sim), want)
    assert out.exists()


def test_lattice_restart_refuses_another_lattice(tmp_path):
    path = tmp_path / "p36.h5"
    with spam.Simulation(options_file=str(PERIODIC36)) as sim:
        sim.step(2)
        sim.checkpoint(path)
    with pytest.raises(spam.Error, match=r"was written with -spam_lattice_n 6,6, this run has -spam_lattice_n 4,9"):
        with spam.Simulation(restart=path, spam_lattice_n="4,9") as sim:
            sim.setup()


def readme_table():
    text = (SOURCE_DIR / "README.md").read_text()
    start = text.index("## Continuing a run")
    rows = [line for line in text[start:].splitlines() if line.startswith("| ")]
    end = next(k for k, row in enumerate(rows) if row.startswith("| any other"))
    return rows[: end + 1]


def test_readme_table_is_the_library_table():
    driver = os.environ.get("SPAM_DRIVER") or str(next(p for p in (SOURCE_DIR / "build" / "spam", SOURCE_DIR / "build-bench" / "spam") if p.exists()))
    out = subprocess.run([driver, "-spam_option_classes"], capture_output=True, text=True, env=child_env(), check=True).stdout
    table = [line for line in out.splitlines() if line.startswith("| ")]
    assert table and readme_table() == table
