#!/usr/bin/env python3
"""hybrid_channel: the channel scenes with an atomistic strip across the middle, their Irving-Kirkwood fluxes and
the continuity of those fluxes across the two interfaces (issue 14; seed sections 6.2 and 10).

share/scenes/hybrid_couette.opts and hybrid_heatflow.opts: the couette and heatflow channels (width 24, walls 15
apart, 240 bulk particles, Lucy h = 2, ideal gas, eta = kappa = 1) whose bulk sites with 4.5 <= y < 10.5 are atoms
of the same mass (phi = 5 w, the continuum's range), RK4 dt = 0.025. Each flow runs three ways on the same
geometry, planes and step:
  spam    all smoothed particles (the base scene with the same planes)
  hybrid  the strip of atoms
  md      every bulk particle an atom: share/scenes/md_couette.opts and md_heatflow.opts (which state the
          choices), options only; the thermostat grew what a channel needs (several slabs, each its own bath
          with its own kT, -spam_thermostat_frame region, -spam_thermostat_ramp). Atoms interact by the hybrid strip's
          phi = 5 w; atom:wall pairs by their own quartic (eps 0.3, sigma 1) on wall rows of 24 one unit apart,
          a barrier of 19 kT that holds the atoms and a corrugation that grips them (the one potential every
          md pair got before, phi = 5 w on rows of 288, released its energy at the start, kT ~ 4 within t = 1,
          and the atoms left through the walls within ~100 steps). The walls are rigid prescribed lattices: an
          atom's collision with them is elastic in the wall's frame, so they move momentum but no heat, and
          their temperatures reach the atoms only through Nose-Hoover baths on the atoms of a slab at each wall
          (-1 <= y < 2 and 13 <= y < 16; kT 1, or 1.05 and 0.95 in the heat flow; tau 0.5), with velocities
          relative to each slab's mean (so the baths move no momentum: the walls take it all) and a friction
          fading in over one unit inside the slab's edges (a step makes RK4's energy balance first order in
          dt). RK4 dt = 0.0075 (the atom:wall quartic is the stiffest pair) over the same time spans. The walls'
          heat_flux is zero by construction; the heat flows from bath to bath and ik_heat_flow measures it.
The IK fluxes (monitor/fluxes.c) on 15 planes y = 0.5, 1.5, ..., 14.5, two of them the interfaces: pair forces and
powers of the pairs straddling each plane plus the kinetic part of its unit slab, time-averaged from
-spam_average_after with errors from their autocorrelation times.

Figures and bands:
  spam runs: the IK momentum transfer (sigma_xy x width) minus the walls', in combined errors      |.| <= 3
             the IK heat flow (q x width) minus the walls' heat flux, in combined errors           |.| <= 3
             (--quick: 4 errors, and for the heat flow 5% more, still settling at t = 100)
  hybrid:    momentum_flux_jump_rel (Couette), the jump of sigma_xy at the interface planes against
             the planes' mean, relative                                                             |.| <= max(3 err, 0.05)
             heat_flux_jump_over_spam (heat flow): the largest |q_interface - q_mean| over the
             all-SPAM heat flux per width (the hybrid's own mean is nearly zero, see below)          <= 0.05
             (full run only)
             momentum_balance_error <= 1e-9; energy_accounting_error_rel <= 1e-5
  md runs:   unstable = 0 (every atom held); energy_accounting_error_rel (the bulk with the baths' reservoir
             against the walls' work) <= 1e-5; momentum_balance_error <= 1e-9; Couette: the IK momentum
             transfer minus the walls', in combined errors                                           |.| <= 3 (4)
  reported:  the hybrid's and the md run's momentum transfer and heat flow beside the all-SPAM ones,
             the atoms' and the fluid's kT in the strip and beside it
What the seed's coupling gives (stated, not hidden): the atoms feel the smoothed particles' positions only, never
their temperature, so their thermal motion drains into the continuum's internal energy with no way back; the strip
cools to kT ~ 1e-2 under shear and ~ 1e-6 without (a soft solid), its Couette shear stress is a third of the
continuum's, and it passes almost no heat: flux continuity holds because energy and momentum are conserved pair by
pair, not because the strip transports like the fluid. The all-MD runs (full: t = 800 and 600) are a fluid at kT
0.98 (Couette) and 0.93 (heat flow) between the baths that transports both: momentum transfer 0.89 +- 0.07 (IK
0.87 +- 0.06), 0.68 of the all-SPAM 1.32 (the atoms slip at the walls: vx ~ -+0.35 beside walls at -+0.5), and a
heat flow of 0.27 +- 0.11 from bath to bath, 2.5 times the continuum's 0.109; energy balanced to 8e-6, momentum
to 5e-11. So the hybrid's starved strip is the coupling's doing, not the atoms': on their own, between baths, the
same atoms conduct and shear.

Full: Couette 32,000 steps (t = 800), heat flow 24,000 (t = 600), averages from t = 200. --quick: 4,000 steps each,
averages from t = 40.

Picture (OUT/hybrid_channel.png): for each flow, the final state coloured by type, the vx and kT profiles by type
across the interfaces, and the flux profiles of the three runs with their errors.

    /usr/bin/python3 drivers/python/hybrid_channel.py [--quick] [--out DIR] [--gallery]
"""
import math
import sys

import numpy as np

from _common import Driver

FLOWS = {"couette": ("sigma_xy", "wall_momentum_transfer", "ik_momentum_transfer"),
         "heatflow": ("heat_flux", "heat_flux", "ik_heat_flow")}
PLANES = {"spam_flux_planes": 15, "spam_flux_interfaces": "4.5,10.5", "spam_flux_every": 20, "ts_dt": 0.025}
DT, DT_MD = 0.025, 0.0075  # the md scenes' step (share/scenes/md_*.opts): the atom:wall quartic is the stiffest pair


def main():
    d = Driver("hybrid_channel", __doc__)
    steps = {"couette": 4000 if d.quick else 32000, "heatflow": 4000 if d.quick else 24000}
    after = 40 if d.quick else 200
    nsig = 4 if d.quick else 3
    runs, parts = {}, {}
    for flow in FLOWS:
        common = {"ts_max_steps": steps[flow], "spam_average_after": after}
        md_steps = int(round(steps[flow] * DT / DT_MD))  # the same time span
        variants = {"spam": (flow, {**PLANES, **common}),
                    "hybrid": (f"hybrid_{flow}", common),
                    "md": (f"md_{flow}", {**common, "ts_max_steps": md_steps, "spam_flux_every": int(round(20 * DT / DT_MD))})}
        for kind, (scene, opts) in variants.items():
            label = f"{flow}_{kind}"
            with d.simulation(scene, opts, label=label) as sim:
                runs[label] = d.run(sim, label=label)
                if kind == "hybrid":
                    parts[flow] = d.particles(sim, "positions", "types")
        report(d, flow, runs, nsig)
    if d.rank == 0:
        picture(d, runs, parts)
    return d.finish()


def fig(s, name):
    v = s["figures"].get(name)
    return float("nan") if v is None or isinstance(v, (list, str)) else float(v)


def report(d, flow, runs, nsig):
    q, wall_name, ik_name = FLOWS[flow]
    sp, hy, md = (runs[f"{flow}_{k}"] for k in ("spam", "hybrid", "md"))
    # the all-SPAM run: the IK flux on the planes against the walls' own figure, in combined errors
    w, we, ik, ike = fig(sp, wall_name), fig(sp, wall_name + "_err"), fig(sp, ik_name), fig(sp, ik_name + "_err")
    # a quick run's heat flow is still settling (t = 100 against a conduction time ~ 15^2 / kappa): 5% more allowed
    slack = 0.05 * abs(w) if d.quick and flow == "heatflow" else 0.0
    d.figure(f"{flow}_spam_ik_minus_wall_in_errors", value=(abs(ik - w) - slack) / math.hypot(we, ike), band=(None, nsig),
             note=f"(|{ik_name} - {wall_name}|{' - 5%' if slack else ''}) / combined error: {ik:.4g} +- {ike:.2g} against {w:.4g} +- {we:.2g}")
    for kind, s in (("spam", sp), ("hybrid", hy), ("md", md)):
        unstable = fig(s, "unstable") == 1
        d.figure(f"{flow}_{kind}_{wall_name}", s, value=fig(s, wall_name), label=None,
                 note="the run stopped as unstable: " + str(s["figures"].get("unstable_why")) if unstable else "")
        d.figure(f"{flow}_{kind}_{ik_name}", value=fig(s, ik_name))
        d.figure(f"{flow}_{kind}_{ik_name}_err", value=fig(s, ik_name + "_err"))
    # the all-MD run: it holds (no escapes), balances energy with the thermostats' reservoirs and momentum with the
    # walls, and (Couette) its IK momentum flux between the baths is the walls' transfer
    d.figure(f"{flow}_md_unstable", value=fig(md, "unstable"), band=(None, 0), note="0: the walls held every atom to the end; 1: the run stopped as unstable")
    d.figure(f"{flow}_md_energy_accounting_error_rel", value=fig(md, "energy_accounting_error_rel"), band=(None, 1e-5),
             note="bulk + thermostat reservoirs against the walls' work")
    d.figure(f"{flow}_md_momentum_balance_error", value=fig(md, "momentum_balance_error"), band=(None, 1e-9),
             note="the thermostats act on velocities relative to their slab's mean: they move no momentum")
    if flow == "couette":
        w, we, ik, ike = fig(md, wall_name), fig(md, wall_name + "_err"), fig(md, ik_name), fig(md, ik_name + "_err")
        d.figure("couette_md_ik_minus_wall_in_errors", value=abs(ik - w) / math.hypot(we, ike), band=(None, nsig),
                 note=f"|{ik_name} - {wall_name}| / combined error: {ik:.4g} +- {ike:.2g} against {w:.4g} +- {we:.2g}")
        d.figure("couette_md_over_spam_momentum_transfer", value=w / fig(sp, wall_name),
                 note="the atoms' viscosity against the continuum's eta = 1 (slip at the walls in both)")
    else:
        d.figure("heatflow_md_over_spam_heat_flow", value=fig(md, ik_name) / fig(sp, ik_name),
                 note=f"IK heat flow {fig(md, ik_name):.3g} +- {fig(md, ik_name + '_err'):.2g} (baths 1.05 / 0.95) against the all-SPAM {fig(sp, ik_name):.3g}")
    kTm = listfig(md, "slab_kT_atom")
    d.figure(f"{flow}_md_atom_kT_mid", value=float(np.nanmean(kTm[3:12])) if kTm.size else float("nan"),
             note="the atoms' kT between the baths (slabs 3 <= y < 12)")
    # the hybrid's continuity across the interfaces, and its balances
    if flow == "couette":
        j, je = fig(hy, "momentum_flux_jump_rel"), fig(hy, "momentum_flux_jump_rel_err")
        B = max(3 * je, 0.05) if math.isfinite(je) else 0.05
        d.figure("couette_hybrid_momentum_flux_jump_rel", value=j, band=(-B, B), note=f"err {je:.2g}; band max(3 err, 5%)")
        d.figure("couette_hybrid_momentum_flux_jump_rel_err", value=je)
    else:
        prof = np.array(hy["figures"].get("heat_flux_profile") or [np.nan], dtype=float)
        y = np.array(hy["figures"].get("flux_profile_y") or [np.nan], dtype=float)
        ref = abs(fig(sp, "ik_heat_flux_mean"))
        iface = [int(np.argmin(np.abs(y - yi))) for yi in (4.5, 10.5)]
        jump = max(abs(prof[k] - prof.mean()) for k in iface) / ref if ref > 0 else float("nan")
        d.figure("heatflow_hybrid_heat_flux_jump_over_spam", value=jump, band=None if d.quick else (None, 0.05),
                 note="max |q(interface plane) - mean q| over the all-SPAM q (the hybrid's own mean is nearly zero)"
                      + ("; checked in the full run only: at t = 100 the strip is still freezing" if d.quick else ""))
        d.figure("heatflow_hybrid_heat_flux_jump_rel", value=fig(hy, "heat_flux_jump_rel"))
        d.figure("heatflow_hybrid_heat_flux_jump_rel_err", value=fig(hy, "heat_flux_jump_rel_err"))
        d.figure("heatflow_hybrid_over_spam_heat_flow", value=fig(hy, "ik_heat_flow") / fig(sp, "ik_heat_flow"))
    d.figure(f"{flow}_hybrid_momentum_balance_error", value=fig(hy, "momentum_balance_error"), band=(None, 1e-9))
    d.figure(f"{flow}_hybrid_energy_accounting_error_rel", value=fig(hy, "energy_accounting_error_rel"), band=(None, 1e-5))
    kTa = np.array([np.nan if v is None else v for v in hy["figures"].get("slab_kT_atom", [])], dtype=float)
    kTf = np.array([np.nan if v is None else v for v in hy["figures"].get("slab_kT_fluid", [])], dtype=float)
    d.figure(f"{flow}_hybrid_atom_kT_strip_mean", value=float(np.nanmean(kTa[5:10])) if kTa.size else float("nan"))
    d.figure(f"{flow}_hybrid_fluid_kT_beside_strip", value=float(np.nanmean(np.r_[kTf[1:4], kTf[11:14]])) if kTf.size else float("nan"))


def listfig(s, name):
    return np.array([np.nan if v is None else v for v in (s["figures"].get(name) or [])], dtype=float)


def picture(d, runs, parts):
    plt = d.pyplot()
    fig, axes = plt.subplots(2, 4, figsize=(19, 8.5))
    colours = {"spam": "tab:blue", "hybrid": "tab:red", "md": "tab:green"}
    for row, flow in enumerate(FLOWS):
        q = FLOWS[flow][0]
        hy = runs[f"{flow}_hybrid"]
        a0, a1, a2, a3 = axes[row]
        p = parts.get(flow)
        if p is not None:
            xy, ty = p["positions"], p["types"]
            for k, (name, c) in enumerate((("smoothed particle", "tab:blue"), ("atom", "tab:red"), ("wall", "k"))):
                sel = ty == k
                a0.scatter(np.mod(xy[sel, 0], 24.0), xy[sel, 1], s=6 if k == 2 else 14, color=c, label=name)
        a0.set_aspect("equal")
        a0.set_xlim(0, 24)
        a0.set_title(f"hybrid {flow}: final state by type")
        a0.legend(fontsize=7, loc="upper right")
        y = listfig(hy, "flux_profile_y")
        for t, c in (("fluid", "tab:blue"), ("atom", "tab:red")):
            a1.plot(listfig(hy, f"slab_vx_{t}"), y, "o-", color=c, label=f"hybrid {t}")
            a2.semilogx(listfig(hy, f"slab_kT_{t}"), y, "o-", color=c, label=f"hybrid {t}")
        for kind in ("spam", "md"):
            s = runs[f"{flow}_{kind}"]
            t = "fluid" if kind == "spam" else "atom"
            a1.plot(listfig(s, f"slab_vx_{t}"), listfig(s, "flux_profile_y"), "--", color=colours[kind], alpha=0.6, label=f"all {kind}")
            a2.semilogx(listfig(s, f"slab_kT_{t}"), listfig(s, "flux_profile_y"), "--", color=colours[kind], alpha=0.6, label=f"all {kind}")
        for kind in ("spam", "hybrid", "md"):
            s = runs[f"{flow}_{kind}"]
            v, e = listfig(s, f"{q}_profile"), listfig(s, f"{q}_profile_err")
            if v.size:
                a3.errorbar(v, listfig(s, "flux_profile_y"), xerr=e, fmt="o-", ms=3, color=colours[kind], label=kind)
        for ax in (a1, a2, a3):
            for yi in (4.5, 10.5):
                ax.axhline(yi, color="grey", lw=0.8, ls=":")
            ax.set_ylabel("y")
            ax.set_ylim(0, 15)
            ax.legend(fontsize=7)
        a1.set_xlabel("vx (slab mean)")
        a2.set_xlabel("kT (fluid: EOS; atoms: m c^2 / d)")
        a3.set_xlabel(f"IK {q}")
        a1.set_title("velocity across the interfaces (dotted)")
        a2.set_title("temperature across the interfaces")
        a3.set_title(f"IK {q} on the planes")
    fig.tight_layout()
    d.save(fig)


if __name__ == "__main__":
    sys.exit(main())
