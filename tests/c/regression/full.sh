#!/usr/bin/env bash
# Full runs of every scene file, their summaries into DIR (default tests/c/regression/full): run on the commit
# to keep, then on the new one into another DIR, and compare with compare_full.py OLD NEW.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
out=${1:-$top/tests/c/regression/full}
cd "$top"
mkdir -p "$out"
for f in share/scenes/*.opts; do
  name=$(basename "$f" .opts)
  build/spam -options_file "$f" -spam_summary "$out/$name.json" > "$out/$name.log" 2>&1 || echo "$name failed"
done
