#!/usr/bin/env python3
"""The README's scene table, made from the figures the runs printed, never typed in by hand.

    /usr/bin/python3 share/tools/scene_table.py            # print the table
    /usr/bin/python3 share/tools/scene_table.py --write    # put it into README.md, between its markers
    /usr/bin/python3 share/tools/scene_table.py --check    # exit 1 if README.md's table differs (a pytest)

Sources: share/reference/ensembles.json (drivers/python/ensembles.py: each time-averaged scene from 8
independent starts) and tests/c/regression/full/SCENE.json (tests/c/regression/full.sh: one full run of every
scene file). After changing a scene or the physics, re-run those two and then --write.
"""
import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
BEGIN, END = "<!-- scene-table: made by share/tools/scene_table.py -->", "<!-- /scene-table -->"


def g(v, digits=3):
    """A number in the table: digits significant figures, no exponent for ordinary sizes."""
    if v is None:
        return "-"
    if isinstance(v, int) or (isinstance(v, float) and v.is_integer() and abs(v) < 1e9):
        return f"{int(v):,}"
    if v != 0 and (abs(v) < 1e-3 or abs(v) >= 1e5):
        return f"{v:.{max(digits - 1, 1)}e}".replace("e-0", "e-").replace("e+0", "e")
    return f"{v:#.{digits}g}".rstrip(".")


def ens(E, scene, f, name, digits=4):
    """An ensemble figure: mean ± between-start error (K starts; the within-run errors' ± and chi2)."""
    s = E["scenes"][scene]["figures"]
    mean, err, within = s[f"{f}_ensemble_mean"], s[f"{f}_ensemble_err"], s.get(f"{f}_within_err")
    text = f"{name} {g(mean, digits)} ± {g(err, 2)}"
    if within is not None:
        text += f" (within-run ± {g(within, 2)})"
    return text


def run(F, scene, f, name, digits=3, scale=1.0, unit=""):
    return f"{name} {g(F[scene]['figures'][f] * scale, digits)}{unit}"


def rows(E, F):
    K = E["members"]
    lo = lambda s, f: min(E["scenes"][s]["figures"][f"{f}_members"])  # noqa: E731
    hi = lambda s, f: max(E["scenes"][s]["figures"][f"{f}_members"])  # noqa: E731
    iso = F["isomorph"]["figures"]
    chaos = F["chaos36"]["figures"]
    lyap = F["lyapunov16"]["figures"]
    dmd = F["dense_md"]["figures"]
    nvt = F["dense_md_nvt"]["figures"]
    hyb = F["hybrid_periodic"]["figures"]
    pairing = max(abs(lyap["exponents"][i] + lyap["exponents"][-1 - i]) for i in range(len(lyap["exponents"]) // 2))
    return [
        ("periodic36", "36-particle periodic ideal gas, Lucy h = 1.5, RK4 dt = 0.05, 10^4 steps (5)",
         f"{ens(E, 'periodic36', 'internal_energy_rms_rel', 'internal-energy fluctuation', 3)}; "
         f"{ens(E, 'periodic36', 'internal_energy_mean', 'mean internal energy')}; "
         f"{run(F, 'periodic36', 'energy_drift_rel', 'energy drift')}",
         "E constant; ~3%, no drift",
         "the within-run errors hold (chi2 "
         f"{g(E['scenes']['periodic36']['figures']['internal_energy_mean_ensemble_chi2'], 2)}): the gas forgets its start"),
        ("periodic36_h25", "the same, h = 2.5 (5)", run(F, "periodic36_h25", "energy_drift_rel", "energy drift"), "E constant", ""),
        ("isomorph", "isentropic SPAM fluid against MD with phi = w, in lockstep (5)",
         f"largest position difference {g(float(iso['isomorph_max_position_diff']), 2)} over {g(iso['steps'])} steps",
         "identical trajectories", ""),
        ("chaos36", "a twin run offset by 1e-12 (5)", f"separation reaches 1 after {g(chaos['chaos_steps_to_unity'], 4)} steps",
         '"several hundred steps"',
         f"the same chaos, counted to a separation of 1: growth rate ln(1/{g(chaos['chaos_initial_offset'])}) / t = "
         f"{g(math.log(1 / chaos['chaos_initial_offset']) / (chaos['chaos_steps_to_unity'] * 0.05), 2)} per time unit"),
        ("heatflow", "Fourier heat flow, 240 + 144 wall particles, Lucy h = 2, 12,000 RK4 steps from the linear profile (6.2)",
         f"{ens(E, 'heatflow', 'heat_flux', 'heat flux')}; {K} starts from {g(lo('heatflow', 'heat_flux'))} to {g(hi('heatflow', 'heat_flux'))}",
         "0.128; Fourier 0.16",
         "below Fourier: the bulk comes to rest in static layers (start_dependence.py), each start in its own, whose conductance the flux reflects: the error is the between-start one"),
        ("heatflow_cusp", "the same with the cusp weight function (6.2)", ens(E, "heatflow_cusp", "heat_flux", "heat flux"), "0.06",
         f"the cusp conducts {g(E['scenes']['heatflow']['figures']['heat_flux_ensemble_mean'] / E['scenes']['heatflow_cusp']['figures']['heat_flux_ensemble_mean'], 2)} "
         "times worse than Lucy's weight function (the seed: 2.1 times); its bulk locks into 12 static layers"),
        ("couette", "plane Couette flow, walls at ±0.5, 16,000 RK4 steps from the linear profile (6.2)",
         f"{ens(E, 'couette', 'wall_momentum_transfer', 'wall momentum transfer')}; "
         f"{ens(E, 'couette', 'heat_extracted_over_work', 'heat out / work')}; "
         f"{ens(E, 'couette', 'bulk_sigma_xy', 'bulk sigma_xy', 3)}",
         "±1.17; Navier-Stokes 1.6 (sigma_xy 1/15); heat = work",
         "short of Navier-Stokes by slip at the walls (the bulk is Newtonian: sigma_xy / (eta x shear rate) ~ 1); each start's layering spreads it"),
        ("couette_h15", "the same with h = 1.5, 48,000 steps, averaged after t = 1500 (6.2)",
         f"{ens(E, 'couette_h15', 'wall_momentum_transfer', 'wall momentum transfer')}; "
         f"{ens(E, 'couette_h15', 'heat_extracted_over_work', 'heat out / work')}",
         "1.28",
         "steady (heat out = work) but no shear flow: the bulk is a crystal the walls slide over, and the figure is their friction, which depends on the start"),
        ("lyapunov16", "16 smoothed particles, triangular lattice in a periodic 4 x 12^(1/2) box, ideal gas, Lucy h = 1.5, "
         "internal = kinetic energy, all 80 Lyapunov exponents (9)",
         f"largest exponent {g(lyap['lyapunov_max'])} ± {g(lyap['lyapunov_max_err'], 2)}; sum {g(lyap['lyapunov_sum'], 2)} "
         f"against the compression rate {g(lyap['compression_rate'], 2)}; largest pair sum l_i + l_(81-i) {g(pairing, 2)} in size; "
         f"{lyap['lyapunov_near_zero']} exponents near zero",
         "Smale pairs; 8 vanishing pairs (16 exponents)",
         f"the pairs and the sum hold; over t = {g(lyap['lyapunov_time'], 3)} the small exponents still converge like 1/t, "
         "so fewer than the seed's 16 are resolved as zero (drivers/python/lyapunov.py runs longer)"),
        ("dense_md", "256 atoms, phi = 100 eps (1 - (r/sigma)^2)^4, number density 1, isokinetic at kT = 1 to t = 10, then NVE (8)",
         f"PV/(N eps) {g(dmd['pv_over_n_eps'], 4)} ± {g(dmd['pv_over_n_eps_err'], 2)}, E/(N eps) {g(dmd['e_over_n_eps'], 4)}, at kT "
         f"{g(dmd['atom_kT'], 4)} ± {g(dmd['atom_kT_err'], 2)}; moved to kT = 1 along the seed's slopes: "
         f"{g(dmd['pv_over_n_eps'] - 3.75 * (dmd['atom_kT'] - 1), 4)} and {g(dmd['e_over_n_eps'] - 1.5 * (dmd['atom_kT'] - 1), 4)}",
         "5.04 and 1.44 at kT = 1",
         "NVE keeps the kT the thermostat left, 1/N^(1/2) off; at kT = 1 the figures sit 0.6 % below the seed's and do not move "
         "from N = 256 to 4096 (drivers/python/dense_md.py)"),
        ("dense_md_nvt", "the same with a Nose-Hoover bath at kT = 1 throughout (8)",
         f"PV/(N eps) {g(nvt['pv_over_n_eps'], 4)} ± {g(nvt['pv_over_n_eps_err'], 2)}, E/(N eps) {g(nvt['e_over_n_eps'], 4)} ± "
         f"{g(nvt['e_over_n_eps_err'], 2)}, at kT {g(nvt['atom_kT'], 4)} ± {g(nvt['atom_kT_err'], 2)}",
         "5.04 and 1.44 at kT = 1",
         f"the seed's figures at the seed's state (-spam_ref_<figure>_state atom_kT=1 checks it; dense_md's are flagged): PV/N "
         f"{g(100 * (nvt['pv_over_n_eps'] / 5.04 - 1), 2)} %, E/N {g(100 * (nvt['e_over_n_eps'] / 1.44 - 1), 2)} % from the seed's"),
        ("hybrid_periodic", "a strip of atoms (phi = w) inside a viscous, conducting smoothed-particle gas, periodic, equal masses (10)",
         f"{run(F, 'hybrid_periodic', 'energy_drift_rel', 'energy drift')}; {run(F, 'hybrid_periodic', 'momentum_max', 'momentum')}; "
         f"the atoms' kinetic energy decays at {g(hyb['atom_kinetic_decay_rate'], 2)} per unit time",
         "E conserved; the atoms' kinetic energy drains into the continuum",
         "the seed's unphysical feature, measured: the atoms have no internal energy to hold what the continuum's viscosity takes"),
        ("binary_md", "a binary MD mixture by options alone: atoms and a user-named species argon (mass 2, own quartic sigmas), "
         "12 x 12 square lattice, RK4 dt = 0.001 (2, 10)",
         f"{run(F, 'binary_md', 'energy_drift_rel', 'energy drift')}; {run(F, 'binary_md', 'momentum_max', 'momentum')}; "
         f"private kT {g(F['binary_md']['figures']['atom_private_kT'], 3)} against kinetic {g(F['binary_md']['figures']['atom_kinetic_kT'], 3)}",
         "E and momentum conserved; section 10's private kT = the kinetic one",
         "swapping the species' labels gives the same state bit for bit (ctest types_binary_md_swap)"),
        ("hybrid_couette", "the Couette channel with four rows of atoms (phi = 5 w) across the middle, RK4 dt = 0.025 (6.2, 10)",
         f"{run(F, 'hybrid_couette', 'wall_momentum_transfer', 'wall momentum transfer')} ± {g(F['hybrid_couette']['figures']['wall_momentum_transfer_err'], 2)}, "
         f"Irving-Kirkwood {g(F['hybrid_couette']['figures']['ik_momentum_transfer'])} ± {g(F['hybrid_couette']['figures']['ik_momentum_transfer_err'], 2)}; "
         f"flux jump at the interfaces {g(F['hybrid_couette']['figures']['momentum_flux_jump_rel'], 2)} ± {g(F['hybrid_couette']['figures']['momentum_flux_jump_rel_err'], 2)}; "
         f"atoms' kT {g(F['hybrid_couette']['figures']['atom_kinetic_kT'], 2)}",
         "continuous fluxes; all-SPAM 1.22 (`couette.opts`)",
         "the seed's coupling: the atoms feel the smoothed particles' positions, never their temperature, so the strip cools "
         "and shears like a soft solid (drivers/python/hybrid_channel.py)"),
        ("hybrid_heatflow", "the heat-flow channel with the same strip (6.2, 10)",
         f"heat flux {g(F['hybrid_heatflow']['figures']['heat_flux'], 2)}; atoms' kT {g(F['hybrid_heatflow']['figures']['atom_kinetic_kT'], 2)}",
         "continuous fluxes; all-SPAM 0.108 (`heatflow.opts`)",
         "the strip freezes (kT ~ 1e-6) and passes almost no heat: continuity holds only because the flux is nearly zero"),
        ("md_couette", "the Couette channel all MD: every bulk site an atom, a stiff atom:wall quartic, Nose-Hoover baths in a slab "
         "at each wall (region frame, ramped edges), RK4 dt = 0.0075",
         f"{run(F, 'md_couette', 'wall_momentum_transfer', 'wall momentum transfer')} ± {g(F['md_couette']['figures']['wall_momentum_transfer_err'], 2)}, "
         f"Irving-Kirkwood {g(F['md_couette']['figures']['ik_momentum_transfer'])} ± {g(F['md_couette']['figures']['ik_momentum_transfer_err'], 2)}; "
         f"{run(F, 'md_couette', 'energy_accounting_error_rel', 'energy accounting')}",
         "all-SPAM 1.22",
         "the same atoms do shear between baths; they slip at the walls (vx ~ ±0.35 beside walls at ±0.5)"),
        ("md_heatflow", "the heat-flow channel all MD, baths at kT 1.05 and 0.95",
         f"Irving-Kirkwood heat flow {g(F['md_heatflow']['figures']['ik_heat_flow'], 2)} ± {g(F['md_heatflow']['figures']['ik_heat_flow_err'], 2)}; "
         f"{run(F, 'md_heatflow', 'energy_accounting_error_rel', 'energy accounting')}",
         "all-SPAM 0.109 (x width)",
         "the atoms conduct (2.5 times the continuum's flow): the hybrid strip's freeze is the coupling's doing"),
        ("tait_wave", "standing sound wave in a Tait liquid (c0 = 10), 1D lattice of 128, Lucy h = 2.5, RK4",
         f"{run(F, 'tait_wave', 'energy_drift_rel', 'energy drift')}; omega/k against SPH's discrete dispersion: `ctest -R sound_wave`",
         "sqrt(dP/drho) = 10", ""),
        ("shocktube", "Sod's shock tube, gamma = 1.4, two mirrored tubes in a periodic 1D box, 400 + 50 particles, Lucy h = 0.05, "
         "Monaghan viscosity, RK4 to t = 0.2 (not in the seed)",
         f"{run(F, 'shocktube', 'energy_drift_rel', 'energy drift')}; the L1 errors against the exact solution: `drivers/python/shocktube.py`",
         "exact Riemann solution (Toro)", ""),
    ]


def table():
    E = json.loads((ROOT / "share" / "reference" / "ensembles.json").read_text())
    F = {p.stem: json.loads(p.read_text()) for p in sorted((ROOT / "tests" / "c" / "regression" / "full").glob("*.json"))}
    K = E["members"]
    lines = [BEGIN,
             f"Ensemble figures are the mean over {K} independent starts ± the standard error from their scatter (`-spam_ensemble {K}`, "
             "`drivers/python/ensembles.py`); the within-run error in brackets is what one run's own error bar claims for the same mean.",
             "", "| scene file | what (seed section) | spam | the seed / theory | why they differ |", "|---|---|---|---|---|"]
    for scene, what, spam, seed, why in rows(E, F):
        lines.append(f"| `{scene}.opts` | {what} | {spam} | {seed} | {why} |")
    lines.append(END)
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--write", action="store_true", help="replace the table in README.md")
    p.add_argument("--check", action="store_true", help="exit 1 if README.md's table is not this one")
    a = p.parse_args()
    new = table()
    if not (a.write or a.check):
        sys.stdout.write(new)
        return 0
    text = README.read_text()
    if BEGIN not in text or END not in text:
        print(f"README.md has no scene table markers ({BEGIN} ... {END})", file=sys.stderr)
        return 1
    i, j = text.index(BEGIN), text.index(END) + len(END) + 1
    if a.check:
        if text[i:j] != new:
            print("README.md's scene table differs from the figures: run share/tools/scene_table.py --write", file=sys.stderr)
            return 1
        return 0
    README.write_text(text[:i] + new + text[j:])
    return 0


if __name__ == "__main__":
    sys.exit(main())
