#!/usr/bin/env python3
"""binary_md: a binary MD mixture made of options only (particle types as data, issue 14).

share/scenes/binary_md.opts: a periodic 12 x 12 square lattice whose rows 4 <= y < 8 are a user-named species,
argon (-spam_types fluid,atom,wall,argon, class atom, mass 2), the rest the built-in atoms (mass 1); every pair
interacts by phi = 100 eps (1 - (r/sigma)^2)^4 with sigma 1 (atom:atom), 1.1 (atom:argon) and 1.2 (argon:argon),
each pair's potential an instance of its own (-spam_potential_atom:argon quartic ...). Random velocities with
K = N kT, kT = 1; Newtonian, RK4 dt = 0.001. The same run with the species' labels swapped (the heavy, large ones
named atom, the others a user-named xenon) must give the same state bit for bit: the names carry no physics.

Full: 20,000 steps (t = 20). --quick: 2,000.

Figures and bands:
  energy_drift_rel        max |E(t) - E(0)| / E(0)          <= 1e-8 (2.0e-9 over the quick run)
  momentum_max            max |P(t)|                        <= 1e-12
  swap_max_diff           max |x_A - x_B| + |v_A - v_B| over the particles, the run against its label swap: 0
  atom_private_kT         the mean private kT (section 10) beside atom_kinetic_kT: reported
  pv_over_n_eps, e_over_n_eps                               the mixture's pressure and energy: reported

Picture (OUT/binary_md.png): the final state coloured by species, and each species' kinetic temperature.

    /usr/bin/python3 drivers/python/binary_md.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver

SWAP = {"spam_types": "fluid,atom,wall,argon,xenon", "spam_type_xenon_class": "atom", "spam_mass_atom": 2,
        "spam_lattice_type": "xenon", "spam_lattice_strip_type": "atom",
        "spam_potential_atom:atom": "quartic", "spam_potential_atom:atom_sigma": 1.2,
        "spam_potential_xenon:atom": "quartic", "spam_potential_xenon:atom_sigma": 1.1}


def main():
    d = Driver("binary_md", __doc__)
    steps = 2000 if d.quick else 20000
    runs = {}
    for label, extra in (("named", {}), ("swapped", SWAP)):
        with d.simulation("binary_md", {"ts_max_steps": steps, **extra}, label=label) as sim:
            s = d.run(sim, label=label)
            runs[label] = (s, d.particles(sim, "positions", "velocities", "types"))
    s, parts = runs["named"]
    d.figure("energy_drift_rel", s, band=(None, 1e-8), label="named")
    d.figure("momentum_max", s, band=(None, 1e-12), label="named")
    diff = None
    if d.rank == 0:
        a, b = runs["named"][1], runs["swapped"][1]
        diff = float(max(np.abs(a["positions"] - b["positions"]).max(), np.abs(a["velocities"] - b["velocities"]).max()))
    d.figure("swap_max_diff", value=diff, band=(None, 0.0), note="the state with the species' labels swapped")
    f = s["figures"]
    if "atom_private_kT" in f:
        d.figure("atom_private_kT", s, label="named", note=f"atom_kinetic_kT = {f.get('atom_kinetic_kT', float('nan')):.4g}")
    for name in ("atom_kinetic_kT", "pv_over_n_eps", "e_over_n_eps"):
        d.figure(name, s, label="named")
    if d.rank == 0:
        picture(d, parts)
    return d.finish()


def picture(d, parts):
    plt = d.pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.8))
    xy, ty, v = np.mod(parts["positions"], 12.0), parts["types"], parts["velocities"]
    mass = np.where(ty == 3, 2.0, 1.0)
    for k, (name, c) in ((1, ("atom (m = 1, sigma = 1)", "tab:blue")), (3, ("argon (m = 2, sigma = 1.2)", "tab:red"))):
        sel = ty == k
        a1.scatter(xy[sel, 0], xy[sel, 1], s=30 if k == 3 else 14, color=c, label=name)
    a1.set_aspect("equal")
    a1.set_xlim(0, 12)
    a1.set_ylim(0, 12)
    a1.legend(fontsize=8, loc="upper right")
    a1.set_title("final state by species")
    kT = [float((mass[ty == k, None] * v[ty == k] ** 2).sum() / (2 * max((ty == k).sum(), 1))) for k in (1, 3)]
    a2.bar(["atom", "argon"], kT, color=["tab:blue", "tab:red"])
    a2.set_ylabel("final kinetic kT per species")
    a2.set_title("kinetic kT per species at the end (one instant: it fluctuates)")
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
