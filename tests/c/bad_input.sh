#!/usr/bin/env bash
# The bad-input corpus: every line of TABLE is "ARGS | PATTERN". Each case runs SPAM with its own -spam_summary and
# -spam_output in an empty directory (the case's ARGS come after them and may override them) and must: exit
# non-zero, not by a signal (a crash) nor a timeout (a hang), print PATTERN (fixed text), and leave that directory
# empty (no output, no .part). ARGS may use $P36, $COUETTE, $TUBE, $SCENES, $OPTS (tests/c/options), $FIX (fixture
# files made here) and $OUT (the case's directory).
#   bad_input.sh SPAM TABLE [SECONDS]
set -u
spam=$1 table=$2 limit=${3:-60}
root=$(cd "$(dirname "$0")/../.." && pwd)
SCENES=$root/share/scenes OPTS=$root/tests/c/options
P36="-options_file $SCENES/periodic36.opts" COUETTE="-options_file $SCENES/couette.opts" TUBE="-options_file $SCENES/shocktube.opts"
work=$(mktemp -d "${TMPDIR:-/tmp}/spam-bad-XXXXXX")
trap 'rm -rf "$work"' EXIT
FIX=$work/fix
mkdir -p "$FIX/adir"
printf -- '-spam_h 1.5\n\001\000\002\003 binary\n' > "$FIX/binary.opts"
printf -- '-spam_h 1.5\n-spam_mass 1\n-spam_h 2\n' > "$FIX/twice.opts"
printf -- '-options_file twice_inc.opts\n' > "$FIX/rec.opts"
printf -- '-options_file rec.opts\n' > "$FIX/twice_inc.opts"
printf -- '-spam_hh 1.5\n' > "$FIX/misspelled.opts"
: > "$FIX/empty.opts"
n=0 failed=0
while IFS= read -r line || [ -n "$line" ]; do
  case "$line" in '#'* | '') continue ;; esac
  args=${line%%|*} pattern=${line#*|}
  pattern=${pattern# } pattern=${pattern% }
  n=$((n + 1))
  OUT=$work/case$n
  mkdir -p "$OUT"
  eval "set -- $args"
  out=$(cd "$root" && timeout -s KILL "$limit" "$spam" -spam_summary "$OUT/s.json" -spam_output "$OUT/o.h5" "$@" 2>&1)
  rc=$?
  why=""
  if [ $rc -eq 0 ]; then why="exit status 0"
  elif [ $rc -ge 124 ]; then why="exit status $rc: a crash, a signal or a hang (limit ${limit}s)"
  elif ! grep -qF -- "$pattern" <<<"$out"; then why="the message does not mention: $pattern"
  elif [ -n "$(ls -A "$OUT")" ]; then why="left behind: $(ls -A "$OUT" | tr '\n' ' ')"
  fi
  if [ -n "$why" ]; then
    failed=$((failed + 1))
    echo "FAIL $n: $args"
    echo "     $why"
    printf '%s\n' "$out" | tail -3 | sed 's/^/     | /'
  else
    echo "ok   $n: [$rc] $(printf '%s' "$out" | grep -F -- "$pattern" | head -1 | cut -c1-150)"
  fi
done < "$table"
echo "$((n - failed)) of $n bad-input cases ok"
[ $failed -eq 0 ] && [ $n -gt 0 ]
