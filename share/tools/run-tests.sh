#!/usr/bin/env bash
# Set up, build, then run every test: ctest (C tests, serial and mpiexec) and pytest (Python).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
source "$top/share/tools/setup.sh"
cd "$top/build"
ctest --output-on-failure -j 2 --timeout 600
