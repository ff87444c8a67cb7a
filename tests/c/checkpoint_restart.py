"""Checkpoint and restart (run by ctest as checkpoint_*): a run of N steps against a run of N/2 steps that writes
a checkpoint, restarted from it for the remaining N/2. The final states (every slot of every particle's record,
by id, as the checkpoints at step N hold them) must agree bit for bit (--tol 0) or to a relative tolerance.
With --kill the second run is a run of N steps that checkpoints every --every steps and is killed (SIGKILL) at a
random moment after its first checkpoint exists; the restart from whatever checkpoint is left must reach the
uninterrupted run's final state.

usage: checkpoint_restart.py --driver SPAM [--mpiexec MPIEXEC] [--ranks A] [--restart-ranks B] [--steps N]
                             [--tol TOL] [--kill --every K] [--workdir DIR] -- scene options..."""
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


def command(args, ranks, opts, direct=False):
    cmd = [args.driver] + opts
    if args.mpiexec and not direct:
        cmd = args.mpiexec.split() + ["-n", str(ranks)] + cmd
    return cmd


def run(args, ranks, opts, log):
    with open(log, "w") as fp:
        r = subprocess.run(command(args, ranks, opts), stdout=fp, stderr=subprocess.STDOUT)
    if r.returncode:
        sys.exit(f"FAILED: {' '.join(command(args, ranks, opts))} exited {r.returncode}; see {log}:\n" + open(log).read()[-3000:])


def flatten(d, prefix=""):
    out = {}
    if isinstance(d, dict):
        for k, v in d.items():
            out.update(flatten(v, f"{prefix}/{k}"))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            out.update(flatten(v, f"{prefix}[{i}]"))
    else:
        out[prefix] = d
    return out


def ranks_of(marker):
    """The processes whose command line names marker (the ranks of one run), this one excepted."""
    pids = []
    for d in os.listdir("/proc"):
        if not d.isdigit() or int(d) == os.getpid():
            continue
        try:
            with open(f"/proc/{d}/cmdline", "rb") as fp:
                if marker.encode() in fp.read():
                    pids.append(int(d))
        except OSError:
            pass
    return pids


def load(path):
    with h5py.File(path, "r") as h:
        ids = h["id"][:]
        order = np.argsort(ids)
        return ids[order], h["state"][:][order], int(h.attrs["step"]), float(h.attrs["time"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--driver", required=True)
    ap.add_argument("--mpiexec", default="")
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--restart-ranks", type=int, default=0)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--tol", type=float, default=0.0)
    ap.add_argument("--kill", action="store_true")
    ap.add_argument("--every", type=int, default=10)
    ap.add_argument("--kill-within", type=float, default=1.0, help="seconds after the first checkpoint within which the kill comes")
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--name", default="ckpt")
    ap.add_argument("--figures", action="store_true", help="the summaries' figures and series must agree too (the monitors' records in the checkpoint)")
    ap.add_argument("opts", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    opts = [o for o in args.opts if o != "--"]
    B = args.restart_ranks or args.ranks
    N = args.steps
    w = os.path.join(args.workdir, args.name)
    for suffix in ("ref.h5", "half.h5", "rest.h5", "half.h5.part"):
        if os.path.exists(f"{w}_{suffix}"):
            os.remove(f"{w}_{suffix}")

    run(args, args.ranks, opts + ["-ts_max_steps", str(N), "-spam_checkpoint", f"{w}_ref.h5", "-spam_checkpoint_every", str(N), "-spam_summary", f"{w}_ref.json"], f"{w}_ref.log")
    if not args.kill:
        run(args, args.ranks, opts + ["-ts_max_steps", str(N // 2), "-spam_checkpoint", f"{w}_half.h5", "-spam_checkpoint_every", str(N // 2)], f"{w}_half.log")
    else:
        # the same run, checkpointing every K steps, killed at a random moment once a checkpoint exists
        # one rank runs without mpiexec; mpiexec's ranks sit in process groups of their own, so they are found by
        # the checkpoint's name on their command lines and killed one by one
        cmd = command(args, args.ranks, opts + ["-ts_max_steps", str(N), "-spam_checkpoint", f"{w}_half.h5", "-spam_checkpoint_every", str(args.every)], direct=args.ranks == 1)
        with open(f"{w}_half.log", "w") as fp:
            p = subprocess.Popen(cmd, stdout=fp, stderr=subprocess.STDOUT, start_new_session=True)
            t0 = time.time()
            while not os.path.exists(f"{w}_half.h5") and p.poll() is None and time.time() - t0 < 300:
                time.sleep(0.005)
            time.sleep(random.uniform(0.0, args.kill_within))
            killed = p.poll() is None
            if killed:
                for pid in ranks_of(f"{w}_half.h5"):
                    try:
                        os.kill(pid, signal.SIGKILL)
                    except ProcessLookupError:
                        pass
                os.killpg(p.pid, signal.SIGKILL)  # the whole session: the run (or mpiexec) and Open MPI's daemons
            p.wait()
        if not os.path.exists(f"{w}_half.h5"):
            sys.exit(f"FAILED: no checkpoint {w}_half.h5 was written before the run ended; see {w}_half.log")
        print(f"killed: {killed}, checkpoint at step {load(f'{w}_half.h5')[2]}")
    if load(f"{w}_half.h5")[2] == N:  # the run was not killed before its end: its last checkpoint is the final state
        os.replace(f"{w}_half.h5", f"{w}_rest.h5")
    else:
        run(args, B, opts + ["-ts_max_steps", str(N), "-spam_restart", f"{w}_half.h5", "-spam_checkpoint", f"{w}_rest.h5", "-spam_checkpoint_every", str(N), "-spam_summary", f"{w}_rest.json"], f"{w}_rest.log")

    ida, a, sa, ta = load(f"{w}_ref.h5")
    idb, b, sb, tb = load(f"{w}_rest.h5")
    if sa != N or sb != N or not np.array_equal(ida, idb) or a.shape != b.shape:
        sys.exit(f"FAILED: the checkpoints differ in step ({sa}, {sb}), ids or shape ({a.shape}, {b.shape})")
    if args.tol == 0.0:
        ok = np.array_equal(a, b) and ta == tb
        diff = np.abs(a - b).max() if a.size else 0.0
        print(f"step {sa}, t {ta!r} and {tb!r}: bit for bit: {ok} (max difference {diff:g}, {a.shape[1]} slots x {a.shape[0]} records)")
    else:
        scale = np.maximum(np.abs(a).max(axis=0), 1.0)
        diff = (np.abs(a - b) / scale).max() if a.size else 0.0
        ok = diff <= args.tol and abs(ta - tb) <= args.tol * max(1.0, abs(ta))
        print(f"step {sa}, t {ta!r} and {tb!r}: largest relative difference {diff:g} (tolerance {args.tol:g})")
    if not ok:
        sys.exit("FAILED: the restarted run's final state is not the uninterrupted run's")
    if args.figures and os.path.exists(f"{w}_rest.json"):
        fa, fb = (flatten({k: v for k, v in json.load(open(f"{w}_{s}.json")).items() if k in ("figures", "series", "wall_series", "profiles")}) for s in ("ref", "rest"))
        bad = []
        for k in sorted(set(fa) | set(fb)):
            if k.endswith("_seconds"):  # a figure that is a wall time (lyapunov_jvp_seconds) differs run to run
                continue
            x, y = fa.get(k), fb.get(k)
            if isinstance(x, float) and isinstance(y, float) and args.tol > 0.0:
                if abs(x - y) > args.tol * max(1.0, abs(x)):
                    bad.append(k)
            elif x != y:
                bad.append(k)
        print(f"summary: {len(fa)} figures and series entries, {len(bad)} differ{': ' + ', '.join(bad[:20]) if bad else ''}")
        if bad:
            sys.exit("FAILED: the restarted run's summary is not the uninterrupted run's")
    print("OK")


if __name__ == "__main__":
    main()
