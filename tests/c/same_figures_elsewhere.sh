#!/usr/bin/env bash
# A scene that includes another must give the same figures run from the project root and, by absolute path,
# from any other directory (includes resolve relative to the including file):
#   same_figures_elsewhere.sh SPAM ROOT SCENE.opts [options...]
set -euo pipefail
spam=$1 root=$2 scene=$3
shift 3
elsewhere=$(mktemp -d)
trap 'rm -rf "$elsewhere"' EXIT
(cd "$root" && "$spam" -options_file "$scene" -spam_summary "$elsewhere/root.json" "$@" > /dev/null)
(cd "$elsewhere" && "$spam" -options_file "$scene" -spam_summary "$elsewhere/other.json" "$@" > /dev/null)
/usr/bin/python3 - "$elsewhere/root.json" "$elsewhere/other.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
fa, fb = a["figures"], b["figures"]
timing = ("seconds", "wall")
keys = [k for k in fa if not any(t in k for t in timing)]
assert len(keys) >= 5, f"too few figures to compare: {keys}"
diff = [k for k in keys if fa.get(k) != fb.get(k)]
assert not diff, f"figures differ between the root and elsewhere: {[(k, fa[k], fb.get(k)) for k in diff]}"
oa, ob = ({k: v for k, v in o["options"].items() if k != "spam_summary"} for o in (a, b))
assert oa == ob, (oa, ob)
print(f"ok: {len(keys)} figures equal, from the root and from another directory")
PY
