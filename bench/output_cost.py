"""The cost of one HDF5 output frame (-spam_output): a scene run with a frame every step against the same run
without output, on 1 and 2 ranks; the difference in the driver's own "cost: T s wall" over the frame count is the
frame's cost. --before OTHER_SPAM measures another build of the driver in the same session (before/after).
Not a test: the machine must be quiet for the figures to mean much; repeats take the fastest.

usage: /usr/bin/python3 bench/output_cost.py [--driver build/spam] [--before OTHER] [--scene couette]
                                             [--steps 1000] [--ranks 1,2] [--repeats 3]"""
import argparse
import os
import re
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def wall(cmd, cwd):
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, check=True).stdout
    return float(re.search(r"cost: ([0-9.eE+-]+) s wall", out).group(1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--driver", default=str(ROOT / "build" / "spam"))
    ap.add_argument("--before", default="")
    ap.add_argument("--scene", default="couette")
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
    os.environ.update(env)
    scene = ["-options_file", str(ROOT / "share" / "scenes" / f"{args.scene}.opts"), "-ts_max_steps", str(args.steps)]
    drivers = [("after", args.driver)] + ([("before", args.before)] if args.before else [])
    print(f"{args.scene}, {args.steps} steps, a frame every step ({args.steps + 1} frames); fastest of {args.repeats}")
    print(f"{'driver':8s} {'ranks':>5s} {'no output s':>12s} {'output s':>10s} {'ms/frame':>9s}")
    with tempfile.TemporaryDirectory() as tmp:
        for ranks in [int(r) for r in args.ranks.split(",")]:
            for name, drv in drivers:
                launch = ["mpiexec", "-n", str(ranks)] if ranks > 1 else []
                base = min(wall(launch + [drv] + scene, tmp) for _ in range(args.repeats))
                out = min(wall(launch + [drv] + scene + ["-spam_output", "o.h5", "-spam_output_every", "1"], tmp) for _ in range(args.repeats))
                print(f"{name:8s} {ranks:5d} {base:12.3f} {out:10.3f} {1e3 * (out - base) / (args.steps + 1):9.3f}")


if __name__ == "__main__":
    main()
