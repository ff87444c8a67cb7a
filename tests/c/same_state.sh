#!/usr/bin/env bash
# Two runs of test_regression that must agree bit for bit: same_state.sh EXE FILE STEPS -- ARGS_A -- ARGS_B
# (run A writes its state after STEPS steps to FILE, run B compares with it at -rtol 0).
set -euo pipefail
exe=$1 file=$2 steps=$3
shift 3
[ "$1" = "--" ] && shift
a=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do a+=("$1"); shift; done
shift
"$exe" "${a[@]}" -steps "$steps" -write "$file"
"$exe" "$@" -steps "$steps" -rtol 0 -compare "$file"
