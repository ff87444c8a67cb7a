#!/usr/bin/env bash
# Full runs of every scene file, their summaries (figures, no series) into DIR (default tests/c/regression/full): run on the commit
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
# keep what the comparison and share/tools/scene_table.py read: the figures and the run's description, not the
# series (a Lyapunov run's running exponents alone are megabytes)
/usr/bin/python3 - "$out" <<'PY'
import glob, json, sys
keep = ("spam_version", "scene", "name", "particles", "ranks", "headline", "figures", "reference", "reference_at_other_parameters", "reference_parameters", "theory", "theory_source", "cost", "options")
for p in glob.glob(sys.argv[1] + "/*.json"):
    d = json.load(open(p))
    json.dump({k: d[k] for k in keep if k in d}, open(p, "w"), indent=1)
PY
