"""The spam Python package: options, stepping, zero-copy arrays, the periodic36 figures, errors,
object lifetimes, petsc4py in both initialization orders, and a 2-rank run against the serial one.

    cd BUILD && ctest -R pytest --output-on-failure
    PYTHONPATH=BUILD/python /usr/bin/python3 -m pytest -q tests/python
"""
import math

import numpy as np
import pytest

import spam
from conftest import PERIODIC36, run_python

DT = 0.05  # -ts_dt of periodic36


def mass(sim):
    # the scene file sets it; the library's default lives in SpamSimCreate, not here
    return float(sim.option("spam_mass"))


# (a) options given in Python reach PETSc, per simulation and nowhere else

def test_options_reach_petsc(periodic36):
    pairs = {}
    for h in (1.5, 2.5):
        with spam.Simulation(periodic36, h=h) as sim:
            assert float(sim.option("spam_h")) == h
            sim.step(1)
            pairs[h] = sim.cost()["pair_evaluations"]
    assert pairs[2.5] > 1.5 * pairs[1.5], pairs  # about (2.5/1.5)^2 as many neighbours

    # the dict form, with or without the dash, and keywords win over the dict and the file
    with spam.Simulation(periodic36, options={"-spam_h": 2.0, "ts_dt": 0.01}, h=2.25) as sim:
        assert sim.option("spam_h") == "2.25"
        assert sim.option("-ts_dt") == "0.01"
        sim.step(2)
        assert sim.time == pytest.approx(0.02, abs=1e-14)

    # arrays become PETSc's comma lists
    with spam.Simulation(periodic36, lattice_n=(4, 6)) as sim:
        assert sim.nglobal == 24

    # nothing went into the global database, and the next simulation sees the file's value again
    assert spam.option("spam_h") is None
    with spam.Simulation(periodic36) as sim:
        assert sim.option("spam_h") == "1.5"


def test_misspelled_option_is_reported(periodic36):
    # a keyword nothing reads is an error at set-up naming it; spam_unused="warn" lets the run go on
    sim = spam.Simulation(periodic36, kernal="lucy")
    with pytest.raises(spam.Error) as err:
        sim.setup()
    assert "-spam_kernal" in err.value.message and "nothing read" in err.value.message
    assert sim.closed
    with pytest.raises(spam.Error, match="-spam_hh"):
        spam.Simulation(periodic36, options={"spam_hh": 2}).setup()
    with spam.Simulation(periodic36, kernal="lucy", spam_unused="warn") as sim:
        sim.setup()
        assert "spam_kernal" in sim.unused_options()
        assert "spam_h" not in sim.unused_options()


def test_unused_option_of_the_file_is_not_an_error(periodic36):
    # periodic36.opts sets -ts_rk_type, which the leapfrog does not read: the file's, so no error
    with spam.Simulation(periodic36, ts_type="leapfrog", spam_eos="isentropic", ts_max_steps=2) as sim:
        sim.setup()
        assert "ts_rk_type" in sim.unused_options()


def test_keyword_none_is_an_error(periodic36):
    with pytest.raises(ValueError, match="h=None"):
        spam.Simulation(periodic36, h=None)


def test_bad_value_names_the_option(periodic36):
    with pytest.raises(spam.Error) as err:
        spam.Simulation(periodic36, h="abc").setup()
    assert err.value.message == "-spam_h: 'abc' is not a real number"


def test_ref_none_unsets_an_inherited_reference(tmp_path, periodic36):
    # a scene including another (by a path relative to itself) drops one of its references with none
    scene = tmp_path / "variant.opts"
    scene.write_text(f"-options_file {periodic36}\n-spam_ref_internal_energy_rms_rel none\n-ts_max_steps 20\n")
    with spam.Simulation(periodic36, ts_max_steps=20) as base:
        base.solve()
        assert "internal_energy_rms_rel" in base.summary()["reference"]
    with spam.Simulation(str(scene)) as sim:
        sim.solve()
        ref = sim.summary()["reference"]
        assert "internal_energy_rms_rel" not in ref
        assert "energy_drift_rel" in ref  # the others are still inherited


def test_options_file_errors(tmp_path):
    a, b = tmp_path / "a.opts", tmp_path / "b.opts"
    a.write_text("-options_file b.opts\n")
    b.write_text("-options_file a.opts\n")
    with pytest.raises(spam.Error, match="cycle"):
        spam.Simulation(str(a))
    dup = tmp_path / "dup.opts"
    dup.write_text("-spam_h 1.5\n# a comment\n-spam_h 2\n")
    with pytest.raises(spam.Error, match="-spam_h is given twice .* on lines 1 and 3"):
        spam.Simulation(str(dup))


def test_options_file_quotes_and_comments(tmp_path, periodic36):
    scene = tmp_path / "q.opts"
    scene.write_text(f'-options_file "{periodic36}"  # the base\n-spam_name "two words" # named\n')
    with spam.Simulation(str(scene)) as sim:
        assert sim.option("spam_name") == "two words"
        assert sim.option("spam_h") == "1.5"


def test_option_formatting_rejects_bad_names(periodic36):
    with pytest.raises(ValueError):
        spam.Simulation(periodic36, options={"spam_h 1 -spam_dim": 3})
    with pytest.raises(TypeError):
        spam.Simulation(periodic36, h=object())


# (b) a scene built and stepped

def test_step_advances_time_and_positions(periodic36):
    with spam.Simulation(periodic36) as sim:
        sim.setup()
        assert sim.time == 0.0 and sim.step_number == 0
        x0 = sim.positions.copy()
        sim.step(10)
        assert sim.step_number == 10
        assert sim.time == pytest.approx(10 * DT, abs=1e-12)
        assert np.abs(sim.positions - x0).max() > 1e-3


# (c) arrays: shapes, conservation, energies from numpy

def test_arrays_and_energies(periodic36):
    with spam.Simulation(periodic36) as sim:
        sim.step(5)
        x, v, e = sim.positions, sim.velocities, sim.internal_energy
        assert sim.dim == 2 and sim.nlocal == sim.nglobal == 36
        assert x.shape == (36, 2) and v.shape == (36, 2) and e.shape == (36,)
        assert sim.state.shape == (36, 5)
        # copies: writing to one changes nothing in the run
        x[0, 0] = 1e6
        assert sim.positions[0, 0] != 1e6
        # views: zero-copy and read-only (numpy refuses to make them writeable); no stepping while one is open
        with sim.view() as view:
            xv = view.positions
            assert np.array_equal(xv, sim.positions) and not xv.flags.writeable and not xv.flags.owndata
            with pytest.raises(ValueError):
                xv.flags.writeable = True
            with pytest.raises(spam.Error, match="a view of the state is open"):
                sim.step(1)
            with pytest.raises(spam.Error, match="a view of the state is open"):
                sim.close()
        with pytest.raises(spam.Error, match="with-block has ended"):
            view.positions
        x = sim.positions

        m = mass(sim)
        en = sim.energies()
        assert set(en) == {"kinetic", "internal", "potential", "total", "momentum"}
        momentum = m * v.sum(axis=0)
        assert np.abs(momentum).max() < 1e-12
        assert np.allclose(en["momentum"][:2], momentum, rtol=0, atol=1e-13)
        kinetic = 0.5 * m * np.sum(v * v)
        assert abs(kinetic - en["kinetic"]) <= 1e-12 * abs(en["kinetic"])
        internal = m * e.sum()
        assert abs(internal - en["internal"]) <= 1e-12 * abs(en["internal"])
        assert en["total"] == pytest.approx(en["kinetic"] + en["internal"] + en["potential"], rel=1e-14)

        rho = sim.density
        assert rho.shape == (36,) and np.all(rho > 0)
        assert sorted(sim.ids.tolist()) == list(range(36))
        assert np.all(sim.types == 0)


# (d) the periodic36 figures of the paper, through Python

def test_periodic36_figures(periodic36):
    with spam.Simulation(periodic36) as sim:
        sim.solve()
        assert sim.step_number == 10000
        figures = sim.summary()["figures"]
        assert figures["energy_drift_rel"] <= 1e-8
        assert figures["momentum_max"] <= 1e-12
        assert 0.01 < figures["internal_energy_rms_rel"] < 0.06  # the paper: about 3%
        assert sim.figure("energy_drift_rel") == figures["energy_drift_rel"]
        summary = sim.summary()
        assert summary["particles"] == 36 and summary["ranks"] == 1
        assert summary["options"]["spam_h"] == "1.5"
        assert summary["cost"]["rhs_evaluations"] == sim.cost()["rhs_evaluations"]


def test_figures_before_solve(periodic36):
    with spam.Simulation(periodic36) as sim:
        with pytest.raises(KeyError):
            sim.figure("energy_drift_rel")
        sim.set_figure("my_figure", 0.25)
        assert sim.figure("my_figure") == 0.25
        assert sim.figures()["my_figure"] == 0.25


# (e) bad options raise spam.Error naming the option, and the process carries on

def test_unknown_kernel(periodic36):
    sim = spam.Simulation(periodic36, kernel="foo")
    with pytest.raises(spam.Error) as err:
        sim.setup()  # the kernel is looked up at set-up
    assert "-spam_kernel" in str(err.value)
    assert "-spam_kernel foo" in err.value.message
    assert err.value.code == 86  # PETSC_ERR_ARG_UNKNOWN_TYPE
    assert err.value.frames and "SpamKernelCreate" in err.value.frames[0]
    assert sim.closed  # a failed set-up leaves nothing usable
    with pytest.raises(spam.Error, match="closed"):
        sim.step(1)
    _check_usable(periodic36)


def test_negative_h(periodic36):
    with pytest.raises(spam.Error) as err:
        spam.Simulation(periodic36, h=-1)
    assert "-spam_h" in err.value.message
    _check_usable(periodic36)


def test_missing_options_file(tmp_path):
    missing = tmp_path / "nothere.opts"
    with pytest.raises(spam.Error, match="nothere.opts"):
        spam.Simulation(missing)
    _check_usable(str(PERIODIC36))


def test_step_errors(periodic36):
    with spam.Simulation(periodic36) as sim:
        with pytest.raises(ValueError):
            sim.step(-1)
        sim.step(1)
    with pytest.raises(spam.Error, match="closed"):
        sim.energies()


def _check_usable(scene):
    with spam.Simulation(scene) as sim:
        sim.step(2)
        assert sim.step_number == 2
        assert sim.energies()["total"] == pytest.approx(2.0, rel=1e-6)


# (f) views are of the live state, copies are not

def test_views_follow_steps(periodic36):
    with spam.Simulation(periodic36) as sim:
        sim.step(1)
        # zero copy inside a view: every access looks at the same memory; the copies own theirs
        with sim.view() as v:
            assert v.positions.__array_interface__["data"][0] == v.state.__array_interface__["data"][0]
            assert np.shares_memory(v.state, v.velocities)
        assert not np.shares_memory(sim.state, sim.velocities)
        x0, v0 = sim.positions, sim.velocities
        e0 = sim.energies()
        sim.step(1)
        x1, v1 = sim.positions, sim.velocities
        assert not np.array_equal(x1, x0)
        # one RK4 step: x moves by about dt v, to O(dt^2)
        assert np.abs(x1 - x0 - DT * v0).max() < 10 * DT * DT * (1 + np.abs(v0).max())
        assert sim.energies()["kinetic"] != e0["kinetic"]
        assert 0.5 * mass(sim) * np.sum(v1 * v1) == pytest.approx(sim.energies()["kinetic"], rel=1e-12)


# (g) many simulations, no leaks

def test_many_cycles(periodic36):
    for _ in range(50):
        with spam.Simulation(periodic36, ts_max_steps=3) as sim:
            sim.solve()
            assert sim.step_number == 3
    assert not any(not s.closed for s in spam._live)
    _check_usable(periodic36)


def test_no_leaks_under_malloc_debug(tmp_path):
    # PETSc counts its allocations with -malloc_debug: after a warm-up (package registration), a
    # create / set-up / step / summary / destroy cycle must give every byte back
    proc = run_python(tmp_path, f"""
        import spam
        spam.initialize(["-malloc_debug"])
        P36 = {str(PERIODIC36)!r}

        def ok():
            with spam.Simulation(P36) as sim:
                sim.step(3); sim.energies(); sim.density; sim.positions; sim.summary(); sim.unused_options()

        def bad_kernel():
            try:
                spam.Simulation(P36, kernel="foo").setup()
            except spam.Error:
                pass

        def bad_h():
            try:
                spam.Simulation(P36, h=-1)
            except spam.Error:
                pass

        for f in (ok, bad_kernel, bad_h):
            for _ in range(3):
                f()
            before = spam.memory_usage()
            for _ in range(20):
                f()
            print(f.__name__, before, spam.memory_usage() - before)
        """)
    rows = [ln.split() for ln in proc.stdout.splitlines()]
    rows = {r[0]: (float(r[1]), float(r[2])) for r in rows if len(r) == 3 and r[0] in ("ok", "bad_kernel", "bad_h")}
    assert rows["ok"][0] > 0, proc.stdout  # -malloc_debug took effect
    growth = {name: d for name, (_, d) in rows.items()}
    assert growth["ok"] == 0 and growth["bad_kernel"] == 0, proc.stdout
    # Known library leak, not the binding's: a PetscCheck failing inside SpamSimSetFromOptions's
    # PetscOptionsBegin/End block skips PetscOptionsEnd and loses its 64-byte title string per failure.
    assert growth["bad_h"] <= 20 * 64, proc.stdout


# (h) petsc4py in one process with spam, in both initialization orders

def test_petsc4py_first(tmp_path):
    proc = run_python(tmp_path, f"""
        import petsc4py
        petsc4py.init(["prog", "-spam_perturb", "0.001"])
        from petsc4py import PETSc
        import spam
        assert not spam.initialize(["-spam_twin_tol", "1e-7"])  # PETSc runs: only adds options
        with spam.Simulation({str(PERIODIC36)!r}) as sim:
            # the global database (petsc4py's command line, then ours) seeds each simulation's
            assert sim.option("spam_perturb") == "0.001" and sim.option("spam_twin_tol") == "1e-7"
            sim.step(5)
            initialized, finalized, ours = spam._petsc_state()
            assert initialized and not ours  # petsc4py's PETSc, petsc4py finalizes it
            ts = sim.petsc_ts()
            assert isinstance(ts, PETSc.TS) and ts.getStepNumber() == 5
            assert abs(ts.getTime() - sim.time) < 1e-15
            X = sim.petsc_solution()
            assert X.getSize() == 36 * 5
            assert (X.getArray(readonly=True).reshape(36, 5) == sim.state).all()
            assert sim.ts_handle() == ts.handle
            del ts, X
        # errors still become exceptions under petsc4py's error handler
        try:
            spam.Simulation({str(PERIODIC36)!r}, h=-1)
        except spam.Error as err:
            assert "-spam_h" in str(err)
        else:
            raise AssertionError("no error")
        v = PETSc.Vec().createSeq(3); v.set(1.0); assert v.sum() == 3.0
        print("done")
        """)
    assert proc.stdout.strip().endswith("done")
    assert "error" not in proc.stderr.lower(), proc.stderr


def test_spam_first(tmp_path):
    proc = run_python(tmp_path, f"""
        import spam
        sim = spam.Simulation({str(PERIODIC36)!r})
        sim.step(5)
        assert spam._petsc_state()[2]  # spam started PETSc and will finalize it
        import petsc4py
        petsc4py.init()  # a no-op now
        from petsc4py import PETSc
        assert PETSc.Sys.isInitialized()
        ts = sim.petsc_ts()
        assert ts.getStepNumber() == 5
        v = PETSc.Vec().createSeq(4); v.set(2.0); assert v.sum() == 8.0
        sim.step(1)
        print("energy", sim.energies()["total"])
        # sim and v are still alive at exit: spam closes sim, then finalizes PETSc
        """)
    assert "energy" in proc.stdout
    assert "error" not in proc.stderr.lower(), proc.stderr


# (i) two ranks give the serial energies

def test_two_ranks_match_serial(tmp_path, periodic36):
    with spam.Simulation(periodic36) as sim:
        sim.step(100)
        serial = sim.energies()
    proc = run_python(tmp_path, f"""
        import spam
        rank, size = spam.comm_world()
        assert size == 2
        with spam.Simulation({periodic36!r}) as sim:
            sim.step(100)
            assert sim.nglobal == 36 and 0 < sim.nlocal < 36
            assert sim.positions.shape == (sim.nlocal, 2)
            en = sim.energies()
            summary = sim.summary()  # collective: rank 0 writes, both ranks read
            assert summary["ranks"] == 2
        try:
            spam.Simulation({periodic36!r}, kernel="foo").setup()
        except spam.Error as err:
            assert "-spam_kernel" in str(err)
        if rank == 0:
            print("total", repr(en["total"]), "kinetic", repr(en["kinetic"]))
        """, nproc=2)
    words = proc.stdout.split()
    total, kinetic = float(words[words.index("total") + 1]), float(words[words.index("kinetic") + 1])
    assert math.isclose(total, serial["total"], rel_tol=1e-10)
    assert math.isclose(kinetic, serial["kinetic"], rel_tol=1e-10)


# (h) scenes by name, run to a time, write the particles

def test_scene_by_name(periodic36, tmp_path, monkeypatch):
    assert {"periodic36", "chaos36", "couette", "heatflow"} <= set(spam.scenes())
    monkeypatch.chdir(tmp_path)  # the name works from anywhere; chaos36 includes periodic36 by a relative path
    with spam.Simulation(scene="chaos36", ts_max_steps=5) as a, spam.Simulation(periodic36, spam_twin="chaos", spam_twin_offset=1e-12, ts_max_steps=5) as b:
        assert a.option("spam_twin") == "chaos" and a.option("spam_h") == "1.5"
        a.step(5)
        b.step(5)
        assert np.array_equal(a.positions, b.positions)
    with pytest.raises(ValueError, match="unknown scene 'no_such_scene'.*periodic36"):
        spam.Simulation(scene="no_such_scene")
    # keywords override the scene, as they override an options file
    with spam.Simulation(scene="periodic36", h=2.5) as sim:
        assert sim.option("spam_h") == "2.5"


def test_run_to_time(periodic36):
    calls = []
    with spam.Simulation(periodic36) as sim:
        sim.run(1.0, callback=lambda s: calls.append((s.step_number, s.time)), every=4)
        assert sim.step_number == 20 and sim.time == pytest.approx(1.0, abs=1e-12)
        assert [c[0] for c in calls] == [4, 8, 12, 16, 20]
        # not a whole number of steps away: the last step passes t_end by less than one step
        sim.run(1.12)
        assert sim.step_number == 23 and 1.12 <= sim.time < 1.12 + DT
        # a callback returning False stops the run there
        sim.run(5.0, callback=lambda s: s.step_number < 30)
        assert sim.step_number == 30
        with pytest.raises(ValueError, match="not after"):
            sim.run(1.0)
    # adaptive steps reach t_end too, and agree with fixed steps
    with spam.Simulation(periodic36, ts_rk_type="5dp", ts_adapt_type="basic", ts_rtol=1e-10, ts_atol=1e-10) as a, spam.Simulation(periodic36) as b:
        a.run(2.0)
        b.run(2.0)
        assert 2.0 <= a.time < 2.0 + a._dt() and a.step_number != b.step_number
        # both conserve the energy to their accuracy, and the adaptive one ends within a step of the time
        assert a.energies()["total"] == pytest.approx(b.energies()["total"], rel=1e-8)
        assert np.abs(a.positions - b.positions).max() < (a.time - b.time) * (1 + np.abs(b.velocities).max()) + 1e-6


def test_write_particles(periodic36, tmp_path):
    h5py = pytest.importorskip("h5py")
    with spam.Simulation(periodic36) as sim:
        sim.step(7)
        path = sim.write(tmp_path / "p.h5")
        x, v, e, ids = sim.positions.copy(), sim.velocities.copy(), sim.internal_energy.copy(), sim.ids.copy()
        rho = sim.density.copy()
        t = sim.time
    assert (tmp_path / "p.xmf").is_file() and not list(tmp_path.glob("*.part"))
    with h5py.File(path, "r") as f:
        assert int(f.attrs["dim"]) == 2 and list(f.attrs["periodic"]) == [1, 1]
        assert list(f.attrs["box_lo"]) == [0, 0] and list(f.attrs["box_length"]) == [6, 6]
        frame = f["frame_000000"]
        assert float(frame.attrs["time"]) == t and int(frame.attrs["step"]) == 7
        assert frame["id"].dtype == np.int64 and frame["type"].dtype == np.int32 and frame["image"].dtype == np.int32
        fid = frame["id"][:]
        order = np.argsort(fid)
        assert np.array_equal(fid[order], np.sort(ids))
        mine = np.argsort(ids)
        # positions are wrapped into the 6 x 6 box; the unwrapped ones are the state's, and differ by whole images
        wrapped = frame["position"][:, :2][order]
        assert np.all((wrapped >= 0) & (wrapped < 6)) and np.all(frame["position"][:, 2] == 0)
        assert np.array_equal(frame["position_unwrapped"][:][order], x[mine])
        assert np.abs(wrapped + 6.0 * frame["image"][:][order] - x[mine]).max() < 1e-13
        assert np.array_equal(frame["velocity"][:, :2][order], v[mine])
        assert np.array_equal(frame["internal_energy"][:][order], e[mine])
        assert np.allclose(frame["density"][:][order], rho[mine], rtol=1e-14)
        assert np.all(frame["type"][:] == 0) and np.all(frame["wall_group"][:] == 0)
    # a file that cannot be written: an error naming the file, nothing left behind
    with spam.Simulation(periodic36) as sim:
        with pytest.raises(spam.Error, match="no_dir/p.h5"):
            sim.write(tmp_path / "no_dir" / "p.h5")
    assert not (tmp_path / "no_dir").exists()


# (i) the package installs with pip into a venv over Debian's packages, and finds its scenes there

def test_readme_install_commands(tmp_path):
    # bindings/python/README.md's installation commands, word for word, run by bash from a project root whose
    # build/ is this build tree: a newcomer's venv over Debian's packages, pip without an index option, and a
    # scene by name from the installation. The package sources are copied so pip's in-tree build leaves the
    # checkout alone; HOME is a temporary folder, so ~/venvs/spam is too.
    import re
    import shutil
    import subprocess
    from pathlib import Path

    from conftest import SOURCE_DIR, child_env
    libdir = Path(spam.__file__).resolve().parents[2]  # BUILD/python/spam -> BUILD, where CMake puts libspam
    if not list(libdir.glob("libspam.so*")):
        pytest.skip("not a CMake build tree: no libspam.so beside python/")
    readme = (SOURCE_DIR / "bindings" / "python" / "README.md").read_text()
    block = re.search(r"<!-- install-commands -->\n```sh\n(.*?)```\n<!-- /install-commands -->", readme, re.S)
    assert block, "bindings/python/README.md lost its install-commands block"
    root, home = tmp_path / "project", tmp_path / "home"
    home.mkdir()
    shutil.copytree(SOURCE_DIR / "bindings" / "python", root / "bindings" / "python",
                    ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    shutil.copytree(SOURCE_DIR / "share" / "scenes", root / "share" / "scenes")
    (root / "libspam").symlink_to(SOURCE_DIR / "libspam")
    (root / "build").symlink_to(libdir)
    env = child_env()
    for name in ("PYTHONPATH", "SPAM_SOURCE_DIR", "SPAM_LIBRARY_DIR", "SPAM_INCLUDE_DIR", "SPAM_SCENES"):
        env.pop(name, None)  # the installed package and its own scenes, nothing of this build tree's
    env["HOME"] = str(home)
    run = subprocess.run(["bash", "-euo", "pipefail", "-c", block.group(1)], capture_output=True, text=True, env=env,
                         cwd=root, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stdout.strip().splitlines()[-1] == "100"
    # the installation carries the scene files, relative includes (chaos36 includes periodic36) resolved there
    venv = home / "venvs" / "spam"
    code = ("import spam; print(spam.__file__, spam.scene_file('chaos36')); s = spam.Simulation(scene='chaos36', ts_max_steps=20); "
            "s.solve(); print(s.option('spam_twin'), s.step_number)")
    run = subprocess.run([str(venv / "bin" / "python"), "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    where, result = run.stdout.strip().splitlines()[-2:]
    package, scene = where.split()
    assert package.startswith(str(venv)) and scene.startswith(str(venv)) and result == "chaos 20"


# (j) gravity, a uniform body force: free fall is exact, energy and the wall balances include it

def test_gravity_free_fall(periodic36):
    g = -0.2
    with spam.Simulation(periodic36, gravity=[0.0, g], ts_max_steps=1000) as sim:
        m, n = mass(sim), sim.nglobal
        x0, v0 = sim.positions.copy(), sim.velocities.copy()
        e0 = sim.energies()
        sim.step(200)
        t = sim.time
        # the pair forces cancel: the momentum grows as N m g t, the centre of mass falls as g t^2 / 2
        p = sim.energies()["momentum"]
        assert p[0] == pytest.approx(0.0, abs=1e-12) and p[1] == pytest.approx(n * m * g * t, rel=1e-12)
        com = sim.positions.mean(axis=0) - x0.mean(axis=0)
        assert com[1] == pytest.approx(v0[:, 1].mean() * t + 0.5 * g * t * t, rel=1e-10)
        # the potential energy -m g y of the unwrapped positions keeps E constant to RK4's accuracy
        y = sim.positions[:, 1]
        assert sim.energies()["potential"] == pytest.approx(-m * g * y.sum(), rel=1e-12)
        sim.solve()
        assert sim.figure("energy_drift_rel") < 1e-7
        assert abs(sim.energies()["total"] - e0["total"]) < 1e-7 * abs(e0["total"])
    with pytest.raises(spam.Error, match="-spam_gravity takes 2 components"):
        with spam.Simulation(periodic36, gravity=[0.0, -1.0, 0.0]) as sim:
            sim.setup()


def test_gravity_with_walls():
    # the heat-flow channel under gravity: the bulk's energy now includes -m g y and its momentum gravity's
    # impulse, so both balances still close; and the gas settles, densest at the bottom (hydrostatics: with
    # P = rho e and e ~ 1, rho falls by about e^(-0.05 x 15) ~ 0.5 across the channel)
    g = -0.05
    with spam.Simulation(scene="heatflow", gravity=[0.0, g], ts_max_steps=4000, spam_average_after=100) as sim:
        sim.solve()
        s = sim.summary()
        n_bulk, t = int(np.sum(sim.types == 0)), sim.time
    f = s["figures"]
    assert f["energy_accounting_error_rel"] < 1e-6
    assert f["momentum_balance_error"] < 1e-12 * n_bulk * abs(g) * t  # rounding of the summed impulses
    rho = [r for r in s["profiles"]["rho"] if r is not None]
    assert len(rho) >= 8 and np.mean(rho[:4]) > 1.3 * np.mean(rho[-4:])


# (k) adaptive steps respect the Verlet skin: no step is taken, found stale and redone

def test_adaptive_steps_within_the_skin(periodic36):
    opts = dict(ts_rk_type="5dp", ts_adapt_type="basic", ts_rtol=1e-4, ts_atol=1e-4, ts_max_time=10.0,
                ts_max_steps=100000, ts_exact_final_time="matchstep")
    with spam.Simulation(periodic36, **opts) as sim:
        sim.solve()
        cost, steps, t = sim.summary()["cost"], sim.step_number, sim.time
        vmax = np.sqrt((sim.velocities ** 2).sum(axis=1)).max()
        skin = float(sim.option("spam_skin") or 0.2 * 1.5)
    assert t == pytest.approx(10.0)
    # the error control alone proposes steps of ~1.7 here, 2.5 x the sound estimate: each was redone twice
    assert cost["step_redos"] == 0 and cost["rhs_evaluations"] <= 7 * steps + 7
    assert 10.0 / steps <= 0.4 * skin / vmax * 1.5  # the mean step is of the order of the skin bound


# (k) figures may be strings: an unstable run says why, in words, beside its numeric reason
def test_unstable_why_is_a_string(periodic36):
    with spam.Simulation(periodic36, eos="dense", e0=0.0, ts_max_steps=100) as sim:
        with pytest.raises(spam.UnstableError):
            sim.solve()
        figures = sim.summary()["figures"]
        assert figures["unstable"] == 1 and figures["unstable_reason"] == 5
        assert figures["unstable_why"] == "a density and energy outside the range of the equation of state -spam_eos"
        with pytest.raises(KeyError):
            sim.figure("unstable_why")  # figure() returns numbers only


# (l) each scene names its headline figures; the summary lists them, the printed table leads with them
def test_headline_figures():
    with spam.Simulation(scene="couette", ts_max_steps=300) as sim:
        sim.solve()
        s = sim.summary()
        assert s["headline"][:2] == ["wall_momentum_transfer", "wall_momentum_transfer_err"]
        assert all(name in s["figures"] for name in s["headline"])
        assert s["figures"]["average_rule"].startswith("all")  # 300 steps end before -spam_average_after


# (k) the README's scene table is made from the recorded figures, not typed

def test_readme_scene_table_is_the_recorded_figures():
    import subprocess
    from conftest import SOURCE_DIR
    import sys
    run = subprocess.run([sys.executable, str(SOURCE_DIR / "share" / "tools" / "scene_table.py"), "--check"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr


# (k) the README's Layout block is the tree: every module and top-level directory, every term and monitor file,
# every private header, each where it belongs; the modules in the layer order of tests/c/check_layering.py

def _tracked_files(root):
    """The repository's tracked files (git ls-files), relative paths; outside a git work tree, the files on disk
    but for the build trees and caches .gitignore names."""
    import fnmatch
    import os
    import subprocess
    try:
        run = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], capture_output=True, timeout=60)
        if run.returncode == 0 and run.stdout:
            return [f for f in run.stdout.decode().split("\0") if f]
    except OSError:
        pass
    ignore = [".git"] + [ln.strip().strip("/") for ln in (root / ".gitignore").read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    files = []
    for top, dirs, names in os.walk(root):
        dirs[:] = [d for d in dirs if not any(fnmatch.fnmatch(d, pat) for pat in ignore)]
        files += [os.path.relpath(os.path.join(top, n), root) for n in names if not any(fnmatch.fnmatch(n, pat) for pat in ignore)]
    return files


def _layout_entries(readme):
    """The fenced block after '## Layout' as entries (paths, text): the names of the path column (the text before
    the first run of two blanks), a bare 'eos/' after 'libspam/src/kernel/' taken as libspam/src/eos/, and the
    entry's whole text, its continuation lines (those that start with a blank) included."""
    import re
    lines = readme.splitlines()
    assert "## Layout" in lines, "README.md has no '## Layout' section"
    k = lines.index("## Layout") + 1
    while k < len(lines) and not lines[k].startswith("```"):
        k += 1
    assert k < len(lines), "README.md's Layout section has no fenced block"
    entries = []
    for line in lines[k + 1:]:
        if line.startswith("```"):
            break
        if not line.strip():
            continue
        if line[0].isspace():
            assert entries, f"README.md's Layout block starts with a continuation line: {line!r}"
            entries[-1][1].append(line)
            continue
        tokens = re.split(r"\s{2,}", line.strip(), maxsplit=1)[0].split()
        base = tokens[0].rstrip("/").rpartition("/")[0]
        paths = [tokens[0]] + [t if "/" in t.rstrip("/") or not base else f"{base}/{t}" for t in tokens[1:]]
        entries.append((paths, [line]))
    assert entries, "README.md's Layout block is empty"
    return [(paths, "\n".join(text)) for paths, text in entries]


def test_readme_layout_is_the_tree():
    import ast
    import re
    from pathlib import PurePosixPath
    from conftest import SOURCE_DIR

    entries = _layout_entries((SOURCE_DIR / "README.md").read_text())
    named = {p.rstrip("/") for paths, _ in entries for p in paths}
    files = _tracked_files(SOURCE_DIR)
    dirs = {str(parent) for f in files for parent in PurePosixPath(f).parents if str(parent) != "."}
    missing = []

    def entry_of(d):
        return "\n".join(text for paths, text in entries if d in {p.rstrip("/") for p in paths})

    def word(name, text):
        return re.search(r"(?<![\w])" + re.escape(name) + r"(?![\w])", text)

    # what the block names exists
    for p in sorted(named):
        if not (SOURCE_DIR / p).exists():
            missing.append(f"{p}: named in the Layout block, not in the tree")
    # every directory of libspam/src and of libspam/include/spam/impl, every tracked top-level directory
    for d in sorted(dirs):
        if (d.startswith("libspam/src/") or d == "libspam/include/spam/impl" or d.startswith("libspam/include/spam/impl/")) and d not in named:
            missing.append(f"{d}/: a directory the Layout block does not name")
    for top in sorted({f.split("/")[0] for f in files if "/" in f}):
        if not any(p == top or p.startswith(top + "/") for p in named):
            missing.append(f"{top}/: a top-level directory the Layout block does not name")
    # every term and monitor by its stem (not the registry and the list, term.c and monitor.c), in its entry
    for d, skip in (("libspam/src/terms", "term"), ("libspam/src/monitor", "monitor")):
        text = entry_of(d)
        for f in sorted(f for f in files if PurePosixPath(f).parent == PurePosixPath(d) and f.endswith(".c")):
            stem = PurePosixPath(f).stem
            if stem != skip and not word(stem, text):
                missing.append(f"{f}: '{stem}' is not named in the Layout line(s) of {d}/")
    # every private header: those of libspam/include/spam/impl in its entry, those of libspam/src in their module's
    impl = entry_of("libspam/include/spam/impl")
    for f in sorted(f for f in files if f.startswith("libspam/include/spam/impl/") and f.endswith(".h")):
        if not word(PurePosixPath(f).stem, impl):
            missing.append(f"{f}: '{PurePosixPath(f).stem}' is not named in the Layout line(s) of libspam/include/spam/impl/")
    for f in sorted(f for f in files if f.startswith("libspam/src/") and f.endswith(".h")):
        d = str(PurePosixPath(f).parent)
        if not word(PurePosixPath(f).name, entry_of(d)):
            missing.append(f"{f}: '{PurePosixPath(f).name}' is not named in the Layout line(s) of {d}/")
    # "The modules above are listed from the bottom layer up": check_layering.py's order
    m = re.search(r"^order = (\[[^\]]*\])", (SOURCE_DIR / "tests" / "c" / "check_layering.py").read_text(), re.M)
    assert m, "tests/c/check_layering.py has no 'order = [...]' list of the modules"
    order = ast.literal_eval(m.group(1))
    listed = []
    for paths, _ in entries:
        for p in paths:
            mod = p.rstrip("/")
            if mod.startswith("libspam/src/") and mod.count("/") == 2 and mod[len("libspam/src/"):] not in listed:
                listed.append(mod[len("libspam/src/"):])
    if [x for x in listed if x in order] != [x for x in order if x in listed]:
        missing.append(f"the modules of the Layout block are in the order {', '.join(listed)}; "
                       f"tests/c/check_layering.py's layers, lowest first, are {', '.join(order)}")
    assert not missing, "README.md's Layout block (## Layout) does not match the tree:\n  " + "\n  ".join(missing)


# (l) a callback that stops the run on one rank stops it on every rank (no rank waits forever)

def test_callback_stop_on_one_rank(tmp_path, periodic36):
    code = f"""
        import spam
        rank, size = spam.comm_world()
        sim = spam.Simulation({periodic36!r})
        sim.run(10.0, callback=lambda s: not (rank == 1 and s.step_number >= 20), every=10)
        open(f"rank{{rank}}.txt", "w").write(str(sim.step_number))  # a file each: the ranks' stdout interleaves
    """
    run_python(tmp_path, code, nproc=2, timeout=60)
    assert [(tmp_path / f"rank{r}.txt").read_text() for r in (0, 1)] == ["20", "20"]


# (m) what the library prints goes through sys.stdout: redirect_stdout (and a notebook) sees it

def test_library_printing_goes_through_sys_stdout(periodic36):
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        with spam.Simulation(periodic36, ts_max_steps=100, spam_monitor=50) as sim:
            sim.solve()
            sim.view_figures()
    text = buf.getvalue()
    assert "    50 t     2.5000  kinetic" in text and "energy_drift_rel" in text and "cost:" in text


# (n) chosen monitor columns, to a log file, with speed and time left

def test_monitor_columns_and_log(tmp_path):
    from conftest import SCENES
    log = tmp_path / "run.log"
    with spam.Simulation(str(SCENES / "couette.opts"), ts_max_steps=400, spam_monitor=100, spam_log=str(log),
                         spam_monitor_columns="step,total,energy_error,temperature,wall_heat,wall_work") as sim:
        sim.solve()
        f = sim.figures()
    lines = log.read_text().splitlines()
    assert lines[0].split() == ["step", "total", "energy_error", "temperature", "wall_heat", "wall_work"]
    rows = [ln.split() for ln in lines[1:]]
    assert [int(r[0]) for r in rows] == [0, 100, 200, 300, 400]
    total = np.array([float(r[1]) for r in rows])
    np.testing.assert_allclose([float(r[2]) for r in rows], (total - total[0]) / abs(total[0]), rtol=1e-12, atol=1e-15)
    assert float(rows[0][3]) == pytest.approx(1.0, rel=1e-12)  # the bulk starts at T = 1
    assert "steps/s" in lines[2] and "ETA" in lines[2] and "ETA" not in lines[-1]
    # the walls' work turns into heat, and the bulk's energy rises by work less heat
    # (to the energy accounting of RK4, ~1e-6 of the bulk energy)
    assert float(rows[-1][5]) > 0 and float(rows[-1][5]) - float(rows[-1][4]) == pytest.approx(total[-1] - total[0], abs=1e-6 * total[0])
    with pytest.raises(spam.Error, match="unknown column foo; the columns are step, t"):
        spam.Simulation(str(SCENES / "couette.opts"), spam_monitor=10, spam_monitor_columns="step,foo").setup()
