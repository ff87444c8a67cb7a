"""Checkpoint and restart through Python: Simulation.checkpoint(path) mid-run, Simulation(restart=path) with the
same options, and the final state and the summary figures are the uninterrupted run's, bit for bit; a file that is not a checkpoint of
this run is a spam.Error naming it."""
import numpy as np
import pytest

import spam
from conftest import PERIODIC36, SCENES


def final_state(sim):
    o = np.argsort(sim.ids)
    return sim.state[o].copy(), sim.time


@pytest.mark.parametrize("scene,extra", [(PERIODIC36, {}), (SCENES / "couette.opts", {}), (PERIODIC36, {"spam_model": "md", "ts_type": "stoermer4"})])
def test_restart_bit_for_bit(tmp_path, scene, extra):
    with spam.Simulation(options_file=str(scene), ts_max_steps=60, **extra) as ref:
        ref.solve()
        want, t_want = final_state(ref)
        want_figures = ref.figures()
    path = tmp_path / "half.h5"
    with spam.Simulation(options_file=str(scene), ts_max_steps=60, **extra) as sim:
        sim.step(30)
        assert sim.checkpoint(path) == path
    assert path.exists() and not (tmp_path / "half.h5.part").exists()
    with spam.Simulation(options_file=str(scene), ts_max_steps=60, restart=path, **extra) as sim:
        assert sim.option("spam_restart") == str(path)
        sim.solve()
        got, t_got = final_state(sim)
        got_figures = sim.figures()
    assert t_got == t_want
    assert np.array_equal(got, want)
    assert got_figures == want_figures  # the monitors' records travel in the checkpoint


def test_restart_mismatch_names_file(tmp_path):
    path = tmp_path / "p36.h5"
    with spam.Simulation(options_file=str(PERIODIC36)) as sim:
        sim.step(2)
        sim.checkpoint(path)
    with pytest.raises(spam.Error, match=r"p36\.h5 was written with -spam_h 1\.5, this run has -spam_h 2"):
        with spam.Simulation(options_file=str(PERIODIC36), restart=path, h=2) as sim:
            sim.setup()
    foreign = tmp_path / "foreign.h5"
    foreign.write_bytes(b"not HDF5 at all")
    with pytest.raises(spam.Error, match=r"foreign\.h5 is not a whole HDF5 file"):
        with spam.Simulation(options_file=str(PERIODIC36), restart=foreign) as sim:
            sim.setup()
