#!/usr/bin/python3
"""Work-precision charts of spam's integrators on periodic36 (the 36-particle periodic lattice of seed figure 2).

    /usr/bin/python3 drivers/python/work_precision.py [--build-dir build] [--quick] [--out DIR] [--t 10]

Two models of the same particles: MD (-spam_model md -spam_potential kernel, phi = Lucy's w) and isentropic SPAM
(-spam_eos isentropic; the seed's isomorph, so both follow the same trajectory). For each, runs of the `spam`
binary to t = --t with
  leapfrog, stoermer4, rk 4     fixed steps, a range of -ts_dt
  rk 5dp, rk 3bs                adaptive (-ts_adapt_type basic -ts_rtol R -ts_atol R), a range of tolerances R
and measures of precision
  position_error                largest coordinate error at t against RK4 with dt = 0.05/64 (the scene's step / 64)
  energy_drift_rel              largest |E - E0|/|E0| over the run (figure of the JSON summary)
  energy_final_rel              |E(t) - E0|/|E0| (figure of the JSON summary)
against two measures of work, the summary's cost: RHS evaluations and wall seconds (each run's fastest of
--repeats, 3 by default; wall time includes the per-step energy observation, about one pair pass, the same for every method).
The final positions come from the run's HDF5 output (-spam_output, first and last frames; read with h5py);
they are wrapped into the box, so errors are taken by minimum image, the box coming from the lattice options.

Writes DIR/work_precision.json (every run) and one log-log chart per measure, DIR/wp_<measure>.png, with the
models in rows, RHS evaluations and wall time in columns, each method a line. --quick: a small sweep (< 1 min).
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENE = os.path.join(ROOT, "share", "scenes", "periodic36.opts")
ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1", "OMP_NUM_THREADS": "1"}

MODELS = {
    "md": ["-spam_model", "md", "-spam_potential", "kernel"],
    "spam_isentropic": ["-spam_eos", "isentropic"],
}
# name: (options, swept parameter); a fixed-step method sweeps -ts_dt, an adaptive one the tolerance
METHODS = {
    "leapfrog": (["-ts_type", "leapfrog"], "dt"),
    "stoermer4": (["-ts_type", "stoermer4"], "dt"),
    "rk4": (["-ts_type", "rk", "-ts_rk_type", "4"], "dt"),
    "rk5dp": (["-ts_type", "rk", "-ts_rk_type", "5dp", "-ts_adapt_type", "basic"], "tol"),
    "rk3bs": (["-ts_type", "rk", "-ts_rk_type", "3bs", "-ts_adapt_type", "basic"], "tol"),
}
MEASURES = {
    "position_error": "largest position error at t",
    "energy_drift_rel": "max |E - E0| / |E0|",
    "energy_final_rel": "|E(t) - E0| / |E0|",
}
SCENE_DT = 0.05


def sweeps(quick):
    if quick:
        return {"dt": [0.1, 0.05, 0.025], "tol": [1e-4, 1e-6, 1e-8]}
    return {"dt": [0.1, 0.05, 0.025, 0.0125, 0.00625, 0.003125], "tol": [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]}


def box_lengths(options):
    """The periodic box of the lattice scene, from the options the summary records (the scene's own rule:
    n_d * spacing, rows of a triangular lattice sqrt(3)/2 apart)."""
    if options.get("spam_scene", "lattice") != "lattice":
        raise SystemExit("work_precision.py knows the box of the lattice scene only")
    n = [int(v) for v in str(options["spam_lattice_n"]).split(",")]
    a = float(options.get("spam_lattice_spacing", 1.0))
    tri = options.get("spam_lattice", "square") == "triangular"
    return np.array([k * a * (math.sqrt(3.0) / 2.0 if (d == 1 and tri) else 1.0) for d, k in enumerate(n)])


def final_frame(h5file, dim):
    with h5py.File(h5file, "r") as h5:
        frame = h5[sorted(k for k in h5.keys() if k.startswith("frame_"))[-1]]
        x, ids, t = frame["position"][:, :dim], frame["id"][:].astype(int), float(frame.attrs["time"])
    out = np.empty_like(x)
    out[ids] = x
    return out, t


def run(spam, model, options, workdir, tag, repeats):
    """One configuration: its summary, final positions and time, and the fastest wall time of the repeats."""
    h5 = os.path.join(workdir, tag + ".h5")
    js = os.path.join(workdir, tag + ".json")
    cmd = [spam, "-options_file", SCENE] + MODELS[model] + options + ["-spam_summary", js, "-spam_output", h5, "-spam_output_every", "0"]
    walls = []
    for _ in range(repeats):
        proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env={**os.environ, **ENV})
        if proc.returncode != 0:
            return {"failed": True, "message": (proc.stderr or proc.stdout).strip().splitlines()[-12:]}
        with open(js) as f:
            summary = json.load(f)
        walls.append(summary["cost"]["wall_seconds"])
    dim = int(summary["options"].get("spam_dim", 2))
    x, t = final_frame(h5, dim)
    return {"summary": summary, "x": x, "time": t, "wall_seconds": min(walls), "box": box_lengths(summary["options"])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"), help="build tree with the spam binary")
    ap.add_argument("--out", default=None, help="output directory (default BUILD/work_precision)")
    ap.add_argument("--t", type=float, default=10.0, help="end time")
    ap.add_argument("--quick", action="store_true", help="small sweep")
    ap.add_argument("--repeats", type=int, default=None, help="runs per configuration, the fastest wall time counts (default 3, --quick 1)")
    ap.add_argument("--models", default=",".join(MODELS), help="comma-separated subset of " + ",".join(MODELS))
    args = ap.parse_args()
    spam = os.path.join(os.path.abspath(args.build_dir), "spam")
    if not os.access(spam, os.X_OK):
        sys.exit(f"no spam binary in {args.build_dir}: build it, or pass --build-dir")
    out = os.path.abspath(args.out or os.path.join(args.build_dir, "work_precision"))
    os.makedirs(out, exist_ok=True)
    models = [m for m in args.models.split(",") if m]
    sw = sweeps(args.quick)
    repeats = args.repeats or (1 if args.quick else 3)
    ref_dt = SCENE_DT / 64
    result = {"scene": "periodic36", "t": args.t, "reference": {"method": "rk4", "dt": ref_dt}, "sweeps": sw, "repeats": repeats,
              "models": {m: " ".join(MODELS[m]) for m in models}, "methods": {k: " ".join(v[0]) for k, v in METHODS.items()}, "runs": []}
    workdir = tempfile.mkdtemp(prefix="spam_wp_")
    try:
        for model in models:
            nref = int(round(args.t / ref_dt))
            ref = run(spam, model, METHODS["rk4"][0] + ["-ts_dt", repr(ref_dt), "-ts_max_steps", str(nref)], workdir, f"{model}_ref", 1)
            if ref.get("failed"):
                sys.exit(f"the reference run failed:\n" + "\n".join(ref["message"]))
            print(f"{model}: reference RK4 dt {ref_dt:g}, {ref['summary']['cost']['rhs_evaluations']} RHS evaluations, {ref['wall_seconds']:.2f} s", flush=True)
            for name, (opts, param) in METHODS.items():
                for value in sw[param]:
                    if param == "dt":
                        n = int(round(args.t / value))
                        extra = ["-ts_dt", repr(value), "-ts_max_steps", str(n)]
                    else:
                        extra = ["-ts_dt", repr(SCENE_DT), "-ts_rtol", repr(value), "-ts_atol", repr(value), "-ts_max_time", repr(args.t),
                                 "-ts_max_steps", "100000000", "-ts_exact_final_time", "matchstep"]
                    r = run(spam, model, opts + extra, workdir, f"{model}_{name}_{value:g}", repeats)
                    entry = {"model": model, "method": name, param: value}
                    if r.get("failed"):
                        entry.update(failed=True, message=r["message"])
                        print(f"  {name:10s} {param} {value:<9g} FAILED: {r['message'][-1] if r['message'] else ''}", flush=True)
                    else:
                        s, fig = r["summary"], r["summary"]["figures"]
                        d = r["x"] - ref["x"]
                        d -= r["box"] * np.round(d / r["box"])  # minimum image: the frames are wrapped
                        unstable = bool(fig.get("unstable", 0)) or abs(r["time"] - args.t) > 1e-9 * args.t
                        entry.update(
                            steps=int(fig["steps"]), time=r["time"], unstable=unstable,
                            rhs_evaluations=s["cost"]["rhs_evaluations"], wall_seconds=r["wall_seconds"],
                            rebuilds=s["cost"]["rebuilds"], step_redos=s["cost"]["step_redos"],
                            position_error=None if unstable else float(np.abs(d).max()),
                            position_error_rms=None if unstable else float(np.sqrt(np.mean(d * d))),
                            energy_drift_rel=fig["energy_drift_rel"], energy_final_rel=abs(fig["energy_final_rel"]),
                        )
                        pe = entry["position_error"]
                        print(f"  {name:10s} {param} {value:<9g} steps {entry['steps']:6d}  RHS {entry['rhs_evaluations']:7d}  "
                              f"{entry['wall_seconds']:7.3f} s  position {pe if pe is not None else float('nan'):.2e}  "
                              f"drift {entry['energy_drift_rel']:.2e}  final {entry['energy_final_rel']:.2e}" + ("  UNSTABLE" if unstable else ""), flush=True)
                    result["runs"].append(entry)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    with open(os.path.join(out, "work_precision.json"), "w") as f:
        json.dump(result, f, indent=1)
    pictures = plot(result, models, out)
    print("wrote " + ", ".join([os.path.join(out, "work_precision.json")] + pictures))


def plot(result, models, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    styles = {"leapfrog": "o-", "stoermer4": "s-", "rk4": "^-", "rk5dp": "v--", "rk3bs": "d--"}
    titles = {"md": "MD, phi = Lucy w", "spam_isentropic": "isentropic SPAM"}
    pictures = []
    for measure, label in MEASURES.items():
        fig, axes = plt.subplots(len(models), 2, figsize=(10, 4.2 * len(models)), squeeze=False)
        for row, model in enumerate(models):
            for col, (cost, xlabel) in enumerate([("rhs_evaluations", "RHS evaluations"), ("wall_seconds", "wall seconds")]):
                ax = axes[row][col]
                for method, (_, param) in METHODS.items():
                    # in sweep order (coarse to fine), so that an adaptive method's line shows what tightening does
                    pts = [(r[cost], r[measure]) for r in sorted((r for r in result["runs"] if r["model"] == model and r["method"] == method), key=lambda r: -r[param])
                           if not r.get("failed") and r.get(measure) and r[cost] > 0]
                    if pts:
                        ax.loglog([p[0] for p in pts], [p[1] for p in pts], styles[method], ms=4, lw=1, label=method)
                ax.set_xlabel(xlabel)
                ax.set_ylabel(label)
                ax.set_title(f"periodic36, {titles.get(model, model)}, t = {result['t']:g}", fontsize=9)
                ax.grid(True, which="major", lw=0.3)
                ax.legend(fontsize=7)
        fig.tight_layout()
        path = os.path.join(out, f"wp_{measure}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        pictures.append(path)
    return pictures


if __name__ == "__main__":
    main()
