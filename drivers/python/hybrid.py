#!/usr/bin/env python3
"""hybrid: the seed's prototypical hybrid of atoms and smoothed particles (section 10).

share/scenes/hybrid_periodic.opts: a periodic 16 x 16 square lattice whose rows 6 <= y < 10 are atoms (phi = w, the
Lucy weight function of range h = 1.5) inside a viscous, conducting ideal gas (eta = kappa = 0.1), one mass, no net
momentum. Pairs with an atom interact by the potential, the others by the continuum equations; E = sum m v^2/2 +
sum_fluid m e + sum phi is a constant of the motion. The atoms' kinetic energy is dissipated into the continuum's
internal energy (the seed's "main nonphysical feature"): atom_kinetic_decay_rate is the slope of a least-squares
fit of -ln K_atoms against t over the run.

Full: 10^4 RK4 steps of dt = 0.02. --quick: 2,000 steps.

Figures and bands:
  energy_drift_rel          max |E(t) - E(0)| / E(0)     <= 1e-8
  momentum_max              max |P(t)|                   <= 1e-12
  atom_kinetic_decay_rate   fitted rate of K_atoms       > 0 (0.018 over the full run, 0.031 over the quick one: the
                                                         decay slows as the atoms cool)
  atom_kinetic_final / atom_kinetic_initial              reported
  atom_private_kT           the atoms' mean private kT (section 10, about the local smoothed velocity) from t = 10
                            on, beside atom_kinetic_kT = sum m v^2 / (d N): the two agree within their errors
  pressure_atoms            the atoms' virial pressure (their private volumes), beside pressure_fluid, the
                            continuum's volume-weighted pressure: reported (the subsystem pressures)

Picture (OUT/hybrid.png): the atoms' kinetic energy and the continuum's internal energy against time; the final
state coloured by type.

    /usr/bin/python3 drivers/python/hybrid.py [--quick] [--out DIR] [--gallery]
"""
import sys

import numpy as np

from _common import Driver


def main():
    d = Driver("hybrid", __doc__)
    steps = 2000 if d.quick else 10000
    with d.simulation("hybrid_periodic", {"ts_max_steps": steps}, label="hybrid_periodic") as sim:
        s = d.run(sim, label="hybrid_periodic")
        parts = d.particles(sim, "positions", "types")
    d.figure("energy_drift_rel", s, band=(None, 1e-8))
    d.figure("momentum_max", s, band=(None, 1e-12))
    d.figure("atom_kinetic_decay_rate", s, band=(1e-3, None))
    d.figure("atom_kinetic_initial", s)
    d.figure("atom_kinetic_final", s)
    f = s["figures"]
    for a, b in (("atom_private_kT", "atom_kinetic_kT"), ("pressure_atoms", "pressure_fluid")):
        if a in f and b in f:
            both = np.hypot(f.get(a + "_err", 0.0), f.get(b + "_err", 0.0))
            d.figure(a, s, note=f"{b} = {f[b]:.4g} +- {f.get(b + '_err', 0.0):.2g}; difference {f[a] - f[b]:.3g} +- {both:.2g}")
            d.figure(b, s)
    if d.rank == 0:
        picture(d, s, parts)
    return d.finish()


def picture(d, s, parts):
    plt = d.pyplot()
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(17, 4.8))
    ser = s.get("atom_series", {})
    t = np.array(ser.get("t", []))
    a1.plot(t, ser.get("atom_kinetic", []), label="atoms' kinetic energy")
    u = np.array(ser.get("internal", []))
    a1b = a1.twinx()
    a1b.plot(t, u, color="tab:orange", label="continuum's internal energy")
    a1.set_xlabel("t")
    a1.set_ylabel("K atoms")
    a1b.set_ylabel("internal energy", color="tab:orange")
    rate = s["figures"].get("atom_kinetic_decay_rate")
    a1.set_title(f"atom_kinetic_decay_rate = {rate:.3g}" if rate is not None else "")
    a1.legend(loc="upper right", fontsize=8)
    xy, ty = parts["positions"], parts["types"]
    box = 16.0
    xy = np.mod(xy, box)
    for k, (name, c) in enumerate((("smoothed particle", "tab:blue"), ("atom", "tab:red"))):
        sel = ty == k
        a2.scatter(xy[sel, 0], xy[sel, 1], s=14, color=c, label=name)
    a2.set_aspect("equal")
    a2.set_xlim(0, box)
    a2.set_ylim(0, box)
    a2.legend(fontsize=8, loc="upper right")
    a2.set_title("final state by type")
    prof = s.get("private_profiles")
    if prof:  # section 10's private kT and density across the strip, averaged from t = 10 on
        y = np.array(prof["y"], dtype=float)
        a3.plot(y, np.array(prof["kT"], dtype=float), "o-", label="private kT")
        a3.set_xlabel("y")
        a3.set_ylabel("private kT")
        a3b = a3.twinx()
        a3b.plot(y, np.array(prof["rho"], dtype=float), "s--", color="tab:green", label="private density")
        a3b.set_ylabel("private density", color="tab:green")
        a3.axvspan(6, 10, color="tab:red", alpha=0.1, label="atoms")
        a3.legend(loc="upper left", fontsize=8)
        a3.set_title("private kT and density across the strip")
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
