#!/usr/bin/python3
"""The 2D ideal-gas benchmark: spam (bench_gas) and, with --lammps, LAMMPS's SPH package side by side.

    /usr/bin/python3 bench/run_bench.py [--quick] [--lammps] [--sizes 1e3,1e4] [--no-wp] ...

Scene: jittered square lattice (jitter 0.3) at number density 1, mass 1, e = 1 and kinetic energy 1 per particle,
periodic, inviscid ideal gas, Lucy h = 2 (LAMMPS: sph/rhosum + sph/idealgas, cutoff 2).
For each N and for 1 and 2 ranks, runs alternate spam / LAMMPS so both see the same machine noise; each
configuration is repeated --repeats times and the fastest repeat is the figure (all repeats are kept in the JSON).
Then the work-precision sweep: |E(t=100) - E(0)| / E(0) against wall time for several dt, spam RK4 (and spam
leapfrog, when that TS type is registered) against LAMMPS fix sph.

Writes bench/results/bench.json, bench/results/throughput.png and bench/results/work_precision.png.
Needs Debian's python3 (numpy, matplotlib); LAMMPS comes from the PyPI wheel lammps[mpi], installed into a venv
(bench/.venv by default) on the first --lammps run. See bench/README.md.
"""
import argparse
import datetime
import json
import math
import os
import platform
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
LAMMPS_PIN = "lammps[mpi]==2025.7.22.4.0"
OMPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1", "OMP_NUM_THREADS": "1"}

# the scene, shared by both codes
H = 2.0            # Lucy range (spam -spam_h) = LAMMPS cutoff
SKIN = 0.4         # spam's default Verlet skin 0.2 h; LAMMPS 'neighbor 0.4 bin'
JITTER = 0.3
E_PER = 1.0        # specific internal energy; LAMMPS esph (per particle, mass 1)
KE_PER = 1.0       # kinetic energy per particle


def log(*a):
    print(*a, flush=True)


def run(cmd, env=None, timeout=None, cwd=None):
    """Run a command; returns (rc, stdout, stderr, wall seconds, peak RSS of the largest descendant in bytes).
    The CPU seconds (user + system) of all its processes are left in run.last_cpu."""
    e = dict(os.environ)
    e.update(OMPI_ENV)
    if env:
        e.update(env)
    # a fresh python parent per run, so that RUSAGE_CHILDREN holds this run's processes only
    probe = ("import resource,subprocess,sys,json;"
             "p=subprocess.run(sys.argv[1:],capture_output=True,text=True);"
             "u=resource.getrusage(resource.RUSAGE_CHILDREN);"
             "sys.stdout.write(json.dumps({'rc':p.returncode,'out':p.stdout,'err':p.stderr,'maxrss_kb':u.ru_maxrss,'cpu':u.ru_utime+u.ru_stime}))")
    t0 = time.time()
    p = subprocess.run([sys.executable, "-c", probe] + cmd, capture_output=True, text=True, env=e, timeout=timeout, cwd=cwd)
    wall = time.time() - t0
    run.last_cpu = None
    if p.returncode != 0:
        return p.returncode, p.stdout, p.stderr, wall, 0.0
    r = json.loads(p.stdout)
    run.last_cpu = r["cpu"]
    return r["rc"], r["out"], r["err"], wall, 1024.0 * r["maxrss_kb"]


def lattice_n(N):
    return int(math.sqrt(N) + 0.5)


# ----------------------------------------------------------------------------------------------- spam

class Spam:
    def __init__(self, build, mpiexec, bind, yield_idle=True):
        self.bench = os.path.join(build, "bench", "bench_gas")
        self.driver = os.path.join(build, "spam")
        self.mpiexec = mpiexec
        self.bind = bind
        self.yield_idle = yield_idle
        for exe in (self.bench, self.driver):
            if not os.access(exe, os.X_OK):
                sys.exit(f"{exe} not found: build first (mkdir build && cd build && cmake .. && make), or pass --build")

    def launcher(self, ranks):
        if ranks == 1:
            return []
        # Open MPI busy-polls without yielding unless told; the wheel's MPICH yields after a number of polls by default.
        # On a shared, overloaded machine a spinning rank starves its partner, so spam's ranks yield too (--no-yield: not).
        return [self.mpiexec, "--oversubscribe", "--bind-to", self.bind, "--mca", "mpi_yield_when_idle", "1" if self.yield_idle else "0", "-n", str(ranks)]

    def scene_opts(self, N):
        n = lattice_n(N)
        return ["-spam_scene", "lattice", "-spam_dim", "2", "-spam_lattice", "square", "-spam_lattice_n", f"{n},{n}",
                "-spam_lattice_jitter", str(JITTER), "-spam_kernel", "lucy", "-spam_h", str(H), "-spam_eos", "ideal",
                "-spam_mass", "1", "-spam_e0", str(E_PER), "-spam_kinetic_energy", repr(KE_PER * n * n), "-spam_seed", "1"]

    def dump(self, N, path):
        rc, out, err, _, _ = run([self.bench, "-bench_N", str(N), "-bench_dump", path, "-bench_dump_only"])
        if rc:
            sys.exit(f"bench_gas -bench_dump failed:\n{out}\n{err}")

    def throughput(self, N, ranks, steps, extra=()):
        cmd = self.launcher(ranks) + [self.bench, "-bench_N", str(N), "-bench_steps", str(steps), "-bench_warmup", "1"] + list(extra)
        rc, out, err, wall, rss = run(cmd)
        if rc:
            log(f"  spam failed (rc {rc}): {' '.join(cmd)}\n{out[-2000:]}\n{err[-2000:]}")
            return None
        rec = json.loads(out[out.index("{"):])
        rec["process_wall_seconds"] = wall
        rec["command"] = " ".join(cmd)
        return rec

    def ts_type_usable(self, ts_type, extra=()):
        """(usable on this scene, why not): runs the benchmark's own scene (ideal gas) for 2 steps."""
        cmd = [self.driver] + self.scene_opts(36) + ["-spam_lattice_n", "6,6", "-spam_kinetic_energy", "36", "-spam_h", "1.5", "-ts_type", ts_type, "-ts_dt", "0.01", "-ts_max_steps", "2"] + list(extra)
        rc, out, err, _, _ = run(cmd)
        if rc == 0:
            return True, ""
        text = out + err
        if "Unknown TS type" in text or "Unknown type" in text:
            return False, f"spam has no '{ts_type}' TS type"
        m = re.search(r"PETSC ERROR: (-ts_type .*?)\n", text) or re.search(r"PETSC ERROR: ([^-\n][^\n]*incompatible[^\n]*|Arguments are incompatible)", text)
        return False, f"'{ts_type}' is registered but refuses this scene: " + (m.group(1).strip() if m else text.strip().splitlines()[-1][:300] if text.strip() else f"rc {rc}")

    def energy_error(self, N, ts_args, dt, tend, skin, workdir, label):
        steps = int(round(tend / dt))
        summ = os.path.join(workdir, f"wp_{label}_{dt:g}.json")
        cmd = [self.driver] + self.scene_opts(N) + list(ts_args) + ["-ts_dt", repr(dt), "-ts_max_steps", str(steps), "-ts_max_time", repr(tend),
                                                                    "-spam_skin", repr(skin), "-spam_summary", summ]
        rc, out, err, wall, rss = run(cmd)
        cpu = run.last_cpu
        if rc or not os.path.exists(summ):
            log(f"  spam {label} dt {dt} failed (rc {rc}): {err.strip().splitlines()[-3:] if err.strip() else out[-500:]}")
            return {"code": "spam", "variant": label, "dt": dt, "steps": steps, "failed": True, "error": (err or out)[-1000:]}
        s = json.load(open(summ))
        f, c = s["figures"], s["cost"]
        return {"code": "spam", "variant": label, "N": s["particles"], "dt": dt, "steps": int(f.get("steps", steps)), "t_end": f.get("time"),
                "skin": skin, "wall_seconds": c["wall_seconds"], "process_wall_seconds": wall, "process_cpu_seconds": cpu,
                "rhs_evaluations": c["rhs_evaluations"], "rebuilds": c.get("rebuilds"),
                "energy_initial": f["energy_total_initial"], "energy_error_final_rel": abs(f["energy_final_rel"]),
                "energy_error_max_rel": f["energy_drift_rel"], "command": " ".join(cmd)}


# ----------------------------------------------------------------------------------------------- LAMMPS

LMP_INPUT = """# 2D ideal gas, the spam benchmark's scene (written by bench/run_bench.py)
units lj
dimension 2
atom_style sph
boundary p p p
atom_modify map array
read_data {data}
pair_style hybrid/overlay sph/rhosum 1 sph/idealgas
pair_coeff * * sph/rhosum {h}
pair_coeff * * sph/idealgas 0.0 {h}
neighbor {skin} bin
neigh_modify every 1 delay 0 check yes
fix integrate all sph
fix plane all enforce2d
timestep {dt}
compute ke all ke
compute esph all sph/e/atom
compute esum all reduce sum c_esph
variable etot equal c_ke+c_esum
thermo_style custom step time c_ke c_esum v_etot
thermo_modify norm no format float %.16g
thermo {thermo}
{warmup}
run {steps}
"""


class Lammps:
    def __init__(self, venv, install):
        self.venv = venv
        py = os.path.join(venv, "bin", "python")
        if not os.path.exists(py) or subprocess.run([py, "-c", "import lammps"], capture_output=True).returncode:
            if not install:
                raise RuntimeError(f"no LAMMPS wheel in {venv}: run with --lammps (which installs it)")
            self.install()
        pkg = subprocess.run([py, "-c", "import lammps,os;print(os.path.dirname(lammps.__file__))"], capture_output=True, text=True, check=True).stdout.strip()
        self.lmp = os.path.join(pkg, "lmp")
        self.mpirun = os.path.join(venv, "bin", "mpirun")
        self.libdir = os.path.join(venv, "lib")  # the wheel's MPICH (libmpi.so.12)
        self.env = {"LD_LIBRARY_PATH": self.libdir + (":" + os.environ["LD_LIBRARY_PATH"] if os.environ.get("LD_LIBRARY_PATH") else ""),
                    "OMP_NUM_THREADS": "1"}
        ver = subprocess.run([py, "-m", "pip", "show", "lammps"], capture_output=True, text=True).stdout
        self.wheel_version = re.search(r"Version: (\S+)", ver).group(1) if "Version" in ver else None
        for exe in (self.lmp, self.mpirun):
            if not os.access(exe, os.X_OK):
                raise RuntimeError(f"{exe} missing in the LAMMPS wheel")

    def install(self):
        log(f"creating {self.venv} and installing {LAMMPS_PIN} (PyPI wheel: SPH package, MPICH, its own mpirun)")
        subprocess.run([sys.executable, "-m", "venv", self.venv], check=True)
        pip = [os.path.join(self.venv, "bin", "python"), "-m", "pip"]
        subprocess.run(pip + ["install", "--quiet", LAMMPS_PIN], check=True)

    def write_data(self, dumpfile, path, esph):
        a = np.fromfile(dumpfile, dtype="<f8").reshape(-1, 5)
        N = len(a)
        n = lattice_n(N)
        assert n * n == N, (n, N)
        L = float(n)  # spacing 1
        ids = np.arange(1, N + 1)
        with open(path, "w") as f:
            f.write(f"spam bench_gas initial state (id order), N = {N}\n\n{N} atoms\n1 atom types\n\n"
                    f"0 {L!r} xlo xhi\n0 {L!r} ylo yhi\n-0.5 0.5 zlo zhi\n\nMasses\n\n1 1.0\n\n")
            f.write("Atoms # sph\n\n")  # id type rho esph cv x y z
            cols = np.column_stack([ids, np.ones(N), np.ones(N), esph * a[:, 4], np.ones(N), a[:, 0], a[:, 1], np.zeros(N)])
            np.savetxt(f, cols, fmt=["%d", "%d", "%.1f", "%.17g", "%.1f", "%.17g", "%.17g", "%.1f"])
            f.write("\nVelocities\n\n")
            np.savetxt(f, np.column_stack([ids, a[:, 2], a[:, 3], np.zeros(N)]), fmt=["%d", "%.17g", "%.17g", "%.1f"])
        return N

    def run(self, data, ranks, steps, dt, workdir, tag, warmup_steps=0, thermo=0, skin=SKIN, bind="none"):
        inp = os.path.join(workdir, f"in.{tag}")
        logf = os.path.join(workdir, f"log.{tag}")
        with open(inp, "w") as f:
            f.write(LMP_INPUT.format(data=data, h=H, skin=skin, dt=repr(dt), thermo=thermo, steps=steps,
                                     warmup=f"run {warmup_steps}" if warmup_steps else ""))
        cmd = [self.mpirun, "-np", str(ranks)]
        if bind != "none":
            cmd += ["-bind-to", bind]
        cmd += [self.lmp, "-in", inp, "-log", logf, "-screen", "none", "-nocite"]
        rc, out, err, wall, rss = run(cmd, env=self.env)
        text = open(logf).read() if os.path.exists(logf) else ""
        if rc or "Loop time" not in text:
            log(f"  LAMMPS failed (rc {rc}): {' '.join(cmd)}\n{text[-1500:]}\n{err[-1500:]}")
            return None
        rec = parse_lammps_log(text)
        rec.update({"process_wall_seconds": wall, "peak_rss_bytes_max_process": rss, "command": " ".join(cmd), "input": open(inp).read()})
        return rec


def parse_lammps_log(text):
    """The last run of a LAMMPS log: loop time, the timing breakdown, thermo rows, memory."""
    runs = text.split("Loop time of ")
    last = runs[-1]
    m = re.match(r"(\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", last)
    rec = {"loop_seconds": float(m.group(1)), "ranks": int(m.group(2)), "steps": int(m.group(3)), "N": int(m.group(4))}
    mm = re.search(r"([\d.]+)% CPU use", last)
    rec["cpu_use_percent"] = float(mm.group(1)) if mm else None
    sections = {}
    for name in ("Pair", "Neigh", "Comm", "Output", "Modify", "Other"):
        mm = re.search(rf"^{name}\s*\|(.*)$", last, re.M)
        if mm:
            cols = [c.strip() for c in mm.group(1).split("|")]
            avg = float(cols[1]) if cols[1] else None
            sections[name] = {"avg_seconds": avg, "share": float(cols[-1]) / 100.0}
    rec["sections"] = sections
    mm = re.search(r"Neighbor list builds = (\d+)", last)
    rec["neighbor_builds"] = int(mm.group(1)) if mm else None
    mm = re.search(r"Ave neighs/atom = ([\d.]+)", last)
    rec["ave_neighs_per_atom_full_list"] = float(mm.group(1)) if mm else None
    mems = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = (\S+) \| (\S+) \| (\S+) Mbytes", text)
    if mems:
        rec["lammps_reported_mbytes_per_rank_max"] = float(mems[-1][2])
    # thermo rows of the last run
    body = runs[-2] if len(runs) >= 2 else ""
    hdr = body.rfind("Step ")
    rows = []
    if hdr >= 0:
        for line in body[hdr:].splitlines()[1:]:
            parts = line.split()
            if len(parts) == 5 and re.match(r"^-?\d+$", parts[0]):
                rows.append([float(p) for p in parts])
    rec["thermo"] = rows
    mv = re.search(r"LAMMPS \((.*?)\)", text)
    rec["lammps_version"] = mv.group(1) if mv else None
    return rec


# ----------------------------------------------------------------------------------------------- instruction counts

def callgrind_top(outfile, n=10):
    p = subprocess.run(["callgrind_annotate", outfile], capture_output=True, text=True)
    top = []
    for line in p.stdout.splitlines():
        m = re.match(r"\s*([\d,]+) \(\s*([\d.]+)%\)\s+(.*)$", line)
        if m and "PROGRAM TOTALS" not in line:
            fn = m.group(3)
            fn = re.sub(r"^\S*:", "", fn, count=1) if fn.startswith("???:") or fn.startswith("./") else fn
            top.append({"function": fn.split(" [")[0], "Ir": int(m.group(1).replace(",", "")), "share": float(m.group(2)) / 100.0})
        if len(top) >= n:
            break
    return top


def callgrind_totals(outfile):
    """(all collected Ir, Ir inside MPI calls) of one callgrind output."""
    p = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--auto=no", "--threshold=100", outfile], capture_output=True, text=True)
    total = mpi = 0
    for line in p.stdout.splitlines():
        m = re.match(r"\s*([\d,]+) \(\s*[\d.]+%\)\s+(.*)$", line)
        if not m:
            continue
        ir = int(m.group(1).replace(",", ""))
        if "PROGRAM TOTALS" in m.group(2):
            total = ir
        elif re.search(r":P?MPI_\w+ ", m.group(2) + " "):
            mpi += ir  # MPI entry points are not nested in one another here (checked: Waitall, Allreduce, Startall)
    return total, mpi


def instruction_counts(spam, lmp, N, work, ranks_list):
    """Instructions per particle evaluation under callgrind, and the instruction-based parallel efficiency
    Ir(1 rank) / (ranks * max over ranks of Ir outside MPI calls): noise-free, unlike wall time on a shared machine."""
    if not shutil.which("valgrind"):
        return {"skipped": "valgrind not found"}
    out = {"N": N, "method": "valgrind --tool=callgrind, collecting inside SpamSimStep (spam: 1 warm-up + 5 RK4 steps = 24 RHS "
                            "evaluations) or LAMMPS_NS::Verlet::run (24 steps = 24 force evaluations); 'compute' excludes Ir inside MPI_* calls"}
    data = None
    if lmp:
        dumpf = os.path.join(work, f"init_cg_{N}.bin")
        spam.dump(N, dumpf)
        data = os.path.join(work, f"data_cg_{N}.gas")
        lmp.write_data(dumpf, data, E_PER)
        inp = os.path.join(work, "in.cg")
        with open(inp, "w") as f:
            f.write(LMP_INPUT.format(data=data, h=H, skin=SKIN, dt="0.01", thermo=0, steps=24, warmup=""))
    for code in ("spam", "lammps"):
        if code == "lammps" and not lmp:
            continue
        res = {}
        for ranks in ranks_list:
            cg = os.path.join(work, f"cg.{code}.{ranks}")
            if code == "spam":
                rankvar = "OMPI_COMM_WORLD_RANK"
                outf = f"{cg}.%q{{{rankvar}}}" if ranks > 1 else f"{cg}.0"  # no launcher, no rank variable
                vg = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={outf}", "--toggle-collect=SpamSimStep"]
                cmd = spam.launcher(ranks) + vg + [spam.bench, "-bench_N", str(N), "-bench_steps", "5", "-bench_warmup", "1"]
                env = None
            else:
                rankvar = "PMI_RANK"
                vg = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}.%q{{{rankvar}}}", "--toggle-collect=LAMMPS_NS::Verlet::run*"]
                cmd = [lmp.mpirun, "-np", str(ranks)] + vg + [lmp.lmp, "-in", inp, "-log", "none", "-screen", "none", "-nocite"]
                env = lmp.env
            rc, o, err, wall, _ = run(cmd, env=env)
            files = [f"{cg}.{r}" for r in range(ranks)]
            if rc or not all(os.path.exists(f) for f in files):
                log(f"  callgrind {code} {ranks} ranks failed (rc {rc}): {err[-800:]}")
                continue
            tots = [callgrind_totals(f) for f in files]
            nev = 24 * (lattice_n(N) ** 2)
            d = {"Ir_per_rank": [t for t, _ in tots], "Ir_mpi_per_rank": [m for _, m in tots], "Ir_compute_per_rank": [t - m for t, m in tots],
                 "particle_evaluations": nev, "Ir_per_particle_evaluation": sum(t for t, _ in tots) / nev,
                 "Ir_compute_per_particle_evaluation": sum(t - m for t, m in tots) / nev}
            if ranks == 1:
                d["top"] = callgrind_top(files[0])
            res[str(ranks)] = d
            log(f"callgrind {code:6s} N {lattice_n(N) ** 2} {ranks} rank(s): {d['Ir_compute_per_particle_evaluation']:.0f} instructions per particle evaluation "
                f"(outside MPI; {d['Ir_per_particle_evaluation']:.0f} with MPI)")
        if "1" in res:
            for ranks in ranks_list:
                if ranks > 1 and str(ranks) in res:
                    c = res[str(ranks)]["Ir_compute_per_rank"]
                    res[str(ranks)]["instruction_parallel_efficiency"] = res["1"]["Ir_compute_per_rank"][0] / (ranks * max(c))
                    res[str(ranks)]["work_inflation"] = sum(c) / res["1"]["Ir_compute_per_rank"][0]
                    log(f"callgrind {code:6s} {ranks} ranks: instruction-based parallel efficiency {res[str(ranks)]['instruction_parallel_efficiency']:.3f}, "
                        f"work inflation {res[str(ranks)]['work_inflation']:.3f}")
        out[code] = res
    return out


# ----------------------------------------------------------------------------------------------- machine

def machine_info():
    info = {"hostname": platform.node(), "platform": platform.platform(), "python": sys.version.split()[0],
            "cores": os.cpu_count()}
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                info["cpu"] = line.split(":", 1)[1].strip()
                break
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                info["mem_total_kb"] = int(line.split()[1])
    except OSError:
        pass
    info["loadavg_start"] = os.getloadavg()
    try:
        info["mpiexec"] = subprocess.run(["mpiexec", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    except (OSError, IndexError):
        pass
    info["petsc"] = "3.18.5 (Debian petsc-dev)"
    return info


def git_info(build=None):
    import hashlib

    def g(*a):
        p = subprocess.run(["git", "-C", ROOT] + list(a), capture_output=True, text=True)
        return p.stdout if p.returncode == 0 else None
    st = (g("status", "--porcelain", "--untracked-files=no") or "").strip()
    info = {"commit": (g("rev-parse", "HEAD") or "").strip() or None, "dirty": bool(st), "dirty_files": st.splitlines() if st else []}
    diff = g("diff", "HEAD", "--", "libspam")
    if diff:  # the uncommitted library changes the measured build was (probably) made from
        info["libspam_diff_sha1"] = hashlib.sha1(diff.encode()).hexdigest()
    if build:
        for name in ("libspam.so", os.path.join("bench", "bench_gas")):
            f = os.path.join(build, name)
            if os.path.exists(f):
                info[f"{os.path.basename(name)}_sha1"] = hashlib.sha1(open(f, "rb").read()).hexdigest()
                info[f"{os.path.basename(name)}_mtime"] = datetime.datetime.fromtimestamp(os.path.getmtime(f)).isoformat(timespec="seconds")
    return info


# ----------------------------------------------------------------------------------------------- charts

def charts(res, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(13, 5), sharey=True)
    style = {("spam", 1): ("C0", "o", "-"), ("spam", 2): ("C0", "s", "--"), ("lammps", 1): ("C3", "o", "-"), ("lammps", 2): ("C3", "s", "--")}
    for ax, key, title in ((axes[0], "rate", "per wall second (best of repeats; bars: min-max)"),
                           (axes[1], "rate_per_cpu_second", "per CPU second of all ranks (best of repeats)")):
        for (code, ranks), (col, mk, ls) in style.items():
            pts = [(s["N"], s[f"{code}_{ranks}"][key], s[f"{code}_{ranks}"]["rate_min"], s[f"{code}_{ranks}"]["rate_max"])
                   for s in res["summary"] if s.get(f"{code}_{ranks}") and s[f"{code}_{ranks}"].get(key)]
            if not pts:
                continue
            x, y, lo, hi = map(np.array, zip(*pts))
            what = "particle-RHS-evals" if code == "spam" else "particle-force-evals"
            lab = f"{'spam RK4' if code == 'spam' else 'LAMMPS fix sph'}, {ranks} rank{'s' if ranks > 1 else ''} ({what})"
            if key == "rate":
                ax.errorbar(x, y, yerr=[y - lo, hi - y], color=col, marker=mk, ls=ls, capsize=3, label=lab)
            else:
                ax.plot(x, y, color=col, marker=mk, ls=ls, label=lab)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("particles N")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("particle evaluations per second")
    axes[0].legend(fontsize=8)
    fig.suptitle("2D ideal gas, density 1, Lucy h = 2 (spam: N x RHS evaluations; LAMMPS: N x steps)")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "throughput.png"), dpi=120)
    plt.close(fig)

    wp = [r for r in res.get("work_precision", []) if not r.get("failed")]
    if wp:
        fig, ax = plt.subplots(figsize=(7, 4.8))
        groups = {}
        for r in wp:
            groups.setdefault((r["code"], r["variant"]), []).append(r)
        colors = {"spam": ["C0", "C2", "C4"], "lammps": ["C3", "C1", "C5"]}
        used = {"spam": 0, "lammps": 0}
        for (code, var), rs in groups.items():
            rs = sorted(rs, key=lambda r: r["dt"])
            col = colors[code][used[code] % 3]
            used[code] += 1
            x = [r["wall_seconds"] for r in rs]
            y = [max(r["energy_error_final_rel"], 1e-17) for r in rs]
            ax.plot(x, y, marker="o", color=col, label=f"{code} {var}")
            for r, xi, yi in zip(rs, x, y):
                ax.annotate(f"{r['dt']:g}", (xi, yi), textcoords="offset points", xytext=(4, 3), fontsize=7, color=col)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall seconds to t = 100 (1 rank)")
        ax.set_ylabel("|E(t=100) - E(0)| / E(0)")
        n = wp[0].get("N")
        ax.set_title(f"work-precision, 2D ideal gas N = {n}, t = 100 (labels: dt)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, "work_precision.png"), dpi=120)
        plt.close(fig)


# ----------------------------------------------------------------------------------------------- main

def default_steps(N):
    """spam RK4 steps of a timed run: about 2 s at ~4e6 particle-RHS-evaluations per second, and at least 20 steps,
    so that the timed window holds a few Verlet-list rebuilds (one every ~10 steps at dt = 0.01)."""
    return int(max(20, min(2000, round(2e6 / N))))


def summarize(records):
    out = []
    for N in sorted({r["N_requested"] for r in records}):
        s = {"N_requested": N}
        for code in ("spam", "lammps"):
            for ranks in (1, 2):
                rs = [r for r in records if r["N_requested"] == N and r["code"] == code and r["ranks"] == ranks]
                if not rs:
                    continue
                rates = [r["rate"] for r in rs]
                rcpu = [r["rate_cpu"] for r in rs if r.get("rate_cpu") == r.get("rate_cpu")]
                best = max(rs, key=lambda r: r["rate"])
                s["N"] = best["N"]
                d = {"rate": best["rate"], "rate_min": min(rates), "rate_max": max(rates), "rate_median": float(np.median(rates)),
                     "rate_per_cpu_second": max(rcpu) if rcpu else None, "cpu_share_of_wall": best.get("cpu_share_of_wall"),
                     "repeats": len(rs), "seconds_per_step": best["seconds_per_step"], "pair_evals_per_second": best.get("pair_evals_per_second"),
                     "peak_rss_bytes_max_rank": best.get("peak_rss_bytes_max_rank"), "bytes_per_particle": best.get("bytes_per_particle")}
                if code == "spam":
                    d["shares"] = {k: v["share"] for k, v in best["raw"]["events"].items() if v.get("share")}
                    d["rhs_per_step"] = best["raw"]["rhs_per_step"]
                    d["pairs_per_particle_per_rhs"] = best["raw"]["pairs_per_particle_per_rhs"]
                else:
                    d["shares"] = {k: v["share"] for k, v in best["raw"]["sections"].items()}
                    d["cpu_use_percent"] = best["raw"].get("cpu_use_percent")
                s[f"{code}_{ranks}"] = d
        for ranks in (1, 2):
            a, b = s.get(f"spam_{ranks}"), s.get(f"lammps_{ranks}")
            if a and b:
                s[f"ratio_spam_over_lammps_{ranks}"] = a["rate"] / b["rate"]
                s[f"ratio_spam_over_lammps_{ranks}_median"] = a["rate_median"] / b["rate_median"]
                if a["rate_per_cpu_second"] and b["rate_per_cpu_second"]:
                    s[f"ratio_spam_over_lammps_{ranks}_per_cpu_second"] = a["rate_per_cpu_second"] / b["rate_per_cpu_second"]
        for code in ("spam", "lammps"):
            a, b = s.get(f"{code}_1"), s.get(f"{code}_2")
            if a and b:
                s[f"parallel_efficiency_{code}"] = b["rate"] / (2.0 * a["rate"])
                s[f"parallel_efficiency_{code}_median"] = b["rate_median"] / (2.0 * a["rate_median"])
                if a["rate_per_cpu_second"] and b["rate_per_cpu_second"]:
                    s[f"parallel_efficiency_{code}_per_cpu_second"] = b["rate_per_cpu_second"] / a["rate_per_cpu_second"]
        out.append(s)
    return out


def targets(res):
    t = {}
    summ = res["summary"]
    r1 = [s["ratio_spam_over_lammps_1"] for s in summ if "ratio_spam_over_lammps_1" in s]
    if r1:
        t["throughput_ratio_1core_min_over_N"] = min(r1)
        t["throughput_ratio_1core_target"] = 2.0
        t["throughput_ratio_1core_met"] = min(r1) >= 2.0
    eff = [(s["N"], s["parallel_efficiency_spam"]) for s in summ if "parallel_efficiency_spam" in s and s["N"] >= 1e5 * 0.99]
    if eff:
        t["parallel_efficiency_2ranks_N_ge_1e5"] = dict((str(n), e) for n, e in eff)
        t["parallel_efficiency_target"] = 0.9
        t["parallel_efficiency_met"] = all(e >= 0.9 for _, e in eff)
    big = [s for s in summ if s.get("N", 0) >= 999000]
    if big:
        mems = {f"{r} ranks": big[0][f"spam_{r}"]["peak_rss_bytes_max_rank"] for r in (1, 2) if big[0].get(f"spam_{r}")}
        t["memory_1e6_peak_rss_bytes_per_rank"] = mems
        t["memory_target_bytes_per_rank"] = 2 ** 30
        t["memory_met"] = all(m <= 2 ** 30 for m in mems.values())
    ins = res.get("instructions") or {}
    for code in ("spam", "lammps"):
        for ranks, d in (ins.get(code) or {}).items():
            if "instruction_parallel_efficiency" in d:
                t[f"instruction_parallel_efficiency_{code}_{ranks}_ranks_N_{ins.get('N')}"] = d["instruction_parallel_efficiency"]
            if ranks == "1":
                t[f"instructions_per_particle_evaluation_{code}_N_{ins.get('N')}"] = d["Ir_compute_per_particle_evaluation"]
    wp = [r for r in res.get("work_precision", []) if not r.get("failed")]
    if wp:
        # at equal energy error: interpolate log(wall) against log(error) along each code's curve
        def curve(code, var):
            rs = sorted([r for r in wp if r["code"] == code and r["variant"] == var], key=lambda r: r["energy_error_final_rel"])
            return [(math.log(max(r["energy_error_final_rel"], 1e-17)), math.log(r["wall_seconds"])) for r in rs]
        comps = {}
        lv = [v for c, v in {(r["code"], r["variant"]) for r in wp} if c == "lammps"]
        sv = [v for c, v in {(r["code"], r["variant"]) for r in wp} if c == "spam"]
        for s in sv:
            for l in lv:
                cs, cl = curve("spam", s), curve("lammps", l)
                pts = []
                for le, lw in cl:  # at each LAMMPS error, spam's wall on its (log-log interpolated) curve
                    if len(cs) >= 2 and cs[0][0] <= le <= cs[-1][0]:
                        sw = float(np.interp(le, [p[0] for p in cs], [p[1] for p in cs]))
                        pts.append({"energy_error": math.exp(le), "lammps_wall": math.exp(lw), "spam_wall": math.exp(sw), "spam_over_lammps_wall": math.exp(sw - lw)})
                    elif cs and le > cs[-1][0]:  # spam never was that inaccurate: its cheapest run is already more accurate
                        pts.append({"energy_error": math.exp(le), "lammps_wall": math.exp(lw), "spam_wall_at_most": math.exp(cs[-1][1]),
                                    "spam_over_lammps_wall_at_most": math.exp(cs[-1][1] - lw), "note": "spam's largest-dt run is more accurate than this"})
                    elif cs and le < cs[0][0]:
                        pts.append({"energy_error": math.exp(le), "lammps_wall": math.exp(lw), "note": "below spam's smallest error in this sweep"})
                comps[f"spam {s} vs lammps {l}"] = pts
        t["work_precision_equal_error"] = comps
        # per spam integrator, the worst ratio over both LAMMPS variants; the target is spam's, with its best integrator
        per = {}
        for s in sv:
            rs = [p["spam_over_lammps_wall"] for k, pts in comps.items() if k.startswith(f"spam {s} vs") for p in pts if "spam_over_lammps_wall" in p]
            if rs:
                per[s] = max(rs)
        if per:
            best = min(per, key=per.get)
            t["work_precision_spam_over_lammps_wall_at_equal_error_max_by_integrator"] = per
            t["work_precision_best_integrator"] = best
            t["work_precision_spam_over_lammps_wall_at_equal_error_max"] = per[best]
            t["work_precision_met"] = per[best] < 1.0
    return t


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="N = 1e3, 1e4 only, 2 repeats, short work-precision sweep")
    ap.add_argument("--sizes", help="comma-separated N (default 1e3,1e4,1e5,1e6)")
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--repeats", type=int, default=None, help="repeats per configuration (default 3, 2 with --quick; 1e6 runs once less)")
    ap.add_argument("--steps", type=int, default=None, help="spam RK4 steps per timed run (default ~2e6/N, 20..2000); LAMMPS does 4x as many steps (same force evaluations)")
    ap.add_argument("--lammps", action="store_true", help="run LAMMPS side by side (creates the venv and installs the wheel if needed)")
    ap.add_argument("--venv", default=os.path.join(HERE, ".venv"))
    ap.add_argument("--build", default=None, help="spam build directory (default: build-bench, then build)")
    ap.add_argument("--mpiexec", default="mpiexec")
    ap.add_argument("--bind", default="none", help="process binding for both codes: none (default, shared machine) or core")
    ap.add_argument("--no-yield", action="store_true", help="let Open MPI busy-poll without yielding (its default; spam 2-rank runs)")
    ap.add_argument("--no-wp", action="store_true", help="skip the work-precision sweep")
    ap.add_argument("--callgrind", action="store_true", help="also count instructions per particle evaluation under valgrind (N = --cg-N)")
    ap.add_argument("--cg-N", type=int, default=100000)
    ap.add_argument("--callgrind-only", action="store_true", help="only the instruction counts, merged into an existing results/bench.json")
    ap.add_argument("--wp-N", type=int, default=1000)
    ap.add_argument("--wp-tend", type=float, default=100.0)
    ap.add_argument("--wp-dt-spam", default="0.1,0.05,0.025,0.0125")
    ap.add_argument("--wp-dt-lammps", default="0.05,0.025,0.0125,0.00625,0.003125")
    ap.add_argument("--out", default=os.path.join(HERE, "results"))
    ap.add_argument("--keep", action="store_true", help="keep the scratch directory (data files, LAMMPS logs)")
    args = ap.parse_args()

    build = args.build
    if not build:
        for b in ("build-bench", "build"):
            if os.path.exists(os.path.join(ROOT, b, "bench", "bench_gas")):
                build = os.path.join(ROOT, b)
                break
    if not build:
        sys.exit("no build with bench/bench_gas found: cmake and make the project first, or pass --build")
    sizes = [int(float(x)) for x in args.sizes.split(",")] if args.sizes else ([1000, 10000] if args.quick else [1000, 10000, 100000, 1000000])
    ranks_list = [int(x) for x in args.ranks.split(",")]
    repeats = args.repeats or (2 if args.quick else 3)
    spam = Spam(build, args.mpiexec, args.bind, yield_idle=not args.no_yield)
    lmp = None
    if args.lammps:
        lmp = Lammps(args.venv, install=True)
    os.makedirs(args.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="spam-bench-")
    if args.callgrind_only:
        path = os.path.join(args.out, "bench.json")
        res = json.load(open(path)) if os.path.exists(path) else {"date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"), "git": git_info(build), "machine": machine_info(), "summary": []}
        res["instructions"] = instruction_counts(spam, lmp, args.cg_N, work, ranks_list)
        res["instructions"]["date"] = datetime.datetime.now().astimezone().isoformat(timespec="seconds")
        res["instructions"]["git"] = git_info(build)
        res["targets"] = targets(res)
        with open(path, "w") as f:
            json.dump(res, f, indent=1)
        log(f"merged the instruction counts into {path}")
        shutil.rmtree(work, ignore_errors=True)
        return
    started = time.time()
    res = {"benchmark": "2D ideal gas, number density 1, mass 1, Lucy h = 2, e = 1, kinetic energy 1 per particle, jittered square lattice (0.3), periodic",
           "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"), "git": git_info(build), "machine": machine_info(),
           "config": {"sizes": sizes, "ranks": ranks_list, "repeats": repeats, "h": H, "skin": SKIN, "bind": args.bind, "openmpi_yield_when_idle": not args.no_yield, "build": build,
                      "lammps": bool(lmp), "lammps_wheel": lmp.wheel_version if lmp else None,
                      "lammps_steps_per_spam_step": 4, "metric": "spam: N * RHS evaluations / wall; LAMMPS: N * steps / loop time (1 force evaluation per step)"},
           "throughput": []}
    log(f"spam build {build}; scratch {work}; sizes {sizes}; ranks {ranks_list}; repeats {repeats}; LAMMPS {'yes' if lmp else 'no'}")

    # ---- throughput, alternating codes
    for N in sizes:
        steps = args.steps or default_steps(N)
        nrep = repeats if N < 1000000 else max(1, repeats - 1)
        data = None
        if lmp:
            dumpf = os.path.join(work, f"init_{N}.bin")
            spam.dump(N, dumpf)
            data = os.path.join(work, f"data_{N}.gas")
            lmp.write_data(dumpf, data, E_PER)
        for rep in range(nrep):
            for ranks in ranks_list:
                r = spam.throughput(N, ranks, steps)
                if r:
                    rec = {"code": "spam", "N_requested": N, "N": r["N"], "ranks": ranks, "repeat": rep, "rate": r["particle_rhs_evals_per_second"],
                           "rate_cpu": r["particle_rhs_evals_per_cpu_second"], "cpu_share_of_wall": r["cpu_share_of_wall"],
                           "seconds_per_step": r["seconds_per_step"], "pair_evals_per_second": r["pair_evals_per_second"],
                           "peak_rss_bytes_max_rank": r["peak_rss_bytes_max_rank"], "bytes_per_particle": r["bytes_per_particle"], "raw": r}
                    res["throughput"].append(rec)
                    sh = {k: v["share"] for k, v in r["events"].items() if k not in ("SpamRHS", "TSStep") and v.get("share", 0) >= 0.005}
                    shs = " ".join(f"{k.replace('Spam', '')} {v:.0%}" for k, v in sorted(sh.items(), key=lambda kv: -kv[1]))
                    log(f"N {r['N']:>8} ranks {ranks} spam   {rec['rate']:.3e} particle-RHS/s ({rec['rate_cpu']:.3e} per CPU s, CPU {rec['cpu_share_of_wall']:.0%})  {rec['seconds_per_step']:.4g} s/step  "
                        f"RSS {rec['peak_rss_bytes_max_rank'] / 2**20:.0f} MiB/rank  {shs}")
                if lmp:
                    lsteps = 4 * steps
                    r = lmp.run(data, ranks, lsteps, 0.01, work, f"tp_{N}_{ranks}_{rep}", warmup_steps=4, bind=args.bind)
                    if r:
                        rate = r["N"] * r["steps"] / r["loop_seconds"]
                        cpu = r["cpu_use_percent"] / 100.0 if r.get("cpu_use_percent") else float("nan")
                        rec = {"code": "lammps", "N_requested": N, "N": r["N"], "ranks": ranks, "repeat": rep, "rate": rate,
                               "rate_cpu": rate / (cpu * ranks), "cpu_share_of_wall": cpu,
                               "seconds_per_step": r["loop_seconds"] / r["steps"], "pair_evals_per_second": None,
                               "peak_rss_bytes_max_rank": r["peak_rss_bytes_max_process"],
                               "bytes_per_particle": r["peak_rss_bytes_max_process"] * ranks / r["N"], "raw": r}
                        res["throughput"].append(rec)
                        sec = r["sections"]
                        log(f"N {r['N']:>8} ranks {ranks} LAMMPS {rate:.3e} particle-force/s ({rec['rate_cpu']:.3e} per CPU s, CPU {cpu:.0%})  {rec['seconds_per_step']:.4g} s/step  "
                            f"RSS {rec['peak_rss_bytes_max_rank'] / 2**20:.0f} MiB/rank  Pair {sec['Pair']['share']:.0%} Neigh {sec['Neigh']['share']:.0%} Comm {sec['Comm']['share']:.0%} (CPU use {r['cpu_use_percent']}%)")
        res["summary"] = summarize(res["throughput"])
        json.dump(res, open(os.path.join(args.out, "bench.json"), "w"), indent=1)

    res["summary"] = summarize(res["throughput"])

    # ---- work-precision: |E(t_end) - E(0)| / E(0) against wall time, several dt, 1 rank
    if not args.no_wp:
        wp = []
        Nw = args.wp_N
        dts_s = [float(x) for x in args.wp_dt_spam.split(",")]
        dts_l = [float(x) for x in args.wp_dt_lammps.split(",")]
        if args.quick:
            dts_s, dts_l = dts_s[:3], dts_l[:4]
        schemes = [("rk4", ["-ts_type", "rk", "-ts_rk_type", "4"], dts_s)]
        res["spam_other_integrators"] = {}
        # the ideal gas's pressure depends on e: leapfrog takes it with its extrapolated end rates (fix sph's scheme)
        for name, extra, order2 in (("leapfrog", ["-ts_leapfrog_extrapolate"], True), ("stoermer4", [], False)):
            ok, why = spam.ts_type_usable(name, extra)
            res["spam_other_integrators"][name] = {"usable": ok, "why_not": why, "options": extra}
            if ok:
                schemes.append((name, ["-ts_type", name] + extra, dts_l if order2 else dts_s))
            else:
                log(f"work-precision without spam {name}: {why}")
        res["spam_leapfrog_available"] = res["spam_other_integrators"]["leapfrog"]["usable"]
        dataw = datap = None
        if lmp:
            dumpf = os.path.join(work, f"init_wp_{Nw}.bin")
            spam.dump(Nw, dumpf)
            dataw = os.path.join(work, f"data_wp_{Nw}.gas")
            lmp.write_data(dumpf, dataw, E_PER)
            datap = os.path.join(work, f"data_wp_{Nw}_sameP.gas")
            lmp.write_data(dumpf, datap, E_PER / 0.4)  # P = 0.4 rho e: esph = 2.5 gives spam's P = rho e
        skin_for = lambda dt: max(SKIN, 10.0 * dt)  # a step may move a particle by v dt with |v| up to ~5: keep it within half the skin
        for k in range(max(len(dts_s), len(dts_l))):
            for name, ts_args, dts in schemes:
                if k < len(dts):
                    dt = dts[k]
                    r = spam.energy_error(Nw, ts_args, dt, args.wp_tend, skin_for(dt), work, name)
                    wp.append(r)
                    if not r.get("failed"):
                        log(f"wp spam {name:8s} dt {dt:<8g} wall {r['wall_seconds']:.3f} s (process CPU {r['process_cpu_seconds']:.3f} s)  |dE/E| final {r['energy_error_final_rel']:.3e} max {r['energy_error_max_rel']:.3e}")
            if lmp and k < len(dts_l):
                dt = dts_l[k]
                steps = int(round(args.wp_tend / dt))
                for var, data in (("fix sph (same e)", dataw), ("fix sph (e = 2.5, same P)", datap)):
                    r = lmp.run(data, 1, steps, dt, work, f"wp_{dt:g}_{'P' if 'P)' in var else 'e'}", thermo=max(1, steps // 200), skin=skin_for(dt), bind=args.bind)
                    if not r or not r["thermo"]:
                        wp.append({"code": "lammps", "variant": var, "dt": dt, "failed": True})
                        continue
                    th = np.array(r["thermo"])
                    e0, e = th[0, 4], th[:, 4]
                    rec = {"code": "lammps", "variant": var, "N": r["N"], "dt": dt, "steps": r["steps"], "t_end": th[-1, 1], "skin": skin_for(dt),
                           "wall_seconds": r["loop_seconds"], "cpu_seconds": r["loop_seconds"] * (r["cpu_use_percent"] or 100.0) / 100.0,
                           "process_wall_seconds": r["process_wall_seconds"], "energy_initial": e0, "energy_error_final_rel": abs(e[-1] - e0) / abs(e0),
                           "energy_error_max_rel": float(np.max(np.abs(e - e0)) / abs(e0)), "neighbor_builds": r["neighbor_builds"],
                           "cpu_use_percent": r["cpu_use_percent"], "command": r["command"]}
                    wp.append(rec)
                    log(f"wp LAMMPS {var:26s} dt {dt:<8g} wall {rec['wall_seconds']:.3f} s (CPU {rec['cpu_seconds']:.3f} s)  |dE/E| final {rec['energy_error_final_rel']:.3e} max {rec['energy_error_max_rel']:.3e}")
        res["work_precision"] = wp

    if args.callgrind:
        res["instructions"] = instruction_counts(spam, lmp, args.cg_N, work, ranks_list)

    res["targets"] = targets(res)
    res["machine"]["loadavg_end"] = os.getloadavg()
    res["elapsed_seconds"] = time.time() - started
    with open(os.path.join(args.out, "bench.json"), "w") as f:
        json.dump(res, f, indent=1)
    charts(res, args.out)
    log(f"wrote {os.path.join(args.out, 'bench.json')}, throughput.png{', work_precision.png' if res.get('work_precision') else ''} ({res['elapsed_seconds']:.0f} s)")
    print_table(res)
    if args.keep:
        log(f"scratch kept in {work}")
    else:
        shutil.rmtree(work, ignore_errors=True)


def print_table(res):
    log("\n| N | spam 1 rank | spam 2 ranks | LAMMPS 1 rank | LAMMPS 2 ranks | spam/LAMMPS 1 | spam/LAMMPS 2 | spam eff. 2 | LAMMPS eff. 2 | spam s/step 1 | spam RSS/rank 1 (MiB) |")
    log("|---|---|---|---|---|---|---|---|---|---|---|")
    for s in res["summary"]:
        g = lambda k, f="{:.3g}": (f.format(s[k]["rate"]) if isinstance(s.get(k), dict) else (f.format(s[k]) if k in s else "-"))
        mem = s["spam_1"]["peak_rss_bytes_max_rank"] / 2**20 if s.get("spam_1") else float("nan")
        sps = s["spam_1"]["seconds_per_step"] if s.get("spam_1") else float("nan")
        log(f"| {s['N']} | {g('spam_1')} | {g('spam_2')} | {g('lammps_1')} | {g('lammps_2')} | {g('ratio_spam_over_lammps_1', '{:.2f}')} | "
            f"{g('ratio_spam_over_lammps_2', '{:.2f}')} | {g('parallel_efficiency_spam', '{:.2f}')} | {g('parallel_efficiency_lammps', '{:.2f}')} | {sps:.4g} | {mem:.0f} |")
    log("\ntargets: " + json.dumps({k: v for k, v in res.get("targets", {}).items() if k != "work_precision_equal_error"}))


if __name__ == "__main__":
    main()
