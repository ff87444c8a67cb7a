"""The binding itself: cffi sees spam.h's public functions (extracted at build time), each either exposed or
deliberately not, with PETSc's types as PETSc was configured; the shim's error capture."""
import importlib.util
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

import spam
from spam import _spam_cffi

from conftest import SOURCE_DIR

HEADER = SOURCE_DIR / "libspam" / "include" / "spam.h"


@pytest.fixture(scope="module")
def build():
    spec = importlib.util.spec_from_file_location("spam_build", SOURCE_DIR / "bindings" / "python" / "spam" / "_build.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # builds nothing: ffibuilder is a function cffi calls
    return mod


def test_every_public_function_exposed_or_listed(build):
    funcs = build.public_functions(str(HEADER))
    # the parser finds every PETSC_EXTERN function of the header
    text = re.sub(r"/\*.*?\*/", " ", HEADER.read_text(), flags=re.S)
    assert set(funcs) == set(re.findall(r"PETSC_EXTERN[^;(]*\b(Spam\w+)\s*\(", text))
    assert "SpamSimCreate" in funcs and "SpamSimStep" in funcs
    lib = _spam_cffi.lib
    for name in funcs:
        if name in build.NOT_EXPOSED:
            assert not hasattr(lib, name), f"{name} is listed as not exposed but the extension has it"
        else:
            assert hasattr(lib, name), f"{name} is public in spam.h but not in the extension: rebuild"
    assert set(build.NOT_EXPOSED) <= set(funcs)
    assert all(reason for reason in build.NOT_EXPOSED.values())


def test_petsc_types_as_configured():
    ffi = _spam_cffi.ffi
    inc = subprocess.run(["pkg-config", "--variable=includedir", "PETSc"], capture_output=True, text=True).stdout.strip()
    conf = Path(inc, "petscconf.h")
    if not inc or not conf.is_file():
        pytest.skip("no petscconf.h through pkg-config")
    big = re.search(r"^#define PETSC_USE_64BIT_INDICES 1", conf.read_text(), re.M)
    assert ffi.sizeof("PetscInt") == (8 if big else 4)
    assert ffi.sizeof("PetscReal") == 8 and ffi.sizeof("PetscInt64") == 8
    assert ffi.sizeof("SpamEnergies") == 7 * 8


def test_error_capture_and_recovery():
    # a failing call raises with PETSc's message; the handler is popped, so the next call works
    from spam import _call, ffi, lib
    spam.initialize()
    with pytest.raises(spam.Error, match="nothere.opts") as err:
        _call(lib.SpamOptionsInsertFile, ffi.NULL, b"nothere.opts")
    assert err.value.code
    r, s = ffi.new("int *"), ffi.new("int *")
    _call(lib.SpamPyCommWorld, r, s)
    assert 0 <= r[0] < s[0]
    buf = ffi.new("char[]", 64)
    assert lib.spam_last_error(buf, 64) == 0 and ffi.string(buf) == b""
    # an argument cffi refuses never reaches C, and leaves no handler behind
    with pytest.raises(TypeError):
        _call(lib.SpamPyCommWorld, "no", s)
    _call(lib.SpamPyCommWorld, r, s)


def test_ids_and_types_copied_as_numpy(periodic36):
    with spam.Simulation(periodic36) as sim:
        ids, types = sim.ids, sim.types
        assert ids.dtype == np.int64 and types.dtype == np.intc
        assert sorted(ids.tolist()) == list(range(sim.nglobal)) and set(types.tolist()) <= {0, 1, 2}
        assert sim.ids is not sim.ids and sim.density.flags.writeable
