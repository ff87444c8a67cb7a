"""Set-up cost against the particle count (the lattice scene, no steps): wall time, peak memory and the set-up
events of -log_view (SpamMigrate, SpamHaloBuild, SpamNbrBuild, DMSwarmAddPnts, SpamObserve) for lattices of n x n
particles; the ratio of the largest to the smallest says whether it grows as the count does. --before OTHER_SPAM
measures another build in the same session. Not a test: minutes, and gigabytes at 1.6e7 particles.

usage: /usr/bin/python3 bench/setup_cost.py [--driver build/spam] [--before OTHER] [--sizes 1000,4000]"""
import argparse
import re
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EVENTS = ("SpamMigrate", "SpamHaloBuild", "SpamNbrBuild", "DMSwarmAddPnts", "SpamObserve")


def measure(drv, n, tmp):
    log = Path(tmp) / "lv.txt"
    cmd = ["/usr/bin/time", "-f", "TIME %e %M", drv, "-options_file", str(ROOT / "share" / "scenes" / "periodic36.opts"),
           "-spam_lattice_n", f"{n},{n}", "-ts_max_steps", "0", "-log_view", f":{log}"]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall, kb = re.search(r"TIME ([0-9.]+) ([0-9]+)", r.stderr).groups()
    ev = {}
    for line in log.read_text().splitlines():
        f = line.split()
        if f and f[0] in EVENTS:
            ev[f[0]] = float(f[3])
    return float(wall), int(kb) / 1e6, ev


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--driver", default=str(ROOT / "build" / "spam"))
    ap.add_argument("--before", default="")
    ap.add_argument("--sizes", default="1000,4000")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        for name, drv in [("after", args.driver)] + ([("before", args.before)] if args.before else []):
            rows = [(n, *measure(drv, n, tmp)) for n in sizes]
            for n, wall, gb, ev in rows:
                print(f"{name:6s} N = {n * n:.2e}: {wall:7.2f} s wall, {gb:5.2f} GB peak; " + ", ".join(f"{k} {v:.2f}" for k, v in ev.items()))
            (n0, w0, _, e0), (n1, w1, _, e1) = rows[0], rows[-1]
            print(f"{name:6s} {n1 * n1 / (n0 * n0):.0f} x the particles: {w1 / w0:.1f} x the wall time; " + ", ".join(f"{k} {e1[k] / e0[k]:.1f} x" for k in e0 if e0[k] > 0))


if __name__ == "__main__":
    main()
