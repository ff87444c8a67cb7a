"""Issue 21's Python side: the options a run recorded (spam.read_options on frame files, checkpoints and summaries),
frames as numpy arrays (sim.snapshot() gathered across ranks, spam.load(file, frame)), unstable runs raising
spam.UnstableError, errors that name the keywords the user wrote (box=, particles=), a "did you mean" for
misspelled keywords, the summary's top-level status, and every public name documented."""
import inspect
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import spam
from conftest import PERIODIC36, SCENES, SOURCE_DIR, run_python


# ---------------------------------------------------------------- 1. the options a run recorded

def _run_writing_every_kind(tmp_path, **kw):
    out, ck, js = tmp_path / "o.h5", tmp_path / "c.h5", tmp_path / "s.json"
    x = np.array([[(i % 6) + 0.5, (i // 6) + 0.5] for i in range(36)])
    with spam.Simulation(str(PERIODIC36), ts_max_steps=20, particles=dict(x=x, e=np.full(36, 1 / 36)),
                         box=([-30, -30], [6, 6]), spam_output=str(out), spam_output_every=10,
                         spam_checkpoint=str(ck), spam_checkpoint_every=10, spam_summary=str(js),
                         options={"spam_name": "my run", "-spam_flag_for_test": None, "spam_unused": "warn"}, **kw) as sim:
        sim.solve()
        mine = {k: sim.option(k) for k in ("spam_box_lo", "spam_box_hi", "ts_max_steps", "spam_h")}
    return out, ck, js, mine


def test_read_options_of_frames_checkpoints_and_summaries(tmp_path):
    out, ck, js, mine = _run_writing_every_kind(tmp_path)
    kinds = {name: spam.read_options(path) for name, path in (("output", out), ("checkpoint", ck), ("summary", js))}
    for name, opts in kinds.items():
        assert all(isinstance(k, str) and isinstance(v, str) for k, v in opts.items()), name
        # a value that starts with a dash is a value, not a name
        assert opts["spam_box_lo"] == "-30.0,-30.0" == mine["spam_box_lo"], name
        assert "30.0,-30.0" not in opts and "-30.0,-30.0" not in opts, name
        assert opts["spam_box_hi"] == "6.0,6.0" and opts["ts_max_steps"] == "20" and opts["spam_h"] == mine["spam_h"], name
        assert opts["spam_flag_for_test"] == "", name  # a flag
        assert opts["spam_scene"] == "particles", name
    # the HDF5 files keep a value with blanks whole (PETSc's text is not quoted: the words up to the next name)
    assert kinds["output"]["spam_name"] == kinds["checkpoint"]["spam_name"] == "my run"
    assert kinds["output"] == kinds["checkpoint"]
    with pytest.raises(ValueError, match="neither a spam HDF5 file"):
        (tmp_path / "x.txt").write_text("-spam_h 1\n")
        spam.read_options(tmp_path / "x.txt")


def test_parse_options_follows_petscs_rule_for_names():
    assert spam.parse_options("-spam_box_lo -30,-30 -ts_dt 0.02 -flag -spam_x -1e-3 -spam_y -inf -spam_z -.5") == {
        "spam_box_lo": "-30,-30", "ts_dt": "0.02", "flag": None, "spam_x": "-1e-3", "spam_y": "-inf", "spam_z": "-.5"}
    assert spam.parse_options("-spam_name 'my run'") == {"spam_name": "my run"}
    assert spam.parse_options("-spam_name my run", quotes=False) == {"spam_name": "my run"}
    with pytest.raises(ValueError, match="not an option name"):
        spam.parse_options("-spam_name my run")
    with pytest.raises(ValueError, match="not an option name"):
        spam.parse_options("stray -spam_h 1")


def test_drivers_use_the_packages_parser_and_gather():
    common = (SOURCE_DIR / "drivers" / "python" / "_common.py").read_text()
    assert "def parse_petsc" not in common and "shlex" not in common and "petsc4py" not in common
    assert "self.spam.parse_options(" in common and "self.spam.gather(" in common


# ---------------------------------------------------------------- 2. frames as arrays

def test_snapshot_is_the_sorted_frame_and_load_reads_it_back(tmp_path):
    out = tmp_path / "f.h5"
    with spam.Simulation(str(PERIODIC36), ts_max_steps=30, spam_output=str(out), spam_output_every=10) as sim:
        sim.step(10)
        snap = sim.snapshot()
        o = np.argsort(sim.ids)
        np.testing.assert_array_equal(snap.ids, np.arange(36))
        np.testing.assert_array_equal(snap.positions, sim.positions[o])
        np.testing.assert_array_equal(snap.velocities, sim.velocities[o])
        np.testing.assert_array_equal(snap.e, sim.internal_energy[o])
        np.testing.assert_array_equal(snap.density, sim.density[o])
        assert snap.time == sim.time and snap.step == 10 and snap.n == 36 and snap.dim == 2
        np.testing.assert_array_equal(snap.box_lo, [0, 0]) and np.testing.assert_array_equal(snap.box_hi, [6, 6])
        assert snap.periodic.tolist() == [True, True]
        sim.solve()
        last = sim.snapshot()
    frame1 = spam.load(out, frame=1)  # frames 0 (step 0), 1 (step 10), 2, 3 (step 30)
    assert frame1.step == 10 and frame1.time == snap.time
    for name in ("positions", "velocities", "internal_energy", "ids", "types", "box_lo", "box_hi", "periodic"):
        np.testing.assert_array_equal(getattr(frame1, name), getattr(snap, name), err_msg=name)
    np.testing.assert_allclose(frame1.density, snap.density, rtol=1e-14)
    final = spam.load(out)  # the last
    assert final.step == 30 and np.array_equal(final.positions, last.positions)
    assert spam.load(out, frame=-4).step == 0
    with pytest.raises(IndexError, match="4 frame"):
        spam.load(out, frame=4)


def test_a_run_from_a_snapshot_continues_the_run():
    """Its own particles in another order of summation: the path to rounding, as set_state's (test_particles)."""
    with spam.Simulation(str(PERIODIC36), ts_max_steps=200) as a:
        a.step(100)
        snap = a.snapshot()
        a.step(100)
        want = a.snapshot().positions
    with spam.Simulation(str(PERIODIC36), ts_max_steps=100, particles=snap) as b:
        assert b.option("spam_scene") == "particles" and b.option("spam_box_lo") == "0.0,0.0"
        b.step(100)
        np.testing.assert_allclose(b.snapshot().positions, want, rtol=0, atol=1e-10)


def test_snapshot_on_two_ranks_is_the_serial_frame_on_every_rank(tmp_path):
    code = f"""
        import json, numpy as np, spam
        with spam.Simulation({str(SCENES / 'couette.opts')!r}, ts_max_steps=20) as sim:
            sim.step(20)
            s = sim.snapshot()
            rank, size = spam.comm_world()
            g = spam.gather(np.full((rank + 1, 2), rank))  # rank order, on every rank
            with open(f"snap-{{size}}-{{rank}}.json", "w") as fh:  # one file a rank: printed lines would interleave
                json.dump(dict(rank=rank, nlocal=sim.nlocal, n=s.n, ids=s.ids.tolist(), x=s.positions.tolist(),
                               types=s.types.tolist(), gathered=g.tolist()), fh)
    """
    run_python(tmp_path, code)
    run_python(tmp_path, code, nproc=2)
    serial = json.loads((tmp_path / "snap-1-0.json").read_text())
    lines = [json.loads((tmp_path / f"snap-2-{r}.json").read_text()) for r in (0, 1)]
    assert sorted(p["rank"] for p in lines) == [0, 1]
    assert all(0 < p["nlocal"] < p["n"] for p in lines)  # the particles are shared out ...
    for p in lines:  # ... and each rank holds the whole frame, sorted by id
        assert p["n"] == serial["n"] and p["ids"] == serial["ids"] == sorted(serial["ids"]) and p["types"] == serial["types"]
        np.testing.assert_allclose(p["x"], serial["x"], rtol=0, atol=1e-10)
        assert p["gathered"] == [[0, 0], [1, 1], [1, 1]]


# ---------------------------------------------------------------- 3. unstable runs raise

def test_unstable_solve_raises_with_the_post_mortem(tmp_path):
    js = tmp_path / "s.json"
    with spam.Simulation(str(PERIODIC36), ts_max_steps=100, ts_dt=5.0, spam_summary=str(js)) as sim:
        with pytest.raises(spam.UnstableError) as info:
            sim.solve()
        err = info.value
        assert isinstance(err, spam.Error)
        f = sim.figures()
        assert f["unstable"] == 1
        assert (err.step, err.particle, err.quantity) == (f["unstable_step"], f["unstable_particle"], f["unstable_quantity"])
        assert err.value == f["unstable_value"] and err.why == f["unstable_why"]
        assert f"step {err.step}" in str(err) and err.quantity in str(err)
        assert sim.summary()["status"] == "unstable"
    assert js.is_file() and spam.read_summary(js)["status"] == "unstable"  # the summary is written before the raise


def test_unstable_step_and_run_raise():
    with spam.Simulation(str(PERIODIC36), ts_max_steps=1000, spam_blowup_energy=1e-12, ts_dt=0.2) as sim:
        assert sim.unstable() is None
        with pytest.raises(spam.UnstableError) as info:
            sim.step(500)
        assert info.value.quantity == "E" and info.value.step == sim.step_number < 500
        assert sim.unstable()["step"] == info.value.step
        with pytest.raises(spam.UnstableError):  # it stays stopped
            sim.step(1)
        assert sim.step_number == info.value.step
    with spam.Simulation(str(PERIODIC36), ts_max_steps=1000, spam_blowup_energy=1e-12, ts_dt=0.2) as sim:
        with pytest.raises(spam.UnstableError):
            sim.run(100.0)
        assert sim.time < 100.0


def test_a_stable_run_does_not_raise():
    with spam.Simulation(str(PERIODIC36), ts_max_steps=50) as sim:
        sim.step(10)
        sim.solve()
        assert sim.unstable() is None and sim.figures()["unstable"] == 0
        assert sim.summary()["status"] == "finished" and sim.summary()["stopped"] is None


# ---------------------------------------------------------------- 4. errors name the keywords the user wrote

def test_box_forms_and_errors_name_box():
    x = np.array([[1.0, 1.0], [3.0, 3.0], [5.0, 5.0]])
    # two numbers are lo and hi: refused for 2D particles, with the forms there are
    with pytest.raises(ValueError, match=r"box=\[12, 12\].*dict\(L=.*dict\(lo=\.\.\., hi=\.\.\., periodic=\.\.\.\)"):
        spam.Simulation(str(PERIODIC36), particles=dict(x=x), box=[12, 12])
    with pytest.raises(ValueError, match=r"hi must exceed lo.*dict\(L="):
        spam.Simulation(str(PERIODIC36), particles=dict(x=x), box=([0, 6], [6, 0]))
    # HOOMD's lengths, centred on the origin
    with spam.Simulation(str(PERIODIC36), particles=dict(x=x - 3), box=dict(L=[6, 6])) as sim:
        sim.setup()
        assert [a.tolist() for a in sim.box()] == [[-3, -3], [3, 3]] and sim.periodic().tolist() == [True, True]
    with spam.Simulation(str(PERIODIC36), particles=dict(x=x - 3), box=dict(L=[6, 6], periodic=[True, False])) as sim:
        sim.setup()
        assert sim.periodic().tolist() == [True, False]
    # the C side's message about -spam_box_lo/-spam_box_hi names box=
    with pytest.raises(spam.Error) as info:
        spam.Simulation(str(PERIODIC36), particles=dict(x=np.array([[1.0, 1.0], [5.0, 30.0]])),
                        box=dict(lo=[0, 0], hi=[6, 6], periodic=[True, False])).setup()
    assert "outside the box" in info.value.message and "(box=)" in info.value.message
    assert "-spam_box_lo" not in info.value.message


def test_particles_errors_name_particles(tmp_path):
    with pytest.raises(spam.Error) as info:
        spam.Simulation(str(PERIODIC36), particles=dict(x=np.zeros((0, 2))), box=([0, 0], [6, 6])).setup()
    assert "particles=" in info.value.message and "SpamSimSetParticles" not in info.value.message
    with pytest.raises(spam.Error) as info:
        spam.Simulation(str(PERIODIC36), particles=dict(x=np.array([[1.0, 1.0], [1.0, 1.0]])), box=([0, 0], [6, 6])).setup()
    assert "coincident" in info.value.message and "particles=" in info.value.message
    assert "SpamSimSetParticles" not in info.value.message
    with pytest.raises(FileNotFoundError, match="particles="):
        spam.Simulation(str(PERIODIC36), particles=tmp_path / "none.h5")
    out = tmp_path / "f.h5"
    with spam.Simulation(str(PERIODIC36), ts_max_steps=1) as sim:
        sim.write(out)
    with pytest.raises(spam.Error) as info:
        spam.Simulation(str(PERIODIC36), particles=out, spam_dim=3).setup()
    assert info.value.message.startswith(f"particles= {out}") and "-spam_particles_file" not in info.value.message
    with pytest.raises(spam.Error) as info:
        spam.Simulation(str(PERIODIC36), restart=tmp_path / "none.h5").setup()
    assert info.value.message.startswith("restart= ") and "-spam_restart" not in info.value.message


def test_misspelled_keywords_say_what_was_meant():
    with pytest.raises(spam.Error) as info:
        spam.Simulation(str(PERIODIC36), kernal="cusp").setup()
    assert "keyword kernal= (-spam_kernal): did you mean kernel= (-spam_kernel)?" in info.value.message
    with pytest.raises(spam.Error, match=r"did you mean ts_max_steps="):
        spam.Simulation(str(PERIODIC36), ts_max_step=10).setup()
    with pytest.raises(spam.Error, match=r"did you mean (.* or )?spam_blowup_energy="):
        spam.Simulation(str(PERIODIC36), spam_blowup_enrgy=10).setup()
    with pytest.raises(spam.Error) as info:  # nothing close: no guess
        spam.Simulation(str(PERIODIC36), zzzqqq=1).setup()
    assert "did you mean" not in str(info.value)


# ---------------------------------------------------------------- 5. documentation

def _doc(obj):
    return inspect.getdoc(obj) or ""


def test_every_keyword_and_public_name_is_documented():
    assert sorted(set(spam.__all__)) == sorted(spam.__all__)
    public = {n for n, o in vars(spam).items() if not n.startswith("_") and getattr(o, "__module__", None) == "spam"}
    public.discard("spam_py_write")  # cffi's extern "Python" callback: its name is the C declaration's
    assert public <= set(spam.__all__), public - set(spam.__all__)
    for name in spam.__all__:
        assert len(_doc(getattr(spam, name))) > 40, f"spam.{name} has no docstring"
    doc = _doc(spam.Simulation)
    for name, p in inspect.signature(spam.Simulation.__init__).parameters.items():
        if name in ("self", "kw"):
            continue
        assert re.search(rf"^\s+{name}\s{{2,}}\S", doc, re.M), f"Simulation's docstring does not describe {name}="
    for cls in (spam.Simulation, spam.Snapshot):
        for name, member in vars(cls).items():
            if name.startswith("_"):
                continue
            target = member.fget if isinstance(member, property) else member
            assert callable(target) and len(_doc(target)) > 10, f"{cls.__name__}.{name} has no docstring"


def test_petsc_swarm_state_field_is_explained_and_the_solution_holds_it():
    petsc4py = pytest.importorskip("petsc4py")
    assert 'already active' in _doc(spam.Simulation.petsc_swarm) and "petsc_solution" in _doc(spam.Simulation.petsc_swarm)
    from petsc4py import PETSc
    with spam.Simulation(str(PERIODIC36), ts_max_steps=10) as sim:
        sim.step(2)
        with pytest.raises(PETSc.Error):
            sim.petsc_swarm().getField("u")
        u = sim.petsc_solution().getArray().reshape(sim.nlocal, -1)
        np.testing.assert_array_equal(u[:, :2 * sim.dim + 1], sim.state)


def test_readme_says_ctrl_c_stops_solve():
    text = (SOURCE_DIR / "bindings" / "python" / "README.md").read_text()
    assert "takes effect only when the call returns" not in text
    assert "SIGINT" in text and "KeyboardInterrupt" in text and "UnstableError" in text


def test_an_ensembles_status_is_finished():
    with spam.Simulation(str(PERIODIC36), ts_max_steps=30, spam_ensemble=2) as sim:
        assert sim.summary()["status"] == "running"
        sim.solve()
        assert sim.summary()["status"] == "finished" and sim.summary()["stopped"] is None
