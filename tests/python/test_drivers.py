"""The experiment drivers in drivers/python/: every driver built on drivers/python/_common.py runs in
--quick mode in a fresh interpreter from the project root, exits 0, and writes its JSON (every checked
figure inside its band, the runs with their cost) and its pictures. A new driver is picked up by itself.

    PYTHONPATH=BUILD/python /usr/bin/python3 -m pytest -q tests/python/test_drivers.py
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import SOURCE_DIR, child_env

DRIVERS = SOURCE_DIR / "drivers" / "python"


def drivers():
    """Scripts of drivers/python/ that use the shared machinery (plot_*.py and others are not drivers)."""
    return sorted(p.stem for p in DRIVERS.glob("*.py")
                  if not p.name.startswith("_") and "from _common import" in p.read_text())


@pytest.mark.parametrize("name", drivers())
def test_driver_quick(name, tmp_path):
    cmd = [sys.executable, "-B", str(DRIVERS / f"{name}.py"), "--quick", "--no-progress", "--out", str(tmp_path)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=child_env(), cwd=SOURCE_DIR)
    log = f"{' '.join(cmd)} -> {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    assert proc.returncode == 0, log

    result = json.loads((tmp_path / f"{name}.json").read_text())
    assert result["driver"] == name and result["quick"] is True, log
    assert result["passed"] is True and result["failed"] == [], log
    checked = {k: f for k, f in result["figures"].items() if f["band"] is not None}
    assert checked, f"{name} checks no figure against a band"
    for key, f in checked.items():
        assert f["ok"] is True, f"{key} = {f['value']} outside {f['band']}\n{log}"
    assert result["runs"], log
    for label, run in result["runs"].items():
        assert run["cost"]["wall_seconds"] > 0 and run["cost"]["rhs_evaluations"] > 0, label
        assert Path(run["summary_file"]).is_file(), label
    assert result["pictures"], f"{name} draws no picture"
    for picture in result["pictures"]:
        assert Path(picture).stat().st_size > 10000, picture
    assert "figure" in proc.stdout and "seed" in proc.stdout, "the figure table is printed"


def test_driver_fails_outside_band(tmp_path):
    """A figure outside its band makes a driver exit 1 and say which: periodic36 with four times the
    scene's time step drifts beyond its 1e-8 energy band."""
    cmd = [sys.executable, "-B", str(DRIVERS / "periodic36.py"), "--quick", "--no-progress", "--out", str(tmp_path),
           "--petsc", "-ts_dt 0.2"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=child_env(), cwd=SOURCE_DIR)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    result = json.loads((tmp_path / "periodic36.json").read_text())
    assert result["passed"] is False and "periodic36:energy_drift_rel" in result["failed"]
    assert result["petsc"] == {"ts_dt": "0.2"}
    assert "FAIL" in proc.stdout


def test_driver_two_ranks(tmp_path):
    """periodic36 under mpiexec -n 2 exits 0 with the serial run's figures, to 1e-10 relative (and 1e-13
    absolute, for the figures that are themselves rounding errors: momentum ~1e-15, energy drift).
    The two ranks sum the forces in another order, and the chaotic gas amplifies that 1e-16 difference
    by ~e^(0.23 t): at the --quick run's t = 100 the h = 1.5 figures differ by ~3e-6, at t = 20 by ~1e-13.
    So both runs stop at 400 steps (t = 20)."""
    mpiexec = os.environ.get("SPAM_MPIEXEC") or shutil.which("mpiexec")
    if not mpiexec:
        pytest.skip("no mpiexec")
    script = [sys.executable, "-B", str(DRIVERS / "periodic36.py"), "--quick", "--no-progress", "--petsc", "-ts_max_steps 400"]
    result = {}
    for ranks, launcher in ((1, []), (2, [mpiexec, "--oversubscribe", "-n", "2"])):
        out = tmp_path / f"np{ranks}"
        cmd = launcher + script + ["--out", str(out)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=child_env(), cwd=SOURCE_DIR)
        assert proc.returncode == 0, f"{' '.join(cmd)} -> {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
        result[ranks] = json.loads((out / "periodic36.json").read_text())
        assert result[ranks]["ranks"] == ranks and all(r["ranks"] == ranks for r in result[ranks]["runs"].values())
    serial, parallel = result[1]["figures"], result[2]["figures"]
    assert serial.keys() == parallel.keys() and serial
    for key, f in serial.items():
        a, b = f["value"], parallel[key]["value"]
        assert abs(a - b) <= 1e-10 * abs(a) + 1e-13, f"{key}: {a!r} on 1 rank, {b!r} on 2"


def test_shocktube_converges(tmp_path):
    """shocktube --quick: Sod's tube at N = 200 and 400 particles in the dense half. The L1 density error
    against the exact Riemann solution is what we measure (0.028 and 0.016, ~6.4 / N: first order, as shocks
    and contacts allow) within a 1.6x margin (10 / N), and it falls with N at a fitted order of at least 0.5
    (we see 0.84 from these two, 0.93 over N = 200 to 3200). Without viscosity the shock rings."""
    cmd = [sys.executable, "-B", str(DRIVERS / "shocktube.py"), "--quick", "--no-progress", "--out", str(tmp_path)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=child_env(), cwd=SOURCE_DIR)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    result = json.loads((tmp_path / "shocktube.json").read_text())
    l1 = result["l1"]
    assert l1["N200"]["rho"] <= 10.0 / 200 and l1["N400"]["rho"] <= 10.0 / 400, l1
    assert l1["N400"]["rho"] < 0.75 * l1["N200"]["rho"], l1
    for q in ("rho", "v", "p"):
        assert l1["N400"][q] < l1["N200"][q], (q, l1)
        assert result["fits"][q]["order"] >= 0.5, result["fits"]
    assert result["exact"]["p_star"] == pytest.approx(0.30313, abs=5e-6)
    assert result["figures"]["noav_over_av_ringing"]["value"] >= 3.0
