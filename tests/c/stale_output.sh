#!/usr/bin/env bash
# Output files across runs: (1) a run killed mid-way leaves no earlier run's summary or particle output under
# the names it was given (they are removed once its set-up passed), (2) a finished run writes them.
#   stale_output.sh SPAM SCENES
set -u
spam=$1 scenes=$2
dir=$(mktemp -d "${TMPDIR:-/tmp}/spam-stale-XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail=0
old() { for f in s.json o.h5 o.xmf; do echo "an earlier run" > "$dir/$f"; done; }

old
"$spam" -options_file "$scenes/couette.opts" -spam_summary "$dir/s.json" -spam_output "$dir/o.h5" > /dev/null 2>&1 &
pid=$!
# killed once it is stepping: its output is open (o.h5.part), set-up is over
for _ in $(seq 600); do [ -e "$dir/o.h5.part" ] && break; sleep 0.1; done
sleep 0.5
kill -KILL $pid 2> /dev/null
wait $pid 2> /dev/null
for f in s.json o.h5 o.xmf; do [ -e "$dir/$f" ] && { echo "killed run: $f of an earlier run is still there"; fail=1; }; done
rm -f "$dir"/*

old
"$spam" -options_file "$scenes/periodic36.opts" -ts_max_steps 5 -spam_summary "$dir/s.json" -spam_output "$dir/o.h5" > /dev/null 2>&1 || { echo "a good run failed"; fail=1; }
grep -q '"spam_version"' "$dir/s.json" && [ "$(head -c 4 "$dir/o.h5" | od -An -c | tr -d ' ')" != "an e" ] || { echo "a good run did not replace the earlier files"; fail=1; }
[ $fail -eq 0 ] && echo "ok: no earlier output after a kill, a good run replaces it"
exit $fail
