"""The bounded energy series (monitor/energy.c, run by ctest as energy_series_bound): a run far past the bound
(-spam_energy_series_max B) against the same run with an unbounded series (the default bound is larger than the
run). Exact, because they are kept online over every observation: the energy drift (max |E - E0| / |E0|), the
final energy error, the largest momentum, the step count and time, and the statistics' error bar and
autocorrelation time. The internal energy's mean, rms fluctuation and fitted drift come from running sums over
every observation from the first kept point at or after the start of the average: equal to rounding (1e-9) when
that point is the unbounded run's start, else within what the samples between the two starts can change: their
share s of the window times the fluctuation and the drift (mean: s (2 rms + |drift|), relative; rms: s (4 + 2
|drift| / rms), relative; fitted drift: s (8 rms + 2 |drift|)). The series itself stays
within B points, evenly spaced from step 0, however long the run.

usage: energy_series_bound.py DRIVER BOUND STEPS -- scene options..."""
import json
import os
import subprocess
import sys
import tempfile


def run(driver, opts, bound, path):
    cmd = [driver] + opts + ["-spam_summary", path] + (["-spam_energy_series_max", str(bound)] if bound else [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode:
        sys.exit(f"FAILED: {' '.join(cmd)} exited {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    return json.load(open(path))


def main():
    driver, bound, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    opts = [o for o in sys.argv[4:] if o != "--"] + ["-ts_max_steps", str(steps)]
    with tempfile.TemporaryDirectory() as tmp:
        full = run(driver, opts, 0, os.path.join(tmp, "full.json"))
        bnd = run(driver, opts, bound, os.path.join(tmp, "bound.json"))
    fa, fb, fail = full["figures"], bnd["figures"], []
    if steps >= 65536:  # the reference must hold every step: the default bound is 65536
        sys.exit("FAILED: STEPS must be below the default bound 65536")
    for k in ("energy_drift_rel", "energy_final_rel", "momentum_max", "energy_total_initial", "steps", "time", "internal_energy_mean_err", "internal_energy_tau"):
        if fa.get(k) != fb.get(k):
            fail.append(f"{k}: {fa.get(k)!r} unbounded, {fb.get(k)!r} bounded (must be equal)")
    # the moments of every observation from the first kept point at or after the start: the bounded run's start
    # is that point, up to a stride later than the unbounded run's; the figures agree to what the samples between
    # the two starts can move them (their share of the window, times the fluctuation), and to rounding (1e-9)
    # when the starts coincide
    a0, b0 = fa["internal_energy_average_from_time"], fb["internal_energy_average_from_time"]
    window = fa["time"] - a0
    share = (b0 - a0) / window if window > 0 else 1.0
    if not 0.0 <= share < 0.5:
        fail.append(f"internal_energy_average_from_time {a0!r} unbounded, {b0!r} bounded")
    rms, drift = fa["internal_energy_rms_rel"], abs(fa["internal_energy_drift_rel"])
    tol = {"internal_energy_mean": 1e-9 + share * (2 * rms + drift),
           "internal_energy_rms_rel": 1e-9 + share * (4 + 2 * drift / max(rms, 1e-300)),
           "internal_energy_drift_rel": 1e-9 + share * (8 * rms + 2 * drift)}
    for k, t in tol.items():
        d = abs(fa[k] - fb[k]) / (abs(fa[k]) if k != "internal_energy_drift_rel" else 1.0)
        if d > t:
            fail.append(f"{k}: {fa[k]!r} unbounded, {fb[k]!r} bounded, apart by {d:.3g} > {t:.3g}")
    band = tol["internal_energy_drift_rel"]
    st = bnd["series"]["step"]
    gaps = {b - a for a, b in zip(st, st[1:])}
    if len(st) > bound or st[0] != 0 or len(gaps) != 1:
        fail.append(f"the bounded series has {len(st)} points (bound {bound}), from step {st[0]}, gaps {sorted(gaps)[:5]}")
    if fail:
        sys.exit("FAILED: " + "; ".join(fail))
    print(f"{steps} steps, bound {bound}: {len(st)} points every {gaps.pop()} steps; drift {fb['energy_drift_rel']:.3g} and maxima exact; "
          f"internal_energy_drift_rel {fa['internal_energy_drift_rel']:.4g} unbounded, {fb['internal_energy_drift_rel']:.4g} bounded (band {band:.3g})")
    print("OK")


if __name__ == "__main__":
    main()
