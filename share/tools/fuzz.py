#!/usr/bin/python3
"""Bounded random search over option sets for build/spam: no input may crash it, hang it, or stop it without a
message naming an option.

Each case takes a scene of share/scenes/, a short run (-ts_max_steps 20 unless the case draws its own), and 1 to 3
of the options the scenes use, each given a value drawn inside or outside its valid range: a valid one, 0,
negative, nan, inf, huge, tiny, the wrong type, a list of the wrong length, an unknown name. The outcome is one of
  run       exit 0
  error     exit 1 with a message line "spam: ..." that names an option (-name) or an options file
  unstable  exit 3 (the library stopped the run as unstable; its summary is written)
and anything else is a FINDING, printed with the command line that reproduces it: a signal, a timeout, an exit
status outside {0, 1, 3}, PETSc's traceback, or an error whose message names no option.

  /usr/bin/python3 share/tools/fuzz.py [--spam build/spam] [--cases 1500] [--seed 0] [--timeout 30] [--jobs 2]
Exit status 0 when no case is a finding, 1 otherwise. The ctest fuzz_short runs 60 cases of seed 15 (--jobs 2).
"""
import argparse
import math
import os
import random
import re
import shlex
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENES = ["periodic36", "couette", "heatflow", "shocktube", "chaos36", "dense_md", "isomorph", "lyapunov16",
          "tait_wave", "hybrid_periodic"]

# name: (kind, valid sampler); kinds: real (a positive real), sreal (any sign), int, count, list2 (2 reals),
# ilist2 (2 counts), name (one of the list), bool
OPTIONS = {
    "-spam_h": ("real", lambda r: r.uniform(1.0, 2.5)),
    "-spam_skin": ("real", lambda r: r.uniform(0.05, 1.0)),
    "-spam_mass": ("real", lambda r: r.uniform(0.5, 2.0)),
    "-spam_e0": ("real", lambda r: r.uniform(0.01, 2.0)),
    "-spam_kinetic_energy": ("real", lambda r: r.uniform(0.0, 40.0)),
    "-spam_lattice_spacing": ("real", lambda r: r.uniform(0.8, 1.2)),
    "-spam_lattice_jitter": ("real", lambda r: r.uniform(0.0, 0.3)),
    "-spam_lattice_n": ("ilist2", lambda r: "%d,%d" % (r.randint(2, 10), r.randint(2, 10))),
    "-spam_lattice": ("name", ["square", "triangular"]),
    "-spam_kernel": ("name", ["lucy", "monaghan", "cusp"]),
    "-spam_eos": ("name", ["ideal", "gamma", "tait", "rho2m1", "isentropic", "dense"]),
    "-spam_model": ("name", ["spam", "md"]),
    "-spam_potential": ("name", ["quartic", "kernel"]),
    "-spam_twin": ("name", ["none", "chaos", "isomorph"]),
    "-spam_thermostat": ("name", ["none", "isokinetic", "nosehoover"]),
    "-spam_rho_mean": ("name", ["geometric", "arithmetic"]),
    "-spam_scene": ("name", ["lattice", "channel", "tube", "particles"]),
    "-ts_type": ("name", ["rk", "leapfrog", "stoermer4", "euler"]),
    "-ts_rk_type": ("name", ["4", "3", "2a", "5dp"]),
    "-ts_dt": ("real", lambda r: r.uniform(0.005, 0.1)),
    "-ts_max_steps": ("count", lambda r: r.randint(0, 40)),
    "-ts_max_time": ("real", lambda r: r.uniform(0.1, 2.0)),
    "-spam_dim": ("int", lambda r: r.choice([1, 2, 3])),
    "-spam_seed": ("int", lambda r: r.randint(0, 1000)),
    "-spam_eta": ("real", lambda r: r.uniform(0.0, 2.0)),
    "-spam_eta_v": ("real", lambda r: r.uniform(0.0, 2.0)),
    "-spam_kappa": ("real", lambda r: r.uniform(0.0, 2.0)),
    "-spam_artvisc_alpha": ("real", lambda r: r.uniform(0.0, 1.0)),
    "-spam_artvisc_beta": ("real", lambda r: r.uniform(0.0, 2.0)),
    "-spam_wall_velocity": ("list2", lambda r: "%g,%g" % (r.uniform(-1, 1), r.uniform(-1, 1))),
    "-spam_wall_temperature": ("list2", lambda r: "%g,%g" % (r.uniform(0.1, 2), r.uniform(0.1, 2))),
    "-spam_wall_n": ("count", lambda r: r.randint(1, 4)),
    "-spam_bulk_temperature": ("real", lambda r: r.uniform(0.1, 2.0)),
    "-spam_channel_n": ("ilist2", lambda r: "%d,%d" % (r.randint(4, 16), r.randint(4, 16))),
    "-spam_channel_gap": ("real", lambda r: r.uniform(4.0, 16.0)),
    "-spam_channel_width": ("real", lambda r: r.uniform(4.0, 16.0)),
    "-spam_tube_n": ("count", lambda r: r.randint(8, 200)),
    "-spam_tube_length": ("real", lambda r: r.uniform(2.0, 20.0)),
    "-spam_gravity": ("list2", lambda r: "%g,%g" % (r.uniform(-1, 1), r.uniform(-1, 1))),
    "-spam_perturb": ("sreal", lambda r: r.uniform(-1e-6, 1e-6)),
    "-spam_twin_offset": ("sreal", lambda r: r.uniform(-1e-6, 1e-6)),
    "-spam_potential_eps": ("real", lambda r: r.uniform(0.5, 2.0)),
    "-spam_potential_sigma": ("real", lambda r: r.uniform(0.5, 2.0)),
    "-spam_eos_gamma_gamma": ("real", lambda r: r.uniform(1.1, 2.0)),
    "-spam_eos_tait_c0": ("real", lambda r: r.uniform(1.0, 20.0)),
    "-spam_eos_tait_gamma": ("real", lambda r: r.uniform(1.0, 7.0)),
    "-spam_eos_tait_rho0": ("real", lambda r: r.uniform(0.5, 2.0)),
    "-spam_thermostat_tau": ("real", lambda r: r.uniform(0.1, 2.0)),
    "-spam_thermostat_T": ("real", lambda r: r.uniform(0.1, 2.0)),
    "-spam_lyapunov": ("count", lambda r: r.randint(0, 4)),
    "-spam_lyapunov_every": ("count", lambda r: r.randint(1, 10)),
    "-spam_average_after": ("count", lambda r: r.randint(0, 20)),
    "-spam_monitor": ("count", lambda r: r.randint(0, 10)),
    "-spam_output_every": ("count", lambda r: r.randint(1, 10)),
    "-spam_ensemble": ("count", lambda r: r.choice([0, 2])),
    "-spam_blowup_energy": ("real", lambda r: r.uniform(1.0, 100.0)),
    "-spam_flux_interval": ("count", lambda r: r.randint(1, 10)),
    "-spam_headline": ("name", ["energy_drift_rel", "nosuchfigure", ""]),
    "-spam_unused": ("name", ["error", "warn", "ignore"]),
}
# options whose huge values are valid requests for a long or large run (not a bug if slow): never drawn huge
NO_HUGE = {"-ts_max_steps", "-ts_max_time", "-spam_tube_n", "-spam_lattice_n", "-spam_channel_n", "-spam_lyapunov",
           "-spam_ensemble", "-spam_wall_n", "-spam_channel_gap", "-spam_channel_width", "-spam_tube_length",
           "-spam_average_after", "-spam_output_every", "-spam_monitor", "-spam_flux_interval", "-spam_lyapunov_every"}
# values that make a valid run long (many steps or particles) are capped by the timeout, not drawn
BAD_REAL = ["0", "-1", "-0", "nan", "-nan", "inf", "-inf", "1e300", "-1e300", "1e-300", "1e999", "abc", "", "1,2",
            "0x10", "1e", "--1", "2.5.1", "1e-12"]
BAD_INT = ["0", "-1", "1.5", "nan", "abc", "", "2147483648", "-2147483649", "99999999999999999999", "1e3", "1,2"]
BAD_LIST = ["", "1", "1,2,3", "1,2,3,4", "nan,1", "1,inf", "a,b", "1e300,1", "-1,-1", "0,0", ",", "1,,2"]
BAD_NAME = ["foo", "", "LUCY", "lucy,monaghan", "1", "-1", "nan"]


def draw_value(r, name):
    kind, valid = OPTIONS[name]
    if r.random() < 0.5:  # a valid value
        if kind == "name":
            return r.choice(valid)
        v = valid(r)
        return ("%.6g" % v) if isinstance(v, float) else str(v)
    if kind == "name":
        return r.choice(BAD_NAME + BAD_INT[:4])
    if kind in ("list2", "ilist2"):
        return r.choice(BAD_LIST + ["100000,100000", "65536,65537", "3000000000,2"] if name not in NO_HUGE else BAD_LIST)
    pool = BAD_INT if kind in ("int", "count") else BAD_REAL
    if name in NO_HUGE:
        pool = [v for v in pool if v not in ("1e300", "1e999", "2147483648", "99999999999999999999", "1e3")]
    return r.choice(pool)


def make_case(r, k):
    scene = r.choice(SCENES)
    args = ["-options_file", "share/scenes/%s.opts" % scene]
    names = r.sample(sorted(OPTIONS), r.randint(1, 3))
    if "-ts_max_steps" not in names:
        args += ["-ts_max_steps", "20"]
    for name in names:
        args += [name, draw_value(r, name)]
    if r.random() < 0.1:  # a misspelled option now and then
        args += [r.choice(sorted(OPTIONS)) + "x", "1"]
    return args


def classify(rc, out, timed_out):
    """(outcome, why): outcome run/error/unstable, or finding with why"""
    if timed_out:
        return "finding", "timeout"
    if rc < 0:
        return "finding", "signal %d" % -rc
    if rc >= 128:
        return "finding", "exit status %d (a signal in a child?)" % rc
    if "PETSC ERROR" in out:
        return "finding", "PETSc traceback"
    if "runtime error:" in out or "AddressSanitizer" in out:
        return "finding", "sanitizer report"
    if rc == 0:
        return "run", ""
    if rc == 3:
        return "unstable", ""
    if rc != 1:
        return "finding", "exit status %d (documented: 0, 1, 3)" % rc
    msgs = [ln for ln in out.splitlines() if ln.startswith("spam: ")]
    if not msgs:
        return "finding", "exit 1 without a 'spam: ' message"
    if not any(re.search(r"(^|[\s(,'\"])-(spam|ts|options)_?[a-z_0-9]*", m[6:]) or "options file" in m for m in msgs):
        return "finding", "the message names no option: " + msgs[0][:200]
    return "error", ""


def run_case(spam, args, timeout):
    with tempfile.TemporaryDirectory(prefix="spam-fuzz-") as d:
        # output under the case's directory (some cases write frames); the summary is written as well
        cmd = [spam] + args + ["-spam_summary", os.path.join(d, "s.json")]
        try:
            p = subprocess.run(cmd, cwd=TOP, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                               timeout=timeout)
            out, rc, to = p.stdout.decode("utf-8", "replace"), p.returncode, False
        except subprocess.TimeoutExpired as e:
            out, rc, to = (e.stdout or b"").decode("utf-8", "replace"), -9, True
        outcome, why = classify(rc, out, to)
        if outcome == "finding":
            pass
        elif outcome != "error" and not os.path.exists(os.path.join(d, "s.json")):
            outcome, why = "finding", "no summary after exit %d" % rc
        elif outcome == "error" and [f for f in os.listdir(d) if f.endswith(".part") or f == "s.json"]:
            outcome, why = "finding", "an error left files behind: %s" % os.listdir(d)
        return outcome, why, rc, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spam", default=os.path.join(TOP, "build", "spam"))
    ap.add_argument("--cases", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--quiet", action="store_true", help="print the findings and the tally only")
    a = ap.parse_args()
    r = random.Random(a.seed)
    cases = [make_case(r, k) for k in range(a.cases)]
    tally = {"run": 0, "error": 0, "unstable": 0, "finding": 0}
    findings = []
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        for k, (args, res) in enumerate(zip(cases, pool.map(lambda c: run_case(a.spam, c, a.timeout), cases))):
            outcome, why, rc, out = res
            tally[outcome] += 1
            line = "%4d %-8s [%d] %s" % (k, outcome, rc, shlex.join(args))
            if outcome == "finding":
                findings.append((k, why, args, out))
                print("FINDING " + line + "\n        " + why + "\n" +
                      "\n".join("        | " + ln for ln in out.strip().splitlines()[-4:]), flush=True)
            elif not a.quiet:
                msg = next((ln for ln in out.splitlines() if ln.startswith("spam: ")), "")
                print(line + ("\n        " + msg[:160] if msg else ""), flush=True)
    print("%d cases (seed %d): %d runs, %d clean errors, %d unstable, %d findings" %
          (a.cases, a.seed, tally["run"], tally["error"], tally["unstable"], tally["finding"]))
    for k, why, args, out in findings:
        print("  reproduce (case %d, %s): cd %s && %s %s" % (k, why, TOP, shlex.quote(a.spam), shlex.join(args)))
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
