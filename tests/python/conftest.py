"""Shared helpers for the spam Python tests: the scene files and fresh interpreters (for init order,
-malloc_debug and MPI runs). Run with /usr/bin/python3 -m pytest, PYTHONPATH=BUILD/python."""
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("SPAM_SOURCE_DIR") or Path(__file__).resolve().parents[2])
SCENES = SOURCE_DIR / "share" / "scenes"
PERIODIC36 = SCENES / "periodic36.opts"

# Once PETSc runs in this process, MPI's singleton set-up has exported PMIX_*/OMPI_MCA_* variables into
# the C environment; a child mpiexec inheriting them believes it is part of this job. os.environ is
# Python's copy from start-up, so passing it explicitly gives children a clean slate.
_MPI_JOB_PREFIXES = ("PMIX_", "ORTE_", "OPAL_", "OMPI_MCA_", "OMPI_APP_", "OMPI_COMM_", "OMPI_FIRST_", "OMPI_UNIVERSE_")


def child_env():
    env = {k: v for k, v in os.environ.items() if not k.startswith(_MPI_JOB_PREFIXES)}
    env.setdefault("SPAM_SOURCE_DIR", str(SOURCE_DIR))
    env["OMPI_ALLOW_RUN_AS_ROOT"] = "1"
    env["OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"] = "1"
    # the package under test, wherever this process found it
    import spam
    pkg_parent = str(Path(spam.__file__).resolve().parents[1])
    env["PYTHONPATH"] = os.pathsep.join([pkg_parent] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


def run_python(tmp_path, code, nproc=None, timeout=120):
    """Run code in a fresh interpreter (under mpiexec -n nproc if given); fail with its output."""
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent(code))
    cmd = [sys.executable, str(script)]
    if nproc:
        mpiexec = os.environ.get("SPAM_MPIEXEC") or shutil.which("mpiexec")
        if not mpiexec:
            pytest.skip("no mpiexec")
        cmd = [mpiexec, "--oversubscribe", "-n", str(nproc)] + cmd
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=child_env(), cwd=tmp_path)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed ({proc.returncode})\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}"
    return proc


@pytest.fixture
def periodic36():
    return str(PERIODIC36)
