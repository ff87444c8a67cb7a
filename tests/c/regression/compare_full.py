"""Compare the figures of two sets of full-run summaries (full.sh OLD_DIR, full.sh NEW_DIR):
    /usr/bin/python3 tests/c/regression/compare_full.py OLD_DIR NEW_DIR
prints, per scene, the figures that are bit for bit equal and the relative change of the others."""
import json
import sys
from pathlib import Path

old, new = Path(sys.argv[1]), Path(sys.argv[2])
for a in sorted(old.glob("*.json")):
    b = new / a.name
    if not b.exists():
        print(f"{a.stem}: missing in {new}")
        continue
    fa, fb = json.loads(a.read_text())["figures"], json.loads(b.read_text())["figures"]
    same = [k for k in fa if k in fb and fa[k] == fb[k]]
    moved = {k: (fa[k], fb[k]) for k in fa if k in fb and fa[k] != fb[k] and k != "wall_seconds"}
    lost = [k for k in fa if k not in fb]
    print(f"{a.stem}: {len(same)} of {len(fa)} figures bit for bit" + (f"; missing {lost}" if lost else ""))
    for k, (x, y) in moved.items():
        if isinstance(x, (int, float)) and isinstance(y, (int, float)):
            rel = abs(x - y) / max(abs(x), 1e-300)
            print(f"    {k}: {x!r} -> {y!r} (relative {rel:.2e})")
        else:
            print(f"    {k}: {x!r} -> {y!r}")
