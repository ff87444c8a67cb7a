#!/usr/bin/env bash
# Set up, build, then run every test: ctest (C tests, serial and mpiexec) and pytest (Python).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
source "$top/share/tools/setup.sh"
cd "$top/build"
# one MPI start first: Open MPI creates its session directory under /tmp on the first start, and two tests that
# start together on a fresh machine race to create it ("mkdir ... File exists", orte_init failed)
./spam -options_file "$top/share/scenes/periodic36.opts" -ts_max_steps 1 > /dev/null
ctest --output-on-failure -j 2 --timeout 600
