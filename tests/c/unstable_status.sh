#!/usr/bin/env bash
# A run the library stops as unstable exits with status 3, its summary written and saying why:
#   unstable_status.sh SUMMARY PATTERN -- COMMAND...
set -u
summary=$1 pattern=$2
shift 3
rm -f "$summary"
out=$("$@" -spam_summary "$summary" 2>&1)
rc=$?
fail=0
[ $rc -eq 3 ] || { echo "exit status $rc, expected 3"; fail=1; }
grep -qE -- "$pattern" <<<"$out" || { echo "the output does not match: $pattern"; fail=1; }
[ -s "$summary" ] && grep -q '"unstable": 1' "$summary" || { echo "no summary $summary saying unstable"; fail=1; }
[ -e "$summary.part" ] && { echo "left behind: $summary.part"; fail=1; }
if [ $fail -ne 0 ]; then printf '%s\n' "--- output ---" "$out"; exit 1; fi
echo "ok: exit 3, summary written"
