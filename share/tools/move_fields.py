#!/usr/bin/env python3
"""Move fields of a struct into a member struct (or rename them) across the tree, driven by the compiler.

    /usr/bin/python3 share/tools/move_fields.py BUILD_DIR STRUCT old=new [old=new ...]

After the struct's definition has been edited (the field gone, its new home declared), each build error
"'struct STRUCT' has no member named 'old'" is fixed where the compiler points: `X->old` becomes `X->new` and
`X.old` becomes `X.new` (new may be a path, e.g. dim=model.dim or stage_c2max=stage.c2max). Builds with -k and
repeats until no such error is left; prints the edits per file. Arithmetic is untouched, so a move proves itself
bit for bit."""
import collections
import re
import subprocess
import sys

build, struct, pairs = sys.argv[1], sys.argv[2], sys.argv[3:]
moves = dict(p.split("=", 1) for p in pairs)
err = re.compile(r"^(.+?):(\d+):(\d+): error: .struct " + re.escape(struct) + r". has no member named .(\w+).", re.M)
total = collections.Counter()
for it in range(20):
    p = subprocess.run(["cmake", "--build", build, "-j2", "--", "-k"], capture_output=True, text=True)
    found = {}
    for m in err.finditer(p.stdout + p.stderr):
        f, line, col, name = m.group(1), int(m.group(2)), int(m.group(3)), m.group(4)
        if name in moves:
            found[(f, line, col)] = name
    if not found:
        break
    byfile = collections.defaultdict(list)
    for (f, line, col), name in found.items():
        byfile[f].append((line, col, name))
    for f, edits in byfile.items():
        lines = open(f).read().split("\n")
        for line, col, name in sorted(edits, reverse=True):  # right to left: earlier columns stay valid
            s = lines[line - 1]
            c = col - 1
            if s[c:c + len(name)] == name and s[max(c - 2, 0):c] == "->":  # the caret at the member's name
                c -= 2
            elif s[c:c + len(name)] == name and s[c - 1:c] == ".":
                c -= 1
            op = "->" if s[c:c + 2] == "->" else "."
            if s[c:c + len(op) + len(name)] != op + name or not re.match(r"\W|$", s[c + len(op) + len(name):]):
                print(f"cannot place {name} at {f}:{line}:{col}: {s.strip()}")
                continue
            lines[line - 1] = s[:c] + op + moves[name] + s[c + len(op) + len(name):]
            total[f] += 1
        open(f, "w").write("\n".join(lines))
    print(f"pass {it}: {len(found)} edits in {len(byfile)} files", flush=True)
for f, n in sorted(total.items()):
    print(f"{n:5d} {f}")
left = [l for l in (p.stdout + p.stderr).splitlines() if "error" in l]
print("\n".join(left[:30]) if left else "build clean")
