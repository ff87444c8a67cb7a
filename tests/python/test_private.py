"""Section 10's private densities and temperatures (pairs/passes.c, doc/equations.md), as the HDF5 output frames carry
them (private_density, private_kT): for independent Maxwellian velocities at rest the private kT's mean is the kinetic
kT within its statistical error; about the local smoothed velocity it is Galilean invariant (a uniformly moving copy
gives the same private kT to rounding); it is every particle's alike (atoms and smoothed particles the same)."""
import numpy as np
import pytest

import spam

h5py = pytest.importorskip("h5py")

N1, H, KT = 24, 2.5, 1.0  # a periodic 24 x 24 square lattice of spacing 1, Lucy h = 2.5 (~18 neighbours)


def lattice(seed, jitter=0.3):
    rng = np.random.default_rng(seed)
    g = (np.stack(np.meshgrid(np.arange(N1), np.arange(N1), indexing="ij"), -1).reshape(-1, 2) + 0.5).astype(float)
    x = g + jitter * (rng.random(g.shape) - 0.5)
    v = rng.normal(0.0, np.sqrt(KT), g.shape)  # m = 1
    v -= v.mean(axis=0)
    return x, v


def private(tmp_path, x, v, name, types=None, **kw):
    parts = dict(x=x, v=v, e=np.full(len(x), 1.0))
    if types is not None:
        parts["type"] = types
    with spam.Simulation(particles=parts, box=([0, 0], [N1, N1]), spam_h=H, spam_kernel="lucy", spam_mass=1.0,
                         spam_potential="kernel", **kw) as sim:
        path = sim.write(str(tmp_path / f"{name}.h5"))
    with h5py.File(path, "r") as f:
        g = f["frame_000000"] if "frame_000000" in f else f[sorted(k for k in f if k.startswith("frame"))[0]]
        order = np.argsort(g["id"][()])
        return g["private_density"][()][order], g["private_kT"][()][order]


def test_maxwellian_mean_is_the_kinetic_kT(tmp_path):
    # one difference (private-kT mean minus kinetic kT) per independent start: their mean is zero within its error
    diffs = []
    for seed in range(8):
        x, v = lattice(seed)
        rho, kT = private(tmp_path, x, v, f"max{seed}")
        kinetic = (v * v).sum() / (2 * len(v))  # sum m v^2 / (d N)
        diffs.append(kT.mean() - kinetic)
        assert np.all(rho > 0) and np.all(kT > 0)
    diffs = np.array(diffs)
    err = diffs.std(ddof=1) / np.sqrt(len(diffs))
    print(f"private kT - kinetic kT: {diffs.mean():.4g} +- {err:.2g} (kT = {KT})")
    assert abs(diffs.mean()) <= 3.0 * err
    assert err < 0.02 * KT  # the comparison is sharp enough to see the 1 - sum W^2 bias (~6% here)


def test_galilean_invariant_and_every_particle_alike(tmp_path):
    x, v = lattice(11)
    rho0, kT0 = private(tmp_path, x, v, "rest")
    rho1, kT1 = private(tmp_path, x, v + np.array([3.7, -1.3]), "moving")
    assert np.array_equal(rho0, rho1)
    np.testing.assert_allclose(kT1, kT0, rtol=1e-12, atol=1e-13)  # |U|^2 / kT ~ 15: rounding only
    # half the particles atoms: the private fields of every particle are the same as the all-fluid run's
    types = np.where(np.arange(len(x)) % 2, "atom", "fluid")
    rho2, kT2 = private(tmp_path, x, v, "mixed", types=types)
    assert np.array_equal(rho0, rho2) and np.array_equal(kT0, kT2)
    # a user-named type (class atom): the same again
    types = np.where(np.arange(len(x)) % 3, "argon", "fluid")
    rho3, kT3 = private(tmp_path, x, v, "named", types=types, spam_types="fluid,atom,wall,argon", spam_type_argon_class="atom")
    assert np.array_equal(rho0, rho3) and np.array_equal(kT0, kT3)
