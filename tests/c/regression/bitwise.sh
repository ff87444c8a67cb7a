#!/usr/bin/env bash
# Bit for bit across a refactoring: bash tests/c/regression/bitwise.sh write DIR on the commit to keep, then
# bash tests/c/regression/bitwise.sh compare DIR on the new one. Every case of cases.txt and bitwise.txt on each
# of its rank counts: the 100-step state with test_regression (-rtol 0 when comparing); every run of
# bitwise_figures.txt: its summary's figures, equal as numbers (wall times left out), and its checkpoint file's
# datasets by h5diff where it writes one.
set -uo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
mode=${1:?write or compare}
dir=$(mkdir -p "${2:?DIR}" && cd "$2" && pwd)
build=${BUILD:-$top/build}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cd "$top"
fail=0
cat tests/c/regression/cases.txt tests/c/regression/bitwise.txt | grep -v '^#' | while read -r name ranks opts; do
  [ -n "$name" ] || continue
  for n in ${ranks//,/ }; do
    f="$dir/$name.n$n.state"
    # shellcheck disable=SC2086
    if [ "$mode" = write ]; then
      mpiexec -n "$n" < /dev/null "$build/tests/c/test_regression" $opts -steps 100 -write "$f" > /dev/null || echo "FAIL write $name n$n"
    else
      mpiexec -n "$n" < /dev/null "$build/tests/c/test_regression" $opts -steps 100 -rtol 0 -compare "$f" > "$dir/$name.n$n.cmp" 2>&1 && echo "same $name n$n" || echo "DIFFER $name n$n ($(tail -1 "$dir/$name.n$n.cmp"))"
    fi
  done
done
grep -v '^#' tests/c/regression/bitwise_figures.txt | while read -r name ranks opts; do
  [ -n "$name" ] || continue
  for n in ${ranks//,/ }; do
    tag=$([ "$mode" = write ] && echo ref || echo new)
    o=${opts//CKPT/$dir/$name.n$n.h5} # one path in both modes: the options are in the file
    # shellcheck disable=SC2086
    mpiexec -n "$n" < /dev/null "$build/spam" $o -spam_summary "$dir/$name.n$n.json" > "$dir/$name.n$n.$tag.log" 2>&1 || echo "FAIL run $name n$n"
    mv "$dir/$name.n$n.json" "$dir/$name.n$n.$tag.json" # one path in both modes: the options record it
    [ -f "$dir/$name.n$n.h5" ] && mv "$dir/$name.n$n.h5" "$dir/$name.n$n.$tag.h5"
    if [ "$mode" = compare ]; then
      /usr/bin/python3 - "$dir/$name.n$n.ref.json" "$dir/$name.n$n.new.json" "$name n$n" <<'PY'
import json, sys
a, b = (json.load(open(p))["figures"] for p in sys.argv[1:3])
skip = lambda k: "seconds" in k or "wall" in k and "time" in k
diff = [k for k in a if not skip(k) and a[k] != b.get(k)]
extra = [k for k in b if k not in a]
print(("same" if not diff and not extra else "DIFFER"), sys.argv[3], f"({len(a)} figures)",
      "; ".join(f"{k}: {a[k]!r} -> {b.get(k)!r}" for k in diff[:6]), ("new: " + ",".join(extra)) if extra else "")
PY
      if [ -f "$dir/$name.n$n.ref.h5" ]; then
        h5diff "$dir/$name.n$n.ref.h5" "$dir/$name.n$n.new.h5" > /dev/null 2>&1 && echo "same checkpoint $name n$n" || echo "DIFFER checkpoint $name n$n"
      fi
    fi
  done
done
