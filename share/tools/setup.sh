#!/usr/bin/env bash
# Install what spam needs on Debian 12 (when missing) and build it in ./build. Idempotent; quiet when done.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$top"

pkgs=(build-essential cmake pkg-config petsc-dev libhdf5-openmpi-dev openmpi-bin
      python3 python3-dev python3-venv python3-pip python3-setuptools python3-wheel
      python3-petsc4py python3-cffi python3-numpy python3-pytest python3-h5py-mpi python3-matplotlib python3-tqdm
      hdf5-tools clang-format)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" > /tmp/spam-apt.log 2>&1 || { cat /tmp/spam-apt.log; exit 1; }
fi

# Self-check: the tools and the Python modules that the build, the tests, the drivers and a pip installation
# into a venv (bindings/python/README.md) use. Name what is missing rather than fail later inside a test.
absent=()
for tool in cc cmake pkg-config mpicc mpiexec h5dump clang-format; do command -v "$tool" > /dev/null || absent+=("$tool"); done
pkg-config --exists PETSc hdf5-openmpi 2> /dev/null || absent+=("pkg-config:PETSc,hdf5-openmpi")
mods=$(/usr/bin/python3 -W ignore - <<'PY'
import importlib
for name in ("setuptools", "wheel", "pip", "venv", "ensurepip", "cffi", "numpy", "petsc4py", "h5py", "matplotlib", "pytest", "tqdm"):
    try:
        importlib.import_module(name)
    except Exception as err:
        print(f"python3:{name}({type(err).__name__})", end=" ")
PY
) || mods="python3(/usr/bin/python3 does not run)"
[ -z "$mods" ] || absent+=($mods)
if [ ${#absent[@]} -gt 0 ]; then
  echo "setup: still missing after installation: ${absent[*]}" >&2
  exit 1
fi

# Open MPI refuses root unless told; oversubscription lets 4-rank tests run on 2 cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
  rm -f build-configure.log
fi
cmake --build build -j "$jobs" > build/build.log 2>&1 || { cat build/build.log; exit 1; }
if grep -q "warning:" build/build.log; then grep "warning:" build/build.log; fi
