#!/usr/bin/python3
"""The "Measured figures" tables of bench/README.md, from a run's JSON (bench/results/bench.json).

    /usr/bin/python3 bench/report.py [bench/results/bench.json]                   # print the tables
    /usr/bin/python3 bench/report.py --update-readme [bench/results/bench.json]   # into bench/README.md

Every number in the tables is read from the JSON; nothing here is measured or typed in.
"""
import json
import sys


def g(v, digits=3):
    return "-" if v is None else f"{v:.{digits}g}"


def pct(v):
    return "-" if v is None else f"{100 * v:.1f}%"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def main(path):
    d = json.load(open(path))
    S, T, m = d["summary"], d["targets"], d["machine"]
    print(f"Run of {d['date']} on commit {d['git']['commit'][:7]}{' (dirty)' if d['git']['dirty'] else ''}, "
          f"{m['cores']} cores ({m['cpu']}), load average {m['loadavg_start'][0]:.1f} at the start and "
          f"{m['loadavg_end'][0]:.1f} at the end; {d['config']['repeats']} repeats, fastest shown "
          f"(medians in the JSON). Total {d['elapsed_seconds']:.0f} s.\n")

    print("Throughput, particle evaluations per second (spam: particle-RHS evaluations, RK4, 4 per step; "
          "LAMMPS: particle-force evaluations, 1 per step):\n")
    rows = []
    for s in S:
        rows.append([s["N"], g(s["spam_1"]["rate"]), g(s["lammps_1"]["rate"]), f"**{s['ratio_spam_over_lammps_1']:.2f}**",
                     f"{s['ratio_spam_over_lammps_1_median']:.2f}", f"{s['ratio_spam_over_lammps_1_per_cpu_second']:.2f}",
                     g(s["spam_2"]["rate"]), g(s["lammps_2"]["rate"]), f"{s['ratio_spam_over_lammps_2']:.2f}",
                     f"{pct(s['spam_2']['cpu_share_of_wall'])} / {pct(s['lammps_2']['cpu_share_of_wall'])}"])
    print(table(["N", "spam 1 rank", "LAMMPS 1 rank", "**ratio 1 rank**", "ratio of medians", "ratio per CPU s",
                 "spam 2 ranks", "LAMMPS 2 ranks", "ratio 2 ranks", "CPU share, 2-rank runs (spam / LAMMPS)"], rows))

    print("\nspam per step, memory and parallel efficiency (efficiency = rate(2 ranks) / (2 rate(1 rank))):\n")
    rows = []
    for s in S:
        a, b, l1, l2 = s["spam_1"], s["spam_2"], s["lammps_1"], s["lammps_2"]
        rows.append([s["N"], g(a["seconds_per_step"]), g(a["pair_evals_per_second"]), g(a["pairs_per_particle_per_rhs"]),
                     f"{a['peak_rss_bytes_max_rank'] / 2**20:.0f} / {b['peak_rss_bytes_max_rank'] / 2**20:.0f}",
                     f"{a['bytes_per_particle']:.0f}",
                     f"{l1['peak_rss_bytes_max_rank'] / 2**20:.0f} / {l2['peak_rss_bytes_max_rank'] / 2**20:.0f}",
                     f"**{s['parallel_efficiency_spam']:.2f}** / {s['parallel_efficiency_spam_median']:.2f} / {s['parallel_efficiency_spam_per_cpu_second']:.2f}",
                     f"{s['parallel_efficiency_lammps']:.2f} / {s['parallel_efficiency_lammps_median']:.2f} / {s['parallel_efficiency_lammps_per_cpu_second']:.2f}"])
    print(table(["N", "s per RK4 step (1 rank)", "pair evaluations / s (1 rank)", "pairs per particle per RHS",
                 "peak RSS per rank, 1 / 2 ranks (MiB)", "bytes per particle (1 rank)", "LAMMPS RSS per rank 1 / 2 (MiB)",
                 "parallel eff. spam (fastest / medians / per CPU s)", "parallel eff. LAMMPS (same)"], rows))

    events = ["SpamPass1Density", "SpamPass3Rates", "SpamGhostRefresh", "SpamNbrBuild", "SpamMigrate", "SpamHaloBuild",
              "SpamObserve", "RHSOther", "StepOther"]
    print("\nspam time shares (fastest runs; share of the timed wall time, max over ranks):\n")
    rows = [[s["N"], r] + [pct(s[f"spam_{r}"]["shares"].get(e)) for e in events] for s in S for r in (1, 2)]
    print(table(["N", "ranks"] + [e.replace("Spam", "") for e in events], rows))

    lev = ["Pair", "Neigh", "Comm", "Modify", "Other"]
    print("\nLAMMPS time shares (its timing table, fastest runs):\n")
    rows = [[s["N"], r] + [pct(s[f"lammps_{r}"]["shares"].get(e)) for e in lev] for s in S for r in (1, 2)]
    print(table(["N", "ranks"] + lev, rows))

    ins = d.get("instructions")
    if ins:
        print(f"\nInstruction counts under callgrind (N = {ins['N']} requested):\n")
        rows = []
        for code in ("spam", "lammps"):
            one, two = ins[code]["1"], ins[code]["2"]
            rows.append([code, f"{one['Ir_compute_per_particle_evaluation']:.0f}", f"{two['Ir_compute_per_particle_evaluation']:.0f}",
                         f"{two.get('instruction_parallel_efficiency', float('nan')):.3f}",
                         f"{two['Ir_compute_per_particle_evaluation'] / one['Ir_compute_per_particle_evaluation']:.3f}"])
        print(table(["code", "instructions per particle evaluation, 1 rank", "2 ranks, outside MPI",
                     "instruction-based parallel efficiency", "work inflation on 2 ranks"], rows))

    wp = d.get("work_precision")
    if wp:
        print(f"\nWork precision (N = {wp[0]['N']}, 1 rank, t = 100):\n")
        rows = [[f"{r['code']} {r['variant']}", r["dt"], f"{r['wall_seconds']:.2f}", f"{r['energy_error_final_rel']:.2e}",
                 f"{r['energy_error_max_rel']:.2e}"] for r in sorted(wp, key=lambda r: (r["code"], r["variant"], -r["dt"]))]
        print(table(["code", "dt", "wall s", "abs(E(100) - E(0)) / E(0)", "max over the run"], rows))
        print("\nAt equal energy error (spam's wall time interpolated log-log on its curve):\n")
        for pair, points in T.get("work_precision_equal_error", {}).items():
            for p in points:
                if "spam_over_lammps_wall" in p:
                    print(f"- {pair}: error {p['energy_error']:.1e}: LAMMPS {p['lammps_wall']:.2f} s, spam {p['spam_wall']:.2f} s "
                          f"(ratio {p['spam_over_lammps_wall']:.2f})")
                elif "spam_wall_at_most" in p:
                    print(f"- {pair}: error {p['energy_error']:.1e}: LAMMPS {p['lammps_wall']:.2f} s; spam's cheapest run "
                          f"({p['spam_wall_at_most']:.2f} s) is already more accurate")
                else:
                    print(f"- {pair}: error {p['energy_error']:.1e}: LAMMPS {p['lammps_wall']:.2f} s; below spam's smallest error in the sweep")

    print("\n### Targets\n")
    eff = T["parallel_efficiency_2ranks_N_ge_1e5"]
    mem = T["memory_1e6_peak_rss_bytes_per_rank"]
    rows = [["spam per-evaluation throughput >= 2 x LAMMPS on 1 core",
             ", ".join(f"{s['ratio_spam_over_lammps_1']:.2f} (N = {s['N']})" for s in S), "met" if T["throughput_ratio_1core_met"] else "**not met**"],
            ["parallel efficiency >= 90 % on 2 ranks at N >= 10^5", ", ".join(f"{v:.2f} (N = {k})" for k, v in eff.items()),
             "met" if T["parallel_efficiency_met"] else "**not met**"],
            ["10^6 particles in <= 1 GiB per rank", ", ".join(f"{v / 2**20:.0f} MiB on {k}" for k, v in mem.items()),
             "met" if T["memory_met"] else "**not met**"],
            ["at equal energy error spam needs less wall time than LAMMPS",
             "; ".join(f"{k}: at most {v:.2f} x LAMMPS's wall time" for k, v in
                       sorted(T.get("work_precision_spam_over_lammps_wall_at_equal_error_max_by_integrator",
                                    {"rk4": T["work_precision_spam_over_lammps_wall_at_equal_error_max"]}).items())),
             ("met" if T["work_precision_met"] else "**not met**") + f" (with {T.get('work_precision_best_integrator', 'rk4')})"]]
    print(table(["target", "figure reached", "status"], rows))


BEGIN, END = "<!-- bench/report.py: begin -->", "<!-- bench/report.py: end -->"


def update_readme(path, readme):
    """Replace the text between the markers in README.md with the tables."""
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        main(path)
    text = open(readme).read()
    a, b = text.index(BEGIN) + len(BEGIN), text.index(END)
    open(readme, "w").write(text[:a] + "\n" + buf.getvalue() + text[b:])


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--update-readme"]
    path = args[0] if args else "bench/results/bench.json"
    if "--update-readme" in sys.argv:
        update_readme(path, __file__.replace("report.py", "README.md"))
    else:
        main(path)
