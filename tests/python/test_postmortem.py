"""The post-mortem of an unstable run through Python: a NaN put into one particle's e is named (its id, quantity
"e") in the figures, and the state at that step is in FILE.unstable.h5 beside -spam_checkpoint FILE.h5."""
import math

import h5py
import numpy as np
import pytest

import spam


def test_nan_names_the_particle_and_writes_the_postmortem(tmp_path, periodic36):
    ck = tmp_path / "c.h5"
    with spam.Simulation(periodic36, ts_max_steps=5, spam_checkpoint=str(ck)) as sim:
        sim.setup()
        ids, st, d = sim.ids, sim.state, sim.dim
        e = st[np.argsort(ids), 2 * d].copy()
        e[7] = np.nan
        sim.set_state(e=e)
        with pytest.raises(spam.UnstableError) as info:
            sim.solve()
        f = sim.figures()
    assert info.value.particle == 7 and info.value.quantity == "e" and math.isnan(info.value.value)
    assert f["unstable"] == 1 and f["unstable_reason"] == 2
    assert f["unstable_particle"] == 7 and f["unstable_quantity"] == "e"
    assert f["unstable_value"] is None or math.isnan(f["unstable_value"])  # JSON null
    pm = tmp_path / "c.unstable.h5"
    assert f["unstable_checkpoint"] == str(pm) and not ck.exists()  # no good checkpoint was due
    with h5py.File(pm, "r") as h:
        assert int(h.attrs["step"]) == f["unstable_step"]
        row = list(h["id"][:]).index(7)
        assert math.isnan(h["state"][row, 2 * d])
