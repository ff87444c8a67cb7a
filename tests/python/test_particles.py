"""A scientist's own particles: the particles scene from arrays (Simulation(particles=..., box=...)) and a new
state for a running simulation (set_state). A scene rebuilt from its own arrays must run bit for bit as the
scene; a run continued from a state taken mid-run must follow the uninterrupted run."""
import json

import numpy as np
import pytest

import spam
from conftest import PERIODIC36, SCENES


def initial(sim):
    sim.setup()
    o = np.argsort(sim.ids)
    return dict(x=sim.positions[o].copy(), v=sim.velocities[o].copy(), e=sim.internal_energy[o].copy(),
                type=sim.types[o].copy(), id=sim.ids[o].copy())


def test_periodic36_from_arrays_bit_for_bit():
    with spam.Simulation(options_file=str(PERIODIC36), ts_max_steps=2000) as ref:
        p = initial(ref)
        ref.solve()
        want = ref.figures()
    with spam.Simulation(options_file=str(PERIODIC36), ts_max_steps=2000, box=([0, 0], [6, 6]),
                         particles=dict(x=p["x"], v=p["v"], e=p["e"])) as sim:
        assert sim.option("spam_scene") == "particles"
        sim.solve()
        got = sim.figures()
    assert set(got) == set(want)
    for name, value in want.items():
        assert got[name] == value, name


def test_couette_with_walls_from_arrays_bit_for_bit():
    opts = dict(options_file=str(SCENES / "couette.opts"), ts_max_steps=300, spam_average_after=0)
    with spam.Simulation(**opts) as ref:
        p = initial(ref)
        ref.solve()
        want = ref.figures()
    group = np.where(p["type"] == 2, np.where(p["x"][:, 1] < 1, 1, 2), 0)  # bottom wall 1, top wall 2
    types = np.array(["fluid", "atom", "wall"])[p["type"]]  # types by name
    with spam.Simulation(**opts, box=dict(lo=[0, -2], hi=[24, 17], periodic=[True, False]),
                         particles=dict(x=p["x"], v=p["v"], e=p["e"], type=types, group=group)) as sim:
        sim.solve()
        got = sim.figures()
    assert got["wall_momentum_transfer"] == want["wall_momentum_transfer"]
    for name, value in want.items():
        assert got[name] == value, name


def test_set_state_continues_the_run():
    with spam.Simulation(options_file=str(PERIODIC36), ts_max_steps=400) as a:
        a.setup()
        a.step(200)
        p = initial(a)
        e_mid = a.energies()["total"]
        a.step(100)
        want = a.positions[np.argsort(a.ids)].copy()
    with spam.Simulation(options_file=str(PERIODIC36), ts_max_steps=400, spam_seed=99) as b:  # another start
        b.setup()
        b.set_state(x=p["x"][::-1], v=p["v"][::-1], e=p["e"][::-1], id=p["id"][::-1])  # any order, by id
        assert b.energies()["total"] == pytest.approx(e_mid, rel=1e-13)
        b.step(100)
        got = b.positions[np.argsort(b.ids)]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-10)
        b.solve()
        f = b.figures()
        # the energy reference is the new state, not the seed-99 start
        assert f["energy_total_initial"] == pytest.approx(e_mid, rel=1e-13) and f["energy_drift_rel"] < 1e-8


def test_bad_particles_are_errors():
    x = np.array([[1.0, 1.0], [3.0, 3.0], [5.0, 30.0]])
    with pytest.raises(spam.Error, match="outside the box"):
        spam.Simulation(options_file=str(PERIODIC36), particles=dict(x=x),
                        box=dict(lo=[0, 0], hi=[6, 6], periodic=[True, False])).setup()
    with pytest.raises(spam.Error, match="needs the box"):
        spam.Simulation(options_file=str(PERIODIC36), particles=dict(x=x)).setup()
    with pytest.raises(ValueError, match="not one of fluid, atom, wall"):
        spam.Simulation(options_file=str(PERIODIC36), particles=dict(x=x, type=["fluid", "gas", "wall"]), box=([0, 0], [6, 6]))
    with pytest.raises(ValueError, match="v must have shape"):
        spam.Simulation(options_file=str(PERIODIC36), particles=dict(x=x, v=np.zeros(5)), box=([0, 0], [6, 6]))
    with spam.Simulation(options_file=str(PERIODIC36)) as sim:
        with pytest.raises(ValueError, match=r"x must have shape \(36, 2\)"):
            sim.set_state(x=np.zeros((3, 2)))


def test_particles_on_two_ranks(tmp_path):
    """Rank 0 gives every particle, migration places them: two ranks give the serial run's figures."""
    from conftest import run_python
    code = f"""
        import json, numpy as np, spam
        rng = np.random.default_rng(5)
        x = np.array([[(i % 6) + 0.5, (i // 6) + 0.5] for i in range(36)]) + rng.uniform(-0.2, 0.2, (36, 2))
        v = rng.normal(0, 0.2, (36, 2)); v -= v.mean(axis=0)
        sim = spam.Simulation(options_file={str(PERIODIC36)!r}, ts_max_steps=300, box=([0, 0], [6, 6]),
                              particles=dict(x=x, v=v, e=np.full(36, 1 / 36)))
        sim.solve()
        f = sim.figures()
        if spam.comm_world()[0] == 0:
            print(json.dumps([f["energy_drift_rel"], f["internal_energy_mean"], f["energy_total_initial"]]))
    """
    serial = json.loads(run_python(tmp_path, code).stdout.strip().splitlines()[-1])
    parallel = json.loads(run_python(tmp_path, code, nproc=2).stdout.strip().splitlines()[-1])
    assert serial[2] == pytest.approx(1 + 0.5 * 36 * 2 * 0.04, rel=0.5)  # the given start, not a lattice's
    np.testing.assert_allclose(parallel[1:], serial[1:], rtol=1e-10)
    assert parallel[0] < 1e-8


def test_periodic36_from_an_extended_xyz_file(tmp_path):
    """An extended-XYZ file with 17 significant digits is the state itself: the run is the scene's, bit for bit."""
    with spam.Simulation(options_file=str(PERIODIC36), ts_max_steps=1000) as ref:
        p = initial(ref)
        ref.solve()
        want = ref.figures()
    path = tmp_path / "p36.xyz"
    with open(path, "w") as f:
        f.write('36\nLattice="6 0 0 0 6 0 0 0 1" Origin="0 0 0" pbc="T T F" '
                "Properties=species:S:1:pos:R:3:velo:R:3:id:I:1:internal_energy:R:1\n")
        for k in range(36):
            f.write(f"fluid {p['x'][k, 0]!r} {p['x'][k, 1]!r} 0 {p['v'][k, 0]!r} {p['v'][k, 1]!r} 0 {p['id'][k]} {p['e'][k]!r}\n")
    with spam.Simulation(options_file=str(PERIODIC36), ts_max_steps=1000, particles=path) as sim:
        sim.solve()
        got = sim.figures()
    for name, value in want.items():
        assert got[name] == value, name
    with pytest.raises(spam.Error, match="frames 0 to 0"):
        spam.Simulation(options_file=str(PERIODIC36), particles=path, spam_particles_frame=3)
    with pytest.raises(spam.Error, match="the formats are"):
        spam.Simulation(options_file=str(PERIODIC36), particles=tmp_path / "p36.txt")


@pytest.mark.parametrize("scene", ["periodic36", "couette"])
def test_continue_from_own_hdf5_frame(tmp_path, scene):
    """Any frame of spam's own output starts a new run: positions unwrapped to full precision, the box, the
    periodicity, types and wall groups from the file. 100 steps on, it agrees with the uninterrupted run."""
    opts = dict(options_file=str(SCENES / f"{scene}.opts"))
    out = tmp_path / "run.h5"
    with spam.Simulation(**opts, ts_max_steps=300, spam_output=str(out), spam_output_every=200) as a:
        a.setup()
        a.step(300)
        want = a.positions[np.argsort(a.ids)]
        a.solve()
    with spam.Simulation(**opts, ts_max_steps=100, particles=out, spam_particles_frame=1) as b:  # step 200
        b.setup()
        b.step(100)
        got = b.positions[np.argsort(b.ids)]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-10)
        if scene == "couette":
            assert sorted(set(b.types.tolist())) == [0, 2]


def test_grid_fields_integrate_to_mass_and_momentum():
    """Smoothed fields on grid nodes (sim.grid_fields): the density of a jittered, moving periodic gas integrates to
    the particles' mass and the momentum density to their momentum (the midpoint rule on a 96 x 96 grid: 1e-7), and
    a uniform square lattice gives a uniform density."""
    opts = dict(options_file=str(PERIODIC36), spam_lattice_n="12,12", spam_kinetic_energy=20, spam_lattice_jitter=0.2)
    with spam.Simulation(**opts) as sim:
        sim.step(20)
        g = sim.grid_fields((96, 96))
        lo, hi = sim.box()
        cell = np.prod((hi - lo) / 96)
        en = sim.energies()
        assert g["rho"].shape == (96, 96) and g["momentum"].shape == (96, 96, 2)
        assert np.allclose(g["x"][[0, -1]], [lo[0] + 0.5 * (hi[0] - lo[0]) / 96, hi[0] - 0.5 * (hi[0] - lo[0]) / 96])
        assert abs(g["rho"].sum() * cell - sim.nglobal) < 1e-6 * sim.nglobal
        scale = np.sqrt(2 * en["kinetic"] * sim.nglobal)
        assert np.all(np.abs(g["momentum"].sum(axis=(0, 1)) * cell - en["momentum"][:2]) < 1e-6 * scale)
        with pytest.raises(spam.Error, match="grid_fields: n takes 2 cell counts"):
            sim.grid_fields((4, 4, 4))
    with spam.Simulation(options_file=str(PERIODIC36), spam_lattice_n="12,12", spam_h=2.5) as sim:
        rho = sim.grid_fields((12, 12))["rho"]  # nodes at the lattice cells' centres: all alike by symmetry
        assert np.ptp(rho) < 1e-12 * rho.mean()
