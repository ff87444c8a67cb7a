"""The post-mortem of a run stopped as unstable (run by ctest as postmortem_*): exit status 3, the summary names the
step, the particle (its id) and the quantity with its value, and the state at that step is in FILE.unstable.h5
beside -spam_checkpoint FILE.h5, whose last good checkpoint (written every --every steps) stays as it was. The
figures are checked against the post-mortem checkpoint itself: the named particle's quantity there is the value
the summary gives (a coordinate, a NaN slot; for the EOS, e is the stage's value the EOS met, negative), or for energy growth and a jump past the skin it is the fastest
particle and the value its speed.

usage: unstable_postmortem.py --driver SPAM --reason R --quantity Q [--every K] [--workdir DIR] [--name N] -- opts..."""
import argparse
import json
import math
import os
import subprocess
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--driver", required=True)
    ap.add_argument("--mpiexec", default="")
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--reason", type=int, required=True)
    ap.add_argument("--quantity", required=True)
    ap.add_argument("--every", type=int, default=0)
    ap.add_argument("--workdir", default=".")
    ap.add_argument("--name", default="pm")
    ap.add_argument("opts", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    opts = [o for o in args.opts if o != "--"]
    w = os.path.join(args.workdir, args.name)
    for f in (f"{w}.h5", f"{w}.unstable.h5", f"{w}.json"):
        if os.path.exists(f):
            os.remove(f)
    launch = (args.mpiexec.split() + ["-n", str(args.ranks)]) if args.mpiexec else []
    cmd = launch + [args.driver] + opts + ["-spam_checkpoint", f"{w}.h5", "-spam_summary", f"{w}.json"]
    if args.every:
        cmd += ["-spam_checkpoint_every", str(args.every)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    out = r.stdout + r.stderr
    fail = []
    if r.returncode != 3:
        fail.append(f"exit status {r.returncode}, expected 3")
    fig = json.load(open(f"{w}.json"))["figures"]
    step, reason, pid, q = int(fig["unstable_step"]), int(fig["unstable_reason"]), int(fig["unstable_particle"]), fig["unstable_quantity"]
    value = fig["unstable_value"]
    value = math.nan if value is None else float(value)
    if reason != args.reason or q != args.quantity:
        fail.append(f"reason {reason} quantity {q!r}, expected {args.reason} {args.quantity!r}")
    if fig.get("unstable_checkpoint") != f"{w}.unstable.h5":
        fail.append(f"unstable_checkpoint {fig.get('unstable_checkpoint')!r}")
    with h5py.File(f"{w}.unstable.h5", "r") as h:
        dim, kstep = int(h.attrs["dim"]), int(h.attrs["step"])
        ids, state = h["id"][:], h["state"][:]
    if kstep != step:
        fail.append(f"the post-mortem checkpoint is at step {kstep}, the verdict at {step}")
    if args.every:
        with h5py.File(f"{w}.h5", "r") as h:
            good = int(h.attrs["step"])
        # the regular checkpoint of the unstable step itself is not written: the last good one stays
        if good != ((step - 1) // args.every) * args.every:
            fail.append(f"the last good checkpoint is at step {good}, expected {((step - 1) // args.every) * args.every}")
    with np.errstate(over="ignore"):
        speed = np.sqrt((state[:, dim:2 * dim] ** 2).sum(axis=1))
    if args.reason == 2 and args.quantity == "E":  # a non-finite energy with every slot finite: no particle to name
        if pid != -1 or not np.isfinite(state).all() or math.isfinite(value):
            fail.append(f"particle {pid}, value {value!r}: expected -1 and a non-finite E, with a finite state")
    elif args.quantity in ("speed", "E", "energy_balance_residual"):  # the fastest particle
        want = int(ids[np.nanargmax(speed)])
        if pid != want:
            fail.append(f"particle {pid}, but the fastest in the checkpoint is {want}")
        if args.quantity == "speed" and value != speed[np.nanargmax(speed)]:
            fail.append(f"value {value!r}, the fastest particle's speed is {speed.max()!r}")
    else:
        slots = {"x": 0, "y": 1, "z": 2, "vx": dim, "vy": dim + 1, "vz": dim + 2, "e": 2 * dim}
        if pid < 0 or pid not in ids:
            fail.append(f"particle {pid} is not in the checkpoint")
        else:
            got = state[list(ids).index(pid), slots[args.quantity]]
            if args.reason == 5:  # the EOS met e in a stage of the step: negative there, not necessarily at its end
                if not value < 0:
                    fail.append(f"the EOS verdict's e = {value!r} is not negative")
            elif not (got == value or (math.isnan(got) and math.isnan(value))):
                fail.append(f"the summary's value {value!r} is not the checkpoint's {args.quantity} = {got!r} of particle {pid}")
    if fail:
        sys.exit("FAILED: " + "; ".join(fail) + "\n" + out[-2000:])
    print(f"unstable at step {step}: reason {reason}, particle {pid}, {q} = {value!r}; post-mortem checkpoint whole at step {kstep}")
    print("OK")


if __name__ == "__main__":
    main()
