"""What every experiment driver in drivers/python/ shares, so that a driver stays short: its help text,
its options, the simulations it creates and solves, and its report.

    from _common import Driver

    driver = Driver("heatflow", __doc__)                    # --quick --out --build-dir --gallery ...
    sim = driver.simulation("heatflow", {"ts_max_steps": 4000})   # share/scenes/heatflow.opts + options
    summary = driver.run(sim, "heatflow")                   # steps with a progress bar, then solve()
    driver.figure("heat_flux", summary, band=(0.09, 0.16))  # beside the seed's and the theory's value
    fig, ax = driver.pyplot().subplots(); ...; driver.save(fig)  # OUT/heatflow.png (+ share/gallery/)
    sys.exit(driver.finish())                               # table, OUT/heatflow.json, exit status

A driver runs from anywhere: it changes to the project root (the scene files name each other relative
to it) after resolving --out against the directory it was started in. It imports the spam package from
--build-dir/python if given, else from PYTHONPATH, else from build/python (or build*/python). Under mpiexec every rank runs the driver;
rank 0 prints and writes, and gather() collects particle arrays on rank 0 (spam.gather).

Exit status: 0 when every checked figure lies inside its band, 1 when one does not (the table marks it),
2 for bad arguments.
"""
import argparse
import json
import math
import os
import shutil
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "share" / "scenes"
GALLERY = ROOT / "share" / "gallery"


def import_spam(build_dir=None):
    """Import the spam package: from build_dir/python if given, else from the path, else from the
    project's build/python (or build*/python)."""
    candidates = []
    if build_dir:
        b = Path(build_dir).resolve()
        candidates = [b / "python", b]
        sys.path[:0] = [str(c) for c in candidates if (c / "spam").is_dir()]
    try:
        import spam
        return spam
    except ImportError:
        if build_dir:
            raise SystemExit(f"cannot import spam from --build-dir {build_dir}: no python/spam there (build first)")
    for cand in [ROOT / "build" / "python"] + sorted(ROOT.glob("build*/python")):
        if (cand / "spam").is_dir():
            sys.path.insert(0, str(cand))
            try:
                import spam
                return spam
            except ImportError:
                sys.path.remove(str(cand))
    raise SystemExit("cannot import spam: build the project (mkdir build && cd build && cmake .. && make) and "
                     "pass --build-dir BUILD or set PYTHONPATH=BUILD/python; use /usr/bin/python3")


def _fmt(v):
    if v is None:
        return "-"
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if isinstance(v, (int, float)):
        if v == int(v) and abs(v) < 1e7:
            return str(int(v))
        return f"{v:.4g}"
    return str(v)


def band_text(band):
    if band is None:
        return "-"
    lo, hi = band
    if lo is None:
        return f"<= {_fmt(hi)}"
    if hi is None:
        return f">= {_fmt(lo)}"
    return f"{_fmt(lo)} .. {_fmt(hi)}"


class _NoBar:
    def __init__(self, *a, **k):
        pass

    def update(self, n=1):
        pass

    def set_postfix_str(self, s):
        pass

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


class Driver:
    """One experiment: its arguments, its simulations, its figures with their bands, its pictures."""

    def __init__(self, name, doc, add_arguments=None):
        self.name = name
        self.doc = doc or ""
        p = argparse.ArgumentParser(prog=f"{name}.py", description=self.doc,
                                    formatter_class=argparse.RawDescriptionHelpFormatter)
        p.add_argument("--quick", action="store_true", help="the small run (under a minute), with its own bands")
        p.add_argument("--out", default="out", help="directory for NAME.json, NAME*.png and the run summaries (default: out/)")
        p.add_argument("--build-dir", help="the CMake build directory whose python/ holds the spam package")
        p.add_argument("--gallery", action="store_true",
                       help="also copy the picture into share/gallery/ (NAME.png; NAME_full.png without --quick)")
        p.add_argument("--no-progress", action="store_true", help="no progress bar")
        p.add_argument("--petsc", default="", metavar="OPTIONS",
                       help="PETSc options for every simulation, applied last, e.g. --petsc '-ts_dt 0.02'")
        if add_arguments:
            add_arguments(p)
        self.args = p.parse_args()
        self.quick = self.args.quick
        self.out = Path(self.args.out).resolve()
        self.spam = import_spam(self.args.build_dir)
        try:  # the package's parser: values that start with a dash (-spam_box_lo -30,-30) are values
            self.extra = self.spam.parse_options(self.args.petsc)
        except ValueError as err:
            raise SystemExit(f"--petsc: {err}") from None
        os.chdir(ROOT)
        self.rank, self.size = self.spam.comm_world()
        if self.rank == 0:
            self.out.mkdir(parents=True, exist_ok=True)
        self.figures = {}
        self.runs = {}
        self.pictures = []
        self.started = time.perf_counter()
        self.log(f"{name}: {'quick' if self.quick else 'full'} run, {self.size} rank(s); output in {self.out}")

    # ---------------------------------------------------------------- printing
    def log(self, *a):
        if self.rank == 0:
            print(*a, flush=True)

    def progress(self, total, desc, unit="step", unit_scale=False):
        """A tqdm bar (with its ETA) on rank 0 of an interactive run; nothing otherwise."""
        if self.args.no_progress or self.rank != 0 or not sys.stderr.isatty():
            return _NoBar()
        try:
            from tqdm import tqdm
        except ImportError:
            self.log("(no progress bar: apt-get install -y python3-tqdm)")
            self.args.no_progress = True
            return _NoBar()
        return tqdm(total=total, desc=desc, unit=unit, unit_scale=unit_scale, dynamic_ncols=True, leave=False)

    # ---------------------------------------------------------------- simulations
    def summary_path(self, label):
        return self.out / (f"{self.name}.summary.json" if label == self.name else f"{self.name}-{label}.summary.json")

    def simulation(self, scene, options=None, label=None):
        """A Simulation of share/scenes/SCENE.opts with options (names as in the options file, without
        the dash), then --petsc; its summary goes to OUT/NAME-LABEL.summary.json."""
        label = label or scene
        # the driver's options may suit some of its scenes only: what nothing read is logged after the run
        # (below) rather than an error at set-up; --petsc "-spam_unused error" makes it one
        opts = {"spam_unused": "warn", **(options or {})}
        opts["spam_summary"] = str(self.summary_path(label))
        opts.update(self.extra)
        sim = self.spam.Simulation(options_file=str(SCENES / f"{scene}.opts"), options=opts)
        sim._driver_label, sim._driver_scene = label, scene
        return sim

    def run(self, sim, label=None, sample=None, every=None, bar=None, weight=1):
        """Step sim to -ts_max_steps in chunks (a progress bar with an ETA), calling sample(sim) at the
        start and after every chunk of `every` steps, then solve() (the figures, the summary file).
        A run bounded by -ts_max_time is left to solve() whole (sim.step() does not stop at that time;
        solve() does, on it with -ts_exact_final_time matchstep): sample(sim) only at the start. A run
        the library stops as unstable is recorded like any other (its summary says so).
        bar/weight: advance an outer bar by weight per step instead of a bar of its own. Returns the
        summary dict."""
        label = label or getattr(sim, "_driver_label", "run")
        t0 = time.perf_counter()
        sim.setup()
        total = int(float(sim.option("ts_max_steps")))
        chunk = int(every) if every else max(1, total // 200)
        own = bar is None
        if own:
            bar = self.progress(total, label)
        if sample:
            sample(sim)
        step = sim.step_number
        timed = sim.option("ts_max_time") is not None
        while step < total and not timed:
            try:
                sim.step(min(chunk, total - step))
            except self.spam.UnstableError:  # the library stopped the run: solve() records it (its summary says so)
                bar.update((sim.step_number - step) * weight)
                break
            new = sim.step_number
            bar.update((new - step) * weight)
            step = new
            if sample:
                sample(sim)
        if own:
            bar.close()
        return self.solve(sim, label, t0)

    def solve(self, sim, label=None, t0=None):
        """sim.solve() whole (an ensemble, -spam_ensemble K, runs its members here), then record the run as
        run() does. Returns the summary dict."""
        label = label or getattr(sim, "_driver_label", "run")
        t0 = time.perf_counter() if t0 is None else t0
        try:
            sim.solve()
        except self.spam.UnstableError as err:  # recorded like any other run: the summary has the figures
            self.log(f"  {label}: {err.message}")
        summary = sim.summary()
        # references of figures this run does not compute are expected; the rest are likely misspelt
        # (the binding may cut names short, hence the prefix test)
        unused = [n for n in sim.unused_options()
                  if not any(n.startswith(p) or p.startswith(n) for p in ("spam_ref_", "spam_theory_"))]
        if unused:
            self.log(f"  WARNING {label}: options nothing read (misspelt?): {' '.join(unused)}")
        self.runs[label] = {
            "scene": getattr(sim, "_driver_scene", summary.get("scene")),
            "name": summary.get("name"),
            "particles": summary.get("particles"),
            "ranks": summary.get("ranks"),
            "steps": summary["figures"].get("steps"),
            "seconds": time.perf_counter() - t0,
            "cost": summary.get("cost"),
            "figures": summary.get("figures"),
            "reference": summary.get("reference"),
            "theory": summary.get("theory"),
            "options": summary.get("options"),
            "summary_file": str(self.summary_path(label)),
            "unused_options": unused,
        }
        c = summary.get("cost", {})
        self.log(f"  {label}: {summary.get('particles')} particles, {_fmt(summary['figures'].get('steps'))} steps, "
                 f"{c.get('wall_seconds', 0):.2f} s stepping, {c.get('pair_evaluations', 0):.3g} pair evaluations")
        return summary

    def gather(self, array):
        """The rows of a per-particle array from every rank, on rank 0 (spam.gather; None on other ranks)."""
        out = self.spam.gather(np.asarray(array, dtype=float))
        return out if self.rank == 0 else None

    def particles(self, sim, *names):
        """Per-particle arrays of sim (positions, velocities, internal_energy, types, ids) from
        every rank, on rank 0, in the order of the particles' ids (collective; None on other ranks)."""
        ids = self.gather(sim.ids)
        order = np.argsort(ids) if ids is not None else None
        out = {}
        for n in names:
            a = self.gather(getattr(sim, n))
            out[n] = a[order] if a is not None else None
        return out if self.rank == 0 else None

    # ---------------------------------------------------------------- figures
    def figure(self, name, summary=None, value=None, band=None, seed="auto", theory="auto", label=None,
               key=None, note=""):
        """Record a figure: value (or summary['figures'][name]) beside the seed's value and the theory's
        (by default the run's -spam_ref_NAME and -spam_theory_NAME), checked against band = (lo, hi)
        (None for an open end; band=None: reported, not checked). Returns the value."""
        figs = (summary or {}).get("figures", {})
        if value is None:
            value = figs.get(name)
        if seed == "auto":
            seed = (summary or {}).get("reference", {}).get(name)
        if theory == "auto":
            theory = (summary or {}).get("theory", {}).get(name)
        ok = None
        if band is not None:
            lo, hi = band
            ok = (value is not None and math.isfinite(value) and (lo is None or value >= lo)
                  and (hi is None or value <= hi))
        key = key or (f"{label}:{name}" if label else name)
        self.figures[key] = {"figure": name, "run": label, "value": value, "seed": seed, "theory": theory,
                             "band": list(band) if band else None, "ok": ok, "note": note}
        return value

    def table(self):
        rows = [("figure", "spam", "seed", "theory", "band", "ok")]
        for key, f in self.figures.items():
            rows.append((key, _fmt(f["value"]), _fmt(f["seed"]), _fmt(f["theory"]), band_text(f["band"] and tuple(f["band"])),
                         "-" if f["ok"] is None else ("ok" if f["ok"] else "FAIL")))
        widths = [max(len(r[c]) for r in rows) for c in range(6)]
        lines = ["  ".join(r[c].ljust(widths[c]) if c == 0 else r[c].rjust(widths[c]) for c in range(6)) for r in rows]
        lines.insert(1, "-" * len(lines[0]))
        notes = [f"  {key}: {f['note']}" for key, f in self.figures.items() if f["note"]]
        return "\n".join(lines + (["notes:"] + notes if notes else []))

    # ---------------------------------------------------------------- pictures
    @staticmethod
    def pyplot():
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt

    def save(self, fig, suffix="", gallery=True):
        """Write fig to OUT/NAME{suffix}.png (rank 0); with --gallery and gallery=True also to
        share/gallery/, as NAME{suffix}.png from a --quick run and NAME{suffix}_full.png from a full one.
        Returns the path."""
        path = self.out / f"{self.name}{suffix}.png"
        if self.rank == 0:
            fig.savefig(path, dpi=110)
            if self.args.gallery and gallery:
                GALLERY.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, GALLERY / (path.name if self.quick else f"{path.stem}_full.png"))
            self.pictures.append(str(path))
        self.pyplot().close(fig)
        return path

    # ---------------------------------------------------------------- the end
    def finish(self, extra=None):
        """Print the figure table, write OUT/NAME.json, return the exit status (0: every checked figure
        inside its band, 1: some figure outside)."""
        failed = [k for k, f in self.figures.items() if f["ok"] is False]
        checked = [k for k, f in self.figures.items() if f["ok"] is not None]
        seconds = time.perf_counter() - self.started
        result = {
            "driver": self.name,
            "description": self.doc.strip().splitlines()[0] if self.doc.strip() else "",
            "quick": self.quick,
            "passed": not failed,
            "failed": failed,
            "figures": self.figures,
            "runs": self.runs,
            "pictures": self.pictures,
            "wall_seconds": seconds,
            "ranks": self.size,
            "command": [sys.executable] + sys.argv,
            "petsc": self.extra,
        }
        if extra:
            result.update(extra)
        if self.rank == 0:
            print()
            print(self.table())
            path = self.out / f"{self.name}.json"
            tmp = path.with_suffix(".json.part")
            tmp.write_text(json.dumps(_clean(result), indent=1, allow_nan=False) + "\n")
            tmp.replace(path)
            verdict = (f"all {len(checked)} checked figures inside their bands" if not failed
                       else f"FAILED: {', '.join(failed)} outside their bands")
            print(f"\n{self.name}: {verdict}; {seconds:.1f} s; {path}"
                  + (f", {', '.join(Path(p).name for p in self.pictures)}" if self.pictures else ""), flush=True)
        return 1 if failed and self.rank == 0 else 0  # rank 0 judges (other ranks may lack gathered values)


# ---------------------------------------------------------------- channel scenes (heat flow, Couette)

WALL = 2  # sim.types: 0 smoothed particle, 1 MD atom, 2 wall


def profile(summary, key, merge=1):
    """The time-averaged profile across a channel from a run's summary: (y, value, count) of the bins
    that saw particles; merge > 1 combines that many neighbouring bins (count-weighted)."""
    p = summary.get("profiles") or {}
    y, v, c = (np.array([np.nan if x is None else x for x in p.get(k, [])], dtype=float) for k in ("y", key, "count"))
    v = np.where(c > 0, v, 0.0)
    if merge > 1 and len(y) >= merge:
        n = len(y) // merge * merge
        cw = c[:n].reshape(-1, merge)
        y = y[:n].reshape(-1, merge).mean(axis=1)
        v = (v[:n].reshape(-1, merge) * cw).sum(axis=1) / np.maximum(cw.sum(axis=1), 1e-300)
        c = cw.sum(axis=1)
    keep = c > 0
    return y[keep], v[keep], c[keep]


def fit_line(y, v, w, lo, hi):
    """Weighted least-squares line v = a + b y over lo <= y <= hi: (a, b), or (nan, nan)."""
    m = (y >= lo) & (y <= hi)
    if m.sum() < 3:
        return float("nan"), float("nan")
    b, a = np.polyfit(y[m], v[m], 1, w=np.sqrt(w[m]))
    return float(a), float(b)


def escaped(parts, gap):
    """Bulk particles outside the walls (0 <= y <= gap), or None off rank 0."""
    if parts is None:
        return None
    y = parts["positions"][:, 1]
    return int(((parts["types"] != WALL) & ((y < 0) | (y > gap))).sum())


def draw_channel(ax, parts, values, width, cmap, vmin, vmax, label, size=None):
    """A snapshot of a channel scene like the seed's figure 3: walls and bulk particles coloured by
    values (one per particle), x folded into the periodic width; returns the colour mapping."""
    x = np.mod(parts["positions"][:, 0], width)
    y = parts["positions"][:, 1]
    wall = parts["types"] == WALL
    n = len(x)
    s = size or max(2.0, 60.0 * 384 / n)
    ax.scatter(x[wall], y[wall], s=0.35 * s, c=values[wall], cmap=cmap, vmin=vmin, vmax=vmax,
               edgecolors="k", linewidths=0.4, marker="s")
    sc = ax.scatter(x[~wall], y[~wall], s=s, c=values[~wall], cmap=cmap, vmin=vmin, vmax=vmax,
                    edgecolors="k", linewidths=0.3)
    ax.set_xlim(0, width)
    ax.set_ylim(min(y[wall].min(), 0) - 0.8, y[wall].max() + 0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (periodic)")
    ax.set_ylabel("y")
    cb = ax.figure.colorbar(sc, ax=ax, shrink=0.8, pad=0.02)
    cb.set_label(label)
    return sc


# ---------------------------------------------------------------- channel structure and windows

def channel_windows(summary, window, t_from=0.0):
    """The channel's rates in consecutive windows of `window` time units from t_from, from the summary's
    cumulative wall series (the change over the window / its length): dict of arrays t_lo, t_hi,
    heat_flux ((heat into top - heat into bottom) / 2), wall_momentum_transfer ((impulse on bottom -
    impulse on top) / 2), wall_work, heat_extracted and heat_extracted_over_work (their ratio)."""
    w = {k: np.asarray(v, dtype=float) for k, v in (summary.get("wall_series") or {}).items()}
    if "t" not in w or len(w["t"]) < 2:
        return {}
    t = w["t"]
    nw = int(round((t[-1] - t_from) / window))  # the series is thinned: its last time may fall short of the end
    if nw < 1:
        return {}
    idx = np.minimum(np.searchsorted(t, t_from + window * np.arange(nw + 1) - 1e-9), len(t) - 1)
    a, b = idx[:-1], idx[1:]
    span = t[b] - t[a]

    def rate(x):
        return (x[b] - x[a]) / span

    work = -rate(w["work_bottom"] + w["work_top"])
    heat = rate(w["heat_bottom"] + w["heat_top"])
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(np.abs(work) > 1e-12, heat / work, np.nan)
    return {"t_lo": t[a], "t_hi": t[b],
            "heat_flux": 0.5 * (rate(w["heat_top"]) - rate(w["heat_bottom"])),
            "wall_momentum_transfer": 0.5 * (rate(w["impulse_x_bottom"]) - rate(w["impulse_x_top"])),
            "wall_work": work, "heat_extracted": heat, "heat_extracted_over_work": ratio}


def layer_peaks(y, gap, bin_width=0.25):
    """Layers of a channel's bulk from the y positions y (one or many samples together): the peaks of
    their histogram over 0 <= y <= gap in bins of bin_width. A peak is a bin that is the largest within
    +-2 bins (+-0.5 for bins of 0.25), holds at least 1.5 x the mean count per bin, and is separated from
    the previous peak by a dip below 0.7 x the smaller of the two. Returns (number, peak y positions)."""
    nb = max(4, int(round(gap / bin_width)))
    h, e = np.histogram(np.asarray(y, dtype=float), bins=nb, range=(0.0, gap))
    h = h.astype(float)
    mean = h.mean() if h.sum() > 0 else 0.0
    if mean <= 0:
        return 0, []
    c = 0.5 * (e[1:] + e[:-1])
    cand = [i for i in range(nb) if h[i] >= 1.5 * mean and h[i] == h[max(0, i - 2):i + 3].max()]
    peaks = []
    for i in cand:
        if peaks and i - peaks[-1] <= 2:
            continue
        if peaks and h[peaks[-1] + 1:i].min() >= 0.7 * min(h[i], h[peaks[-1]]):
            if h[i] > h[peaks[-1]]:
                peaks[-1] = i  # no dip between them: one layer, at the higher bin
            continue
        peaks.append(i)
    return len(peaks), [float(c[i]) for i in peaks]


def channel_k_vectors(width, gap, n):
    """The k vectors at which a channel's bulk order is measured, from its initial n = (nx, ny) staggered
    lattice (rows ay = gap/ny apart, x spacing ax = width/nx, every other row shifted by ax/2): the
    in-plane shell G+- = (2 pi/ax, +-pi/ay) and the rows' k, (0, 2 pi/ay). (For 24 x 10 in 24 x 15 the
    rows' k, 4.19, is the shortest reciprocal vector, G+- at 6.62 the next.) Returns {name: (kx, ky)}."""
    ax, ay = width / n[0], gap / n[1]
    return {"G+": (2 * np.pi / ax, np.pi / ay), "G-": (2 * np.pi / ax, -np.pi / ay), "rows": (0.0, 2 * np.pi / ay)}


def structure_factor(xy, ks):
    """S(k) = |sum_j exp(i k.r_j)|^2 / N of the positions xy (N x 2) at each k of ks (M x 2): ~N for a
    crystal with k in its reciprocal lattice, O(1) for a fluid."""
    xy = np.asarray(xy, dtype=float)
    ks = np.atleast_2d(np.asarray(ks, dtype=float))
    a = np.exp(1j * (xy @ ks.T)).sum(axis=0)
    return (np.abs(a) ** 2) / max(1, len(xy))


def k_grid(width, gap, kmin=3.0, kmax=8.0):
    """k vectors with kx a multiple of 2 pi/width (the periodic direction) and ky of pi/gap, kx >= 0,
    kmin <= |k| <= kmax: the grid over which the largest S(k) finds any crystal, not only the initial one."""
    kx = 2 * np.pi / width * np.arange(0, int(kmax * width / (2 * np.pi)) + 1)
    ky = np.pi / gap * np.arange(-int(kmax * gap / np.pi), int(kmax * gap / np.pi) + 1)
    K = np.array([(a, b) for a in kx for b in ky if kmin <= np.hypot(a, b) <= kmax and (a > 0 or b > 0)])
    return K


class ChannelStructure:
    """Samples a channel run's bulk structure: pass .sample to Driver.run(sim, sample=..., every=k). Each
    sample records t, S(k) at the initial lattice's k vectors (channel_k_vectors), over k_grid the largest
    S(k) with kx = 0 (layering: rows parallel to the walls) and with kx > 0 (order within and across the
    rows: a crystal) with their k, and the bulk y positions (for layer_peaks). .snapshot holds the last
    sample's particles (positions, velocities, internal_energy, types)."""

    def __init__(self, driver, width, gap, n, bin_width=0.25):
        self.d, self.width, self.gap, self.bin_width = driver, width, gap, bin_width
        self.kv = channel_k_vectors(width, gap, n)
        self.K = k_grid(width, gap)
        self.inplane = self.K[:, 0] > 1e-9
        self.t, self.S, self.rows, self.cryst, self.k_cryst, self.y, self.vy = [], [], [], [], [], [], []
        self.snapshot = None

    def sample(self, sim):
        parts = self.d.particles(sim, "positions", "velocities", "internal_energy", "types")
        if parts is None:
            return
        bulk = parts["types"] != WALL
        xy = parts["positions"][bulk]
        self.t.append(float(sim.time))
        self.vy.append(float(np.sqrt(np.mean(parts["velocities"][bulk, 1] ** 2))))
        self.S.append(structure_factor(xy, list(self.kv.values())))
        Sg = structure_factor(xy, self.K)
        self.rows.append(float(Sg[~self.inplane].max()))
        i = int(np.argmax(np.where(self.inplane, Sg, -1.0)))
        self.cryst.append(float(Sg[i]))
        self.k_cryst.append([float(v) for v in self.K[i]])
        self.y.append(xy[:, 1].copy())
        self.snapshot = parts

    def window(self, lo, hi):
        """The structure over the samples with lo <= t <= hi (None if none): the layer count and the
        layers' y (layer_peaks of the pooled histogram), the mean S at the initial lattice's k vectors and
        its largest in-plane value (G+-), the means of the largest layering S (kx = 0) and of the largest
        in-plane S (kx > 0), the k of the latter in the last sample, the mean rms v_y of the bulk (its
        thermal motion across the channel: ~0 when the bulk has come to rest), and n = the bulk count."""
        t = np.array(self.t)
        sel = np.flatnonzero((t >= lo - 1e-9) & (t <= hi + 1e-9))
        if not len(sel):
            return None
        n, peaks = layer_peaks(np.concatenate([self.y[i] for i in sel]), self.gap, self.bin_width)
        S = np.mean([self.S[i] for i in sel], axis=0)
        lattice = dict(zip(self.kv, map(float, S)))
        last = self.y[sel[-1]]
        occupancy = (np.bincount(np.argmin(np.abs(last[:, None] - np.array(peaks)[None, :]), axis=1),
                                 minlength=n).tolist() if n else [])
        return {"t_lo": float(lo), "t_hi": float(hi), "samples": len(sel), "n": len(self.y[sel[-1]]),
                "layers": n, "layer_y": peaks, "occupancy": occupancy,
                "layer_spacing": (peaks[-1] - peaks[0]) / (n - 1) if n >= 2 else None,
                "S_lattice": lattice, "S_lattice_max": max(v for k, v in lattice.items() if k != "rows"),
                "S_layering": float(np.mean([self.rows[i] for i in sel])),
                "S_crystal": float(np.mean([self.cryst[i] for i in sel])),
                "k_crystal": self.k_cryst[sel[-1]],
                "vy_rms": float(np.mean([self.vy[i] for i in sel]))}


def channel_state(w, crystal=0.6, partial=0.25, layered=0.2, still=1e-3):
    """A label for a window of ChannelStructure, from S_cryst / N (the largest in-plane S(k): rows in
    register with each other), S_layer / N (the largest S(k) with kx = 0: rows parallel to the walls) and
    the bulk's rms v_y:
      'crystal'                     S_cryst >= 0.6 N   (the perfect register gives 0.97 N)
      'layered, partly in register' S_cryst >= 0.25 N
      'layered'                     S_layer >= 0.2 N   (rows, each ordered along x, not in register)
      'disordered'                  otherwise
    prefixed 'static' when rms v_y < 1e-3 (the bulk has come to rest: no thermal motion), with the
    layer count. (N = 240: a fluid's S is O(1).)"""
    if w is None:
        return "-"
    N = max(1, w["n"])
    if w["S_crystal"] >= crystal * N:
        kind = "crystal"
    elif w["S_crystal"] >= partial * N:
        kind = "layered, partly in register"
    elif w["S_layering"] >= layered * N:
        kind = "layered"
    else:
        kind = "disordered"
    moving = w.get("vy_rms")
    return f"{'static ' if moving is not None and moving < still else ''}{kind}, {w['layers']} layers"


def _clean(o):
    """JSON-ready: numpy scalars and arrays as Python numbers and lists, NaN and infinity as null."""
    if isinstance(o, dict):
        return {str(k): _clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    if isinstance(o, np.ndarray):
        return _clean(o.tolist())
    if isinstance(o, np.generic):
        o = o.item()
    if isinstance(o, float) and not math.isfinite(o):
        return None
    return o

