#!/usr/bin/env bash
# Build spam with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan and run there: the C tests (ctest
# without the Python ones), the bad-input corpus, the Python tests and a short fuzz (not part of the normal suite:
# slow, and MPI's and Python's own leaks are not ours, so leak detection is off).
#   share/tools/run-sanitized.sh [ctest -R regex]      STAGES="ctest corpus pytest fuzz" (default) chooses the stages
# Python: the interpreter is not instrumented, so the ASan runtime must be loaded first: LD_PRELOAD of gcc's
# libasan.so (libubsan comes in as libspam's dependency). The processes pytest starts (build-asan/spam, mpiexec)
# inherit it; halt_on_error stops at the first report. Reports are counted from every stage's log. The OVITO viewer
# test is left out there: OVITO's C++ exceptions stop ASan's __cxa_throw interceptor ("CHECK failed:
# asan_interceptors.cpp:320") when the runtime is preloaded, in OVITO's frames, not spam's. The viewers' venv is
# build/viewer-venv when there is one (1.7 GB: not downloaded twice).
set -uo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$top"
stages=${STAGES:-ctest corpus pytest fuzz}
mkdir -p build-asan
cmake -S . -B build-asan -DSPAM_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug -DPython3_EXECUTABLE=/usr/bin/python3 > build-asan/cmake.log 2>&1 || { cat build-asan/cmake.log; exit 1; }
cmake --build build-asan -j2 > build-asan/build.log 2>&1 || { tail -30 build-asan/build.log; exit 1; }
# leaks: Open MPI's and PETSc's initialization hold memory to the end on purpose; report errors, not those
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=0:halt_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rc=0 logs=()
for stage in $stages; do
  log=build-asan/$stage.log
  logs+=("$log")
  case $stage in
  ctest)
    (cd build-asan && ctest -j2 --timeout 900 -E 'pytest|python' ${1:+-R "$1"} --output-on-failure) > "$log" 2>&1 || rc=1
    tail -3 "$log" ;;
  corpus)
    tests/c/bad_input.sh build-asan/spam tests/c/bad_input.txt 300 > "$log" 2>&1 || rc=1
    tail -1 "$log" ;;
  pytest)
    venv=$top/build-asan/viewer-venv
    [ -d "$top/build/viewer-venv" ] && venv=$top/build/viewer-venv
    env LD_PRELOAD="$(gcc -print-file-name=libasan.so)" PYTHONPATH="$top/build-asan/python" SPAM_SOURCE_DIR="$top" \
      SPAM_MPIEXEC="$(command -v mpiexec)" PYTHONDONTWRITEBYTECODE=1 SPAM_VIEWER_VENV="$venv" \
      timeout 3600 /usr/bin/python3 -m pytest -q -p no:cacheprovider -k "not test_ovito" tests/python > "$log" 2>&1 || rc=1
    tail -1 "$log" ;;
  fuzz)
    /usr/bin/python3 share/tools/fuzz.py --spam build-asan/spam --cases 60 --seed 15 --timeout 300 --jobs 2 --quiet > "$log" 2>&1 || rc=1
    grep "cases (seed" "$log" ;;
  esac
done
echo "sanitizer reports (AddressSanitizer errors, UBSan runtime errors), by message:"
grep -h "ERROR: AddressSanitizer\|runtime error:" "${logs[@]}" | sed 's/==[0-9]*==//' | sort | uniq -c | head -20
echo "$(cat "${logs[@]}" | grep -c "ERROR: AddressSanitizer\|runtime error:") reports in all"
exit $rc
