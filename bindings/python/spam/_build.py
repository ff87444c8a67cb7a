"""cffi builder (API mode) for spam._spam_cffi, the compiled half of the Python package.

cffi sees the real public header: the Spam* declarations are extracted from libspam/include/spam.h at build
time (public_functions below: its PETSC_EXTERN lines), after _shim.h, which declares the PETSc types they use
(cffi cannot parse PETSc's headers) and the small C shim _shim.c (error capture, argv, PETSC_COMM_WORLD, stdout
routing, private options). cffi's generated C includes spam.h, so the compiler checks every declaration against
the library: the binding cannot drift. Every public function is either exposed or listed in NOT_EXPOSED with
the reason (tests/python/test_binding.py checks that).

Where libspam is comes from the environment (CMake sets both; for pip, see README.md):
  SPAM_INCLUDE_DIR   directory holding spam.h     (default: ../../../libspam/include from here)
  SPAM_LIBRARY_DIR   directory holding libspam.so (required)
PETSc, HDF5 and MPI flags come from pkg-config (PETSc, hdf5-openmpi) and mpicc --showme.

Run directly to build into a directory:  python3 _build.py --outdir BUILD/python
(the extension lands in BUILD/python/spam/); setup.py uses `ffibuilder` via cffi_modules.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys

import cffi

HERE = os.path.dirname(os.path.abspath(__file__))

# Public functions of spam.h that the Python package deliberately does not see, with the reason.
NOT_EXPOSED = {
    "SpamInitialize": "argv must outlive PETSc: the shim's spam_initialize owns the copy",
    "SpamFinalizePackage": "PetscFinalize calls it",
    "SpamSimCreate": "takes an MPI_Comm: the shim's SpamPySimCreate (PETSC_COMM_WORLD, private options)",
    "SpamOptionsCheckFinite": "takes an MPI_Comm; SpamSimSetFromOptions calls it",
    "SpamOptionsCheckUnused": "takes an MPI_Comm; SpamSimSetCheckUnused is the per-simulation form",
    "SpamOptionsCopy": "the shim's SpamPySimCreate copies the global database",
    "SpamOptionsErrorMessage": "the shim's error handler names the option with it",
    "SpamKernelRegister": "a C create function: new models are C extensions",
    "SpamEOSRegister": "a C create function: new models are C extensions",
    "SpamPotentialRegister": "a C create function: new models are C extensions",
    "SpamSceneRegister": "a C create function: new models are C extensions",
    "SpamTermRegister": "a C create function: new models are C extensions",
    "SpamKernelSetShape": "for a kernel's C create function",
    "SpamEOSSetFunctions": "for an EOS's C create function",
    "SpamEOSSetSound": "for an EOS's C create function",
    "SpamEOSSetData": "for an EOS's C create function",
    "SpamEOSGetMass": "for an EOS's C callbacks",
    "SpamEOSGetData": "for an EOS's C callbacks",
    "SpamPotentialSetFunction": "for a potential's C create function",
    "SpamPotentialGetEps": "for a potential's C callbacks",
    "SpamPotentialGetSigma": "for a potential's C callbacks",
}

_DECL = re.compile(r"^\s*PETSC_EXTERN\s+([^;(]*?)\b(Spam\w+)\s*\(([^;]*)\)\s*;", re.M)


def public_functions(header):
    """{name: declaration} of the functions spam.h declares PETSC_EXTERN (one declaration a line)."""
    with open(header) as fh:
        text = re.sub(r"/\*.*?\*/", " ", fh.read(), flags=re.S)
    out = {}
    for m in _DECL.finditer(text):
        ret, name, args = (" ".join(g.split()) for g in m.groups())
        out[name] = f"{ret} {name}({args});"
    return out


def spam_cdef(header):
    """The declarations of spam.h that cffi sees: every public function not in NOT_EXPOSED."""
    funcs = public_functions(header)
    stale = sorted(set(NOT_EXPOSED) - set(funcs))
    if stale:
        raise RuntimeError(f"spam build: NOT_EXPOSED names functions spam.h does not declare: {stale}")
    return "\n".join(decl for name, decl in funcs.items() if name not in NOT_EXPOSED) + "\n"


def _run(cmd):
    try:
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as exc:
        raise RuntimeError(f"spam build: `{' '.join(cmd)}` failed: {exc}") from exc
    return shlex.split(out)


def _flags():
    """Split compiler and linker flags into the keyword arguments of set_source."""
    kw = {"include_dirs": [], "library_dirs": [], "libraries": [], "define_macros": [],
          "extra_compile_args": [], "extra_link_args": []}
    words = _run(["pkg-config", "--cflags", "--libs", "PETSc", "hdf5-openmpi"])
    # pkg-config's PETSc entry has no MPI flags (notes section 7): take them from the wrapper
    if shutil.which("mpicc"):
        words += _run(["mpicc", "--showme:compile"]) + _run(["mpicc", "--showme:link"])
    for w in words:
        if w.startswith("-I"):
            kw["include_dirs"].append(w[2:])
        elif w.startswith("-L"):
            kw["library_dirs"].append(w[2:])
        elif w.startswith("-l"):
            kw["libraries"].append(w[2:])
        elif w.startswith("-D"):
            name, _, value = w[2:].partition("=")
            kw["define_macros"].append((name, value or None))
        elif w.startswith("-Wl,") or w == "-pthread":
            kw["extra_link_args"].append(w)
        else:
            kw["extra_compile_args"].append(w)
    for key in kw:  # keep the first of duplicates, in order
        seen = []
        for v in kw[key]:
            if v not in seen:
                seen.append(v)
        kw[key] = seen
    return kw


def _spam_dirs():
    inc = os.environ.get("SPAM_INCLUDE_DIR") or os.path.normpath(os.path.join(HERE, "..", "..", "..", "libspam", "include"))
    lib = os.environ.get("SPAM_LIBRARY_DIR")
    if not os.path.isfile(os.path.join(inc, "spam.h")):
        raise RuntimeError(f"spam build: no spam.h in {inc}: set SPAM_INCLUDE_DIR to libspam/include")
    if not lib or not any(f.startswith("libspam.so") for f in os.listdir(lib)):
        raise RuntimeError("spam build: set SPAM_LIBRARY_DIR to the directory holding libspam.so "
                           f"(a CMake build directory), got {lib!r}")
    return os.path.abspath(inc), os.path.abspath(lib)


def make_builder():
    inc, lib = _spam_dirs()
    kw = _flags()
    kw["include_dirs"] = [HERE, inc] + kw["include_dirs"]
    kw["library_dirs"] = [lib] + kw["library_dirs"]
    kw["libraries"] = ["spam"] + kw["libraries"] + ["m"]
    # the extension finds libspam by its absolute directory: no LD_LIBRARY_PATH needed
    kw["extra_link_args"] += [f"-Wl,-rpath,{lib}"]
    # a declaration that drifted from the library must stop the build, not warn
    kw["extra_compile_args"] += ["-std=c99", "-Wall", "-Werror=implicit-function-declaration",
                                 "-Werror=incompatible-pointer-types", "-Werror=int-conversion",
                                 "-Werror=return-type"]
    ffi = cffi.FFI()
    with open(os.path.join(HERE, "_shim.h")) as fh:
        ffi.cdef(fh.read())
    ffi.cdef(spam_cdef(os.path.join(inc, "spam.h")))
    ffi.cdef('extern "Python" int spam_py_write(const char *, int);')  # PETSc's stdout, into sys.stdout
    # one translation unit: the shim (which includes spam.h) is compiled with cffi's wrappers
    # depends: the generated source only #includes _shim.c, so its changes must be named for rebuilds
    ffi.set_source("spam._spam_cffi", 'static int spam_py_write(const char *, int);\n#include "_shim.c"\n',
                   depends=[os.path.join(HERE, "_shim.c"), os.path.join(HERE, "_shim.h"), os.path.join(inc, "spam.h")], **kw)
    return ffi


# cffi_modules (setup.py) executes this file and takes `ffibuilder`, calling it when it is a function: importing
# this file (tests, main()) builds nothing
ffibuilder = make_builder


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--outdir", required=True, help="directory that receives spam/_spam_cffi*.so")
    ap.add_argument("--verbose", action="store_true")
    args = ap.parse_args(argv)
    ffi = make_builder()
    outdir = os.path.abspath(args.outdir)
    tmp = os.path.join(outdir, "_cffi_build")
    os.makedirs(tmp, exist_ok=True)
    so = ffi.compile(tmpdir=tmp, verbose=args.verbose)
    dest = os.path.join(outdir, "spam")
    os.makedirs(dest, exist_ok=True)
    target = os.path.join(dest, os.path.basename(so))
    # replace, not overwrite in place: a running interpreter may have the old one mapped
    shutil.copy2(so, target + ".tmp")
    os.replace(target + ".tmp", target)
    print(f"spam build: {target}")


if __name__ == "__main__":
    main(sys.argv[1:])
