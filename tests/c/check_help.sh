#!/usr/bin/env bash
# spam -help: exit 0 within seconds, spam's options (-spam_h) before any of PETSc's -ts_ ones, no run (no summary):
#   check_help.sh SPAM SUMMARY [options...]
set -u
spam=$1 summary=$2
shift 2
rm -f "$summary"
start=$(date +%s)
out=$("$spam" -spam_summary "$summary" "$@" -help 2>&1)
rc=$?
took=$(( $(date +%s) - start ))
fail=0
[ $rc -eq 0 ] || { echo "exit status $rc, expected 0"; fail=1; }
[ $took -le 20 ] || { echo "took $took s: -help must not run the simulation"; fail=1; }
[ ! -e "$summary" ] || { echo "a summary was written: -help must not run"; fail=1; rm -f "$summary"; }
h=$(grep -n -m1 -- '^  -spam_h ' <<<"$out" | cut -d: -f1)
ts=$(grep -n -m1 -- '^  -ts_' <<<"$out" | cut -d: -f1)
[ -n "$h" ] || { echo "-spam_h is not listed"; fail=1; }
[ -n "$ts" ] || { echo "no -ts_ option is listed"; fail=1; }
if [ -n "$h" ] && [ -n "$ts" ] && [ "$h" -gt "$ts" ]; then echo "-spam_h (line $h) comes after -ts_ (line $ts)"; fail=1; fi
grep -q -- '-spam_ref_<figure>' <<<"$out" || { echo "-spam_ref_<figure> is not listed"; fail=1; }
grep -q -- '-spam_unused' <<<"$out" || { echo "-spam_unused is not listed"; fail=1; }
if grep -q -- '^steps ' <<<"$out"; then echo "figures were printed: the run ran"; fail=1; fi
if [ $fail -ne 0 ]; then printf '%s\n' "--- output (head) ---" "$(head -40 <<<"$out")"; exit 1; fi
echo "ok: exit 0 in $took s, -spam_h on line $h before -ts_ on line $ts, no summary"
