#!/usr/bin/env bash
# Record the 100-step states of tests/c/regression/cases.txt with BUILD/test_regression (default: build/tests/c),
# from the project root: bash tests/c/regression/record.sh [BUILD_TESTS_DIR]. Run it on the commit whose
# behaviour the others must keep, and commit the .state files.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
exe=${1:-$top/build/tests/c}/test_regression
cd "$top"
grep -v '^#' tests/c/regression/cases.txt | while read -r name ranks opts; do
  [ -n "$name" ] || continue
  # shellcheck disable=SC2086
  "$exe" $opts -steps 100 -write "tests/c/regression/$name.state"
done
