#!/usr/bin/env bash
# Bad input must stop with a PETSc error naming the option, a non-zero exit, and no output left behind:
#   expect_error.sh PATTERN -- COMMAND...
# The command's -spam_summary, -spam_output and -spam_output_xyz files (if any) must not exist afterwards.
set -u
pattern=$1
shift 2
out=$("$@" 2>&1)
rc=$?
fail=0
if [ $rc -eq 0 ]; then echo "exit status 0, expected an error"; fail=1; fi
if ! grep -qF -- "$pattern" <<<"$out"; then echo "the error does not mention: $pattern"; fail=1; fi
# EXPECT_LINES=N: the whole output is N lines (a command-line mistake is one line, not a traceback)
if [ -n "${EXPECT_LINES:-}" ] && [ "$(grep -c '' <<<"$out")" -ne "$EXPECT_LINES" ]; then echo "$(grep -c '' <<<"$out") lines of output, expected $EXPECT_LINES"; fail=1; fi
prev=""
for a in "$@"; do
  if [ "$prev" = "-spam_summary" ] || [ "$prev" = "-spam_output" ] || [ "$prev" = "-spam_output_xyz" ]; then
    for f in "$a" "$a.part" "${a%.h5}.xmf"; do
      if [ -e "$f" ]; then echo "output file left behind: $f"; fail=1; fi
    done
  fi
  prev=$a
done
if [ $fail -ne 0 ]; then printf '%s\n' "--- output ---" "$out"; exit 1; fi
echo "ok: exit $rc, message names '$pattern'"
