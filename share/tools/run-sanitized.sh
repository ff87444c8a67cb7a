#!/usr/bin/env bash
# Build spam with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan and run the C tests and the
# bad-input corpus there (not part of the normal suite: slow, and MPI's and Python's own leaks are not ours).
#   share/tools/run-sanitized.sh [ctest -R regex]
set -uo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$top"
mkdir -p build-asan
cmake -S . -B build-asan -DSPAM_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug -DPython3_EXECUTABLE=/usr/bin/python3 > build-asan/cmake.log 2>&1 || { cat build-asan/cmake.log; exit 1; }
cmake --build build-asan -j2 > build-asan/build.log 2>&1 || { tail -30 build-asan/build.log; exit 1; }
# leaks: Open MPI's and PETSc's initialization hold memory to the end on purpose; report errors, not those
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=0:halt_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
rc=0
(cd build-asan && ctest -j2 --timeout 900 -E 'pytest|python' ${1:+-R "$1"} --output-on-failure) > build-asan/ctest.log 2>&1 || rc=1
tail -5 build-asan/ctest.log
tests/c/bad_input.sh build-asan/spam tests/c/bad_input.txt 300 > build-asan/corpus.log 2>&1 || rc=1
tail -1 build-asan/corpus.log
grep -h "ERROR: AddressSanitizer\|runtime error:" build-asan/ctest.log build-asan/corpus.log | sort | uniq -c | head -20
exit $rc
