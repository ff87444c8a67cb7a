#!/usr/bin/env python3
"""A run on 1 and on N ranks must give the same figures to rounding:
    same_figures_ranks.py SPAM MPIEXEC N RTOL WORKDIR NAME FIGURE,FIGURE,... -- OPTIONS...
Each named figure must be present in both summaries and agree to RTOL (relative)."""
import json
import os
import subprocess
import sys

spam, mpiexec, n, rtol, work, name, figs = sys.argv[1:8]
assert sys.argv[8] == "--"
opts = sys.argv[9:]
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
got = {}
for ranks in (1, int(n)):
    path = os.path.join(work, f"{name}_n{ranks}.json")
    subprocess.run([mpiexec, "--oversubscribe", "-n", str(ranks), spam, *opts, "-spam_summary", path], check=True, env=env, stdout=subprocess.DEVNULL)
    got[ranks] = json.load(open(path))["figures"]
bad = []
for f in figs.split(","):
    a, b = got[1].get(f), got[int(n)].get(f)
    if a is None or b is None:
        bad.append(f"{f}: missing ({a}, {b})")
    elif abs(a - b) > float(rtol) * max(abs(a), abs(b), 1e-300):
        bad.append(f"{f}: {a!r} on 1 rank, {b!r} on {n}")
    else:
        print(f"{f}: {a!r} on 1 rank, {b!r} on {n}")
if bad:
    sys.exit("figures differ between rank counts:\n  " + "\n  ".join(bad))
print("OK")
