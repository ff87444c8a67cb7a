"""-spam_ensemble K: independent starts run by groups of ranks, and the between-start statistics of the
headline figures. The ensemble's figures must be the members' statistics, the members must be the runs one
would get by hand with their seeds, and the ranks must not change the answer."""
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import PERIODIC36, child_env

STEPS = ["-ts_max_steps", "1500"]


def spam_exe():
    import spam
    exe = Path(spam.__file__).resolve().parents[2] / "spam"  # BUILD/python/spam -> BUILD/spam
    if not exe.exists():
        pytest.skip("not a CMake build tree: no spam driver beside python/")
    return str(exe)


def run(tmp_path, name, args, nproc=1):
    summary = tmp_path / f"{name}.json"
    cmd = [spam_exe(), "-options_file", str(PERIODIC36), *STEPS, "-spam_summary", str(summary), *args]
    if nproc > 1:
        mpiexec = os.environ.get("SPAM_MPIEXEC") or shutil.which("mpiexec")
        if not mpiexec:
            pytest.skip("no mpiexec")
        cmd = [mpiexec, "--oversubscribe", "-n", str(nproc)] + cmd
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=child_env(), cwd=tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return json.loads(summary.read_text())


def test_ensemble_figures_are_the_members_statistics(tmp_path):
    K, base = 4, 7
    ens = run(tmp_path, "ens", ["-spam_ensemble", str(K), "-spam_seed", str(base), "-spam_ensemble_member_files"])
    f = ens["figures"]
    assert f["ensemble_members"] == K and f["ensemble_seeds"] == [base + m for m in range(K)]
    # the option database is as it was given: the summary records the base seed and the ensemble's own file
    assert ens["options"]["spam_seed"] == str(base) and ens["options"]["spam_ensemble"] == str(K)
    assert ens["headline"][:3] == ["internal_energy_mean_ensemble_mean", "internal_energy_mean_ensemble_err",
                                   "internal_energy_mean_within_err"]
    x = np.array(f["internal_energy_mean_members"])
    e = np.array(f["internal_energy_mean_err_members"])
    assert len(set(x)) == K, "different seeds must give different starts"
    assert f["internal_energy_mean_ensemble_mean"] == pytest.approx(x.mean(), rel=1e-14)
    assert f["internal_energy_mean_ensemble_err"] == pytest.approx(x.std(ddof=1) / np.sqrt(K), rel=1e-12)
    assert f["internal_energy_mean_ensemble_spread"] == pytest.approx(x.std(ddof=1), rel=1e-12)
    assert f["internal_energy_mean_within_err"] == pytest.approx(np.sqrt((e ** 2).sum()) / K, rel=1e-12)
    assert f["internal_energy_mean_ensemble_chi2"] == pytest.approx((((x - x.mean()) / e) ** 2).sum() / (K - 1), rel=1e-12)
    # each member is the run one gets by hand with its seed, bit for bit, and wrote its own summary
    for m in (0, K - 1):
        member = json.loads((tmp_path / f"ens-m{m}.json").read_text())
        alone = run(tmp_path, f"alone{m}", ["-spam_seed", str(base + m)])
        assert member["figures"]["internal_energy_mean"] == alone["figures"]["internal_energy_mean"] == x[m]
        assert member["options"]["spam_seed"] == str(base + m)
    # the cost is the members' together
    costs = [json.loads((tmp_path / f"ens-m{m}.json").read_text())["cost"] for m in range(K)]
    for c in ("rhs_evaluations", "pair_evaluations"):
        assert ens["cost"][c] == sum(m[c] for m in costs), c


def test_ensemble_ranks_do_not_change_the_answer(tmp_path):
    args = ["-spam_ensemble", "3"]
    serial = run(tmp_path, "serial", args)["figures"]
    groups = run(tmp_path, "groups", args, nproc=2)  # two groups of one rank: members 0, 2 and 1 at once
    assert groups["figures"]["ensemble_groups"] == 2
    shared = run(tmp_path, "shared", args + ["-spam_ensemble_groups", "1"], nproc=2)  # each member on both ranks
    for name, value in serial.items():
        if not name.endswith(("_members", "_mean", "_err", "_spread", "_chi2")):
            continue
        assert groups["figures"][name] == value, name  # the same serial runs, in another order
        # two ranks round differently, and this chaotic flow amplifies rounding over 1500 steps
        np.testing.assert_allclose(shared["figures"][name], value, rtol=1e-6, atol=1e-14, err_msg=name)


def test_ensemble_from_python(tmp_path):
    import spam
    sim = spam.Simulation(options_file=str(PERIODIC36), ts_max_steps=600, spam_ensemble=2,
                          spam_summary=str(tmp_path / "e.json"))
    sim.solve()
    f = sim.figures()
    assert f["ensemble_members"] == 2 and len(f["internal_energy_mean_members"]) == 2
    assert sim.step_number == 600 and sim.nglobal == 36
    with pytest.raises(spam.Error, match="holds no particle state of its own"):
        sim.positions
    with pytest.raises(spam.Error, match="not stepped by hand"):
        sim.step(1)
