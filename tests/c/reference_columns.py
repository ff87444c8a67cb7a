"""The figures' reference columns (monitor/theory.c, monitor/references.c), run by ctest as refs_<case>: the
continuum's value computed from the run's own parameters (Navier-Stokes and Fourier in the channel, dropped where
they do not apply), -spam_theory_<figure> an override marked given, and the seed's value flagged as at other
parameters exactly where the run's options differ from its -spam_ref_<figure>_at, or at another state where the
run's figures differ from its -spam_ref_<figure>_state. Short runs: the theory needs
none, the walls' figures two -spam_flux_interval intervals.

usage: reference_columns.py DRIVER CASE"""
import json
import os
import re
import subprocess
import sys
import tempfile

SCENES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "share", "scenes")


def run(driver, scene, *opts, status=0):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "s.json")
        cmd = [driver, "-options_file", os.path.join(SCENES, scene + ".opts"), "-spam_summary", path] + list(opts)
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != status:
            sys.exit(f"FAILED: {' '.join(cmd)} exited {r.returncode}, not {status}\n{r.stdout[-3000:]}{r.stderr[-2000:]}")
        return (json.load(open(path)) if status == 0 else None), r.stdout + r.stderr


def row(out, figure):
    """The printed table's (spam, seed, theory) for a figure."""
    for line in out.splitlines():
        w = line.split()
        if w and w[0] == figure:
            return w[1], w[2], " ".join(w[3:])
    sys.exit(f"FAILED: no row {figure} in\n{out}")


def close(a, b, what):
    if a is None or abs(a - b) > 1e-12 * max(1.0, abs(b)):
        sys.exit(f"FAILED: {what} is {a}, not {b}")


def check(cond, what):
    if not cond:
        sys.exit(f"FAILED: {what}")


def theory(s, f):
    return s["theory"].get(f)


def couette(driver, *opts, status=0):
    return run(driver, "couette", "-ts_max_steps", "220", *opts, status=status)


def heatflow(driver, *opts):
    return run(driver, "heatflow", "-ts_max_steps", "220", *opts)


def main():
    driver, case = sys.argv[1], sys.argv[2]
    if case == "couette_shipped":
        s, out = couette(driver)
        close(theory(s, "wall_momentum_transfer"), 24 * 1 * 1 / 15, "Navier-Stokes momentum transfer")
        close(theory(s, "bulk_sigma_xy"), 1 / 15, "Navier-Stokes sigma_xy")
        close(theory(s, "wall_work"), 24 * 1 * 1 / 15, "Navier-Stokes work")
        for f in ("wall_momentum_transfer", "heat_extracted", "wall_work"):
            check(s["reference_at_other_parameters"].get(f) is False, f"{f}: the shipped scene's seed value flagged: {s['reference_parameters'].get(f)}")
        check(row(out, "wall_momentum_transfer")[1:] == ("1.17", "1.6"), f"printed {row(out, 'wall_momentum_transfer')}")
        check("other parameters" not in out, "a note on other parameters for the shipped scene")
    elif case == "couette_eta":
        s, out = couette(driver, "-spam_eta", "0.3")
        close(theory(s, "wall_momentum_transfer"), 0.3 * 24 / 15, "momentum transfer at eta 0.3")
        close(theory(s, "bulk_sigma_xy"), 0.3 / 15, "sigma_xy at eta 0.3")
        close(theory(s, "wall_work"), 0.3 * 24 / 15, "work at eta 0.3")
        for f in ("wall_momentum_transfer", "heat_extracted", "wall_work"):
            check(s["reference_at_other_parameters"].get(f) is True, f"{f}: the seed's value at eta = 1 not flagged")
            check("-spam_eta 0.3 (the seed's 1)" in s["reference_parameters"][f]["differs"], s["reference_parameters"][f]["differs"])
        check(row(out, "wall_momentum_transfer")[1:] == ("(1.17)", "0.48"), f"printed {row(out, 'wall_momentum_transfer')}")
        check(re.search(r"wall_momentum_transfer: -spam_eta 0.3 \(the seed's 1\)", out), "no note naming -spam_eta")
    elif case == "couette_walls":
        s, out = couette(driver, "-spam_wall_velocity", "-1,1")
        close(theory(s, "wall_momentum_transfer"), 24 * 2 / 15, "momentum transfer at dv = 2")
        close(theory(s, "wall_work"), 24 * 4 / 15, "work at dv = 2")
        check(s["reference_at_other_parameters"]["wall_momentum_transfer"] is True, "walls at +-1: seed value not flagged")
    elif case == "heatflow_shipped":
        s, out = heatflow(driver)
        close(theory(s, "heat_flux"), 24 * 0.1 / 15, "Fourier heat flux")
        check(s["reference_at_other_parameters"]["heat_flux"] is False, f"shipped heatflow flagged: {s['reference_parameters']['heat_flux']}")
        check(row(out, "heat_flux")[1:] == ("0.128", "0.16"), f"printed {row(out, 'heat_flux')}")
        s, out = run(driver, "heatflow_cusp", "-ts_max_steps", "220")
        check(s["reference_at_other_parameters"]["heat_flux"] is False and s["reference"]["heat_flux"] == 0.06, "shipped heatflow_cusp")
        close(theory(s, "heat_flux"), 24 * 0.1 / 15, "Fourier heat flux, cusp")
    elif case == "heatflow_kappa":
        s, out = heatflow(driver, "-spam_kappa", "0.5")
        close(theory(s, "heat_flux"), 0.5 * 24 * 0.1 / 15, "Fourier heat flux at kappa 0.5")
        check(s["reference_at_other_parameters"]["heat_flux"] is True, "kappa 0.5: seed value not flagged")
        check(row(out, "heat_flux")[1:] == ("(0.128)", "0.08"), f"printed {row(out, 'heat_flux')}")
    elif case == "heatflow_walls":
        s, out = heatflow(driver, "-spam_wall_temperature", "1.1,0.9")
        close(theory(s, "heat_flux"), 24 * 0.2 / 15, "Fourier heat flux at T 1.1, 0.9")
        check("-spam_wall_temperature 1.1,0.9 (the seed's 1.05,0.95)" in s["reference_parameters"]["heat_flux"]["differs"], s["reference_parameters"]["heat_flux"]["differs"])
        s, out = heatflow(driver, "-spam_kernel", "cusp")  # the cusp is heatflow_cusp's: its own seed value, Fourier the same
        check(s["reference_at_other_parameters"]["heat_flux"] is True, "heatflow with the cusp takes Lucy's 0.128 as its own")
        close(theory(s, "heat_flux"), 24 * 0.1 / 15, "Fourier heat flux, any kernel")
    elif case == "hybrid_drops":
        s, out = run(driver, "hybrid_couette", "-ts_max_steps", "450")
        check("wall_momentum_transfer" in s["figures"], "no wall figures")
        check(theory(s, "wall_momentum_transfer") is None and theory(s, "bulk_sigma_xy") is None, f"Navier-Stokes printed for a bulk with atoms: {s['theory']}")
        check(row(out, "wall_momentum_transfer")[1:] == ("(1.17)", "-"), f"printed {row(out, 'wall_momentum_transfer')}")
        check("-spam_channel_atom_strip 4.5,10.5 (the seed's unset)" in s["reference_parameters"]["wall_momentum_transfer"]["differs"], "the strip not named")
        s, out = couette(driver, "-spam_gravity", "0,-0.01")
        check(theory(s, "wall_momentum_transfer") is None, "Navier-Stokes printed under gravity")
    elif case == "theory_given":
        s, out = couette(driver, "-spam_theory_wall_momentum_transfer", "2", "-spam_theory_bulk_sigma_xy", "none")
        close(theory(s, "wall_momentum_transfer"), 2.0, "the given theory")
        check(s["theory_source"]["wall_momentum_transfer"].startswith("given"), s["theory_source"]["wall_momentum_transfer"])
        check(theory(s, "bulk_sigma_xy") is None, "none did not drop the theory")
        check(row(out, "wall_momentum_transfer")[2] == "2 given", f"printed {row(out, 'wall_momentum_transfer')}")
        check("theory values marked given" in out, "no note on given values")
        close(theory(s, "wall_work"), 1.6, "the computed work beside a given momentum transfer")
    elif case == "periodic36_h25":
        s, out = run(driver, "periodic36_h25", "-ts_max_steps", "40", "-spam_average_after", "0")
        other = s["reference_at_other_parameters"]
        check(other.get("internal_energy_rms_rel") is True, "h = 2.5: the seed's 3% (at h = 1.5) not flagged")
        check(other.get("energy_drift_rel") is False, "E constant flagged at h = 2.5 (the seed's figure 2 is at 2.5)")
        check(row(out, "internal_energy_rms_rel")[1] == "(0.03)", f"printed {row(out, 'internal_energy_rms_rel')}")
        s, out = run(driver, "periodic36", "-ts_max_steps", "40", "-spam_average_after", "0")
        check(not any(s["reference_at_other_parameters"].values()), f"periodic36 flagged: {s['reference_parameters']}")
    elif case == "dense_md_state":
        # dense_md's NVE keeps the kT its thermostat leaves (1.05 here): the seed's 5.04 is at kT = 1, flagged by
        # -spam_ref_pv_over_n_eps_state; dense_md_nvt's Nose-Hoover holds kT = 1 and its figure is the seed's state's
        s, out = run(driver, "dense_md", "-ts_max_steps", "6000")
        check(s["reference_at_other_parameters"]["pv_over_n_eps"] is True, f"dense_md at kT {s['figures']['atom_kT']}: the seed's kT = 1 value not flagged")
        check("atom_kT 1.05" in s["reference_parameters"]["pv_over_n_eps"]["differs"], s["reference_parameters"]["pv_over_n_eps"]["differs"])
        check(row(out, "pv_over_n_eps")[1] == "(5.04)", f"printed {row(out, 'pv_over_n_eps')}")
        s, out = run(driver, "dense_md_nvt", "-ts_max_steps", "6000")
        check(abs(s["figures"]["atom_kT"] - 1) < 0.01, f"dense_md_nvt at kT {s['figures']['atom_kT']}")
        check(s["reference_at_other_parameters"]["pv_over_n_eps"] is False, f"dense_md_nvt flagged: {s['reference_parameters']['pv_over_n_eps']}")
        check(row(out, "pv_over_n_eps")[1] == "5.04", f"printed {row(out, 'pv_over_n_eps')}")
    elif case == "bad_at":
        _, out = run(driver, "dense_md", "-ts_max_steps", "10", "-spam_ref_pv_over_n_eps_state", "atom_kT", status=1)
        check("-spam_ref_pv_over_n_eps_state" in out and "figure=number" in out, f"the error does not name the option and its form:\n{out}")
        _, out = couette(driver, "-spam_ref_wall_momentum_transfer_at", "spam_eta", status=1)
        check("-spam_ref_wall_momentum_transfer_at" in out and "name=value" in out, f"the error does not name the option and its form:\n{out}")
        check("figure" not in out, f"the error came after the run:\n{out}")
    else:
        sys.exit(f"unknown case {case}")
    print("OK")


if __name__ == "__main__":
    main()
