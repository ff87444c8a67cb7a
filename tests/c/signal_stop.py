"""A clean stop on SIGINT or SIGTERM (run by ctest as signal_*): a long run is started, signalled once it has
stepped (its first periodic checkpoint exists), and must exit with the documented status (128 + the signal's
number for the driver itself; Open MPI's mpiexec turns SIGINT and SIGTERM into SIGTERM to every rank and exits 1
itself), with its summary whole and saying "stopped": "SIGTERM at step K", its output file and the final checkpoint
whole at step K, and no .part left. A restart from that checkpoint to step K + M must reach, bit for bit, the state
of an uninterrupted run of K + M steps on the same ranks.

usage: signal_stop.py --driver SPAM [--mpiexec MPIEXEC --ranks N] [--signal INT|TERM] [--target run|rank]
                      [--workdir DIR] [--name NAME] -- scene options...
--target rank sends the signal to one rank only (the other ranks must learn of it and stop at the same step)."""
import argparse
import json
import os
import random
import signal
import subprocess
import sys
import time

import h5py
import numpy as np


def load(path):
    with h5py.File(path, "r") as h:
        ids = h["id"][:]
        order = np.argsort(ids)
        return h["state"][:][order], int(h.attrs["step"])


def ranks_of(marker):
    pids = []
    for d in os.listdir("/proc"):
        if d.isdigit() and int(d) != os.getpid():
            try:
                with open(f"/proc/{d}/cmdline", "rb") as fp:
                    argv = fp.read().split(b"\0")
            except OSError:
                continue
            if marker.encode() in argv and not any(b"mpiexec" in a or b"orterun" in a or b"mpirun" in a for a in argv[:1]):
                pids.append(int(d))
    return pids


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--driver", required=True)
    ap.add_argument("--mpiexec", default="")
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--signal", default="TERM", choices=["INT", "TERM"])
    ap.add_argument("--target", default="run", choices=["run", "rank"])
    ap.add_argument("--more", type=int, default=100, help="steps past the stop for the restart comparison")
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--name", default="sig")
    ap.add_argument("opts", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    opts = [o for o in args.opts if o != "--"]
    w = os.path.join(args.workdir, args.name)
    launch = (args.mpiexec.split() + ["-n", str(args.ranks)]) if args.mpiexec else []
    files = [f"{w}_{s}" for s in ("run.h5", "run.json", "out.h5", "out.xmf", "ref.h5", "rest.h5")]
    for f in files + [f + ".part" for f in files]:
        if os.path.exists(f):
            os.remove(f)
    sig = getattr(signal, "SIG" + args.signal)

    # the long run: 10^8 steps, a checkpoint every 500 (its first one says the run has stepped)
    cmd = launch + [args.driver] + opts + ["-ts_max_steps", "100000000", "-spam_checkpoint", f"{w}_run.h5", "-spam_checkpoint_every", "500", "-spam_summary", f"{w}_run.json", "-spam_output", f"{w}_out.h5", "-spam_output_every", "250"]
    with open(f"{w}_run.log", "w") as fp:
        p = subprocess.Popen(cmd, stdout=fp, stderr=subprocess.STDOUT)
        t0 = time.time()
        while not os.path.exists(f"{w}_run.h5") and p.poll() is None and time.time() - t0 < 120:
            time.sleep(0.01)
        time.sleep(random.uniform(0.0, 0.3))
        if p.poll() is not None:
            sys.exit(f"FAILED: the run ended by itself (status {p.returncode}); see {w}_run.log")
        if args.target == "rank":
            pids = ranks_of(f"{w}_run.h5")
            if len(pids) != args.ranks:
                sys.exit(f"FAILED: found {len(pids)} ranks, expected {args.ranks}")
            os.kill(random.choice(pids), sig)
            targets = "one rank"
        else:
            os.kill(p.pid, sig)
            targets = "mpiexec" if launch else "the run"
        try:
            rc = p.wait(timeout=60)
        except subprocess.TimeoutExpired:
            p.kill()
            sys.exit(f"FAILED: no stop within 60 s of SIG{args.signal} to {targets} (a deadlock?); see {w}_run.log")
    log = open(f"{w}_run.log").read()
    # the driver's own status; Open MPI's mpiexec, once signalled itself, ends its job and exits 1
    want = 128 + sig if (not launch or args.target == "rank") else 1
    fail = []
    if rc != want:
        fail.append(f"exit status {rc}, expected {want}")
    try:
        summary = json.load(open(f"{w}_run.json"))
    except (OSError, ValueError) as e:
        sys.exit(f"FAILED: the summary is not whole: {e}\n{log[-2000:]}")
    stopped = summary["figures"].get("stopped", "")
    k = int(summary["figures"]["steps"])
    if stopped != f"SIGTERM at step {k}" and stopped != f"SIG{args.signal} at step {k}":
        fail.append(f"summary says stopped {stopped!r} with steps {k}")
    if "SIGTERM" in stopped and args.signal == "INT" and not launch:
        fail.append("SIGINT to the run itself reported as SIGTERM")
    state, kstep = load(f"{w}_run.h5")
    if kstep != k:
        fail.append(f"the final checkpoint is at step {kstep}, the summary at {k}")
    with h5py.File(f"{w}_out.h5", "r") as h:
        frames = sorted(h.keys())
    if not frames or not os.path.exists(f"{w}_out.xmf"):
        fail.append("no output frames or no XDMF sidecar")
    left = [f for f in os.listdir(args.workdir or ".") if f.startswith(os.path.basename(w)) and f.endswith(".part")]
    if left:
        fail.append(f"left behind: {left}")
    if fail:
        sys.exit("FAILED: " + "; ".join(fail) + "\n" + log[-2000:])
    print(f"SIG{args.signal} to {targets}: exit {rc}, stopped {stopped!r}, checkpoint at step {kstep}, {len(frames)} output groups")

    # the restart continues bit for bit: K + M steps from the checkpoint against K + M uninterrupted
    n = k + args.more
    for extra, log2 in ((["-spam_restart", f"{w}_run.h5", "-spam_checkpoint", f"{w}_rest.h5"], f"{w}_rest.log"), (["-spam_checkpoint", f"{w}_ref.h5"], f"{w}_ref.log")):
        with open(log2, "w") as fp:
            r = subprocess.run(launch + [args.driver] + opts + ["-ts_max_steps", str(n), "-spam_checkpoint_every", str(n)] + extra, stdout=fp, stderr=subprocess.STDOUT)
        if r.returncode:
            sys.exit(f"FAILED: {log2}: exit {r.returncode}\n" + open(log2).read()[-2000:])
    a, sa = load(f"{w}_rest.h5")
    b, sb = load(f"{w}_ref.h5")
    ok = sa == sb == n and a.shape == b.shape and np.array_equal(a, b)
    print(f"restart from step {k} to {n}: bit for bit with the uninterrupted run: {ok}")
    if not ok:
        sys.exit("FAILED: the restart from the signal's checkpoint is not the uninterrupted run")
    print("OK")


if __name__ == "__main__":
    main()
