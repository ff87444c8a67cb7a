"""spam: smoothed-particle applied mechanics and molecular dynamics on PETSc, from Python.

    import spam
    with spam.Simulation("share/scenes/periodic36.opts", ts_max_steps=100) as sim:
        sim.step(10)
        print(sim.time, sim.energies()["total"], sim.positions.shape)
        sim.solve()
        print(sim.summary()["figures"])

Configuration is PETSc options, handed over as text ("-spam_h 1.5"): Python never interprets them.
Each Simulation reads a private copy of PETSc's global options database plus its own options file
and options, so simulations in one process do not see each other's settings.

PETSc is started on first use (or by spam.initialize(args)); if petsc4py started it already, spam
uses that and leaves finalization to petsc4py. Calls marked collective must be made on every rank.
PETSc is not thread-safe: use a Simulation from one thread.
"""
import atexit
import contextlib
import os
import re
import shlex
import signal
import sys
import weakref

import numpy as np

from ._spam_cffi import ffi, lib


@ffi.def_extern()
def spam_py_write(text, n):
    """PETSc's printing to stdout, into sys.stdout as it is now (redirect_stdout, notebooks, pytest's capture)."""
    try:
        sys.stdout.write(ffi.string(text, n).decode("utf-8", "replace"))
    except Exception:  # printing must never fail a computation
        pass
    return 0

__version__ = "0.1"
__all__ = ["Error", "UnstableError", "Simulation", "Snapshot", "initialize", "finalize", "comm_world", "option",
           "memory_usage", "scenes", "scene_file", "parse_options", "read_options", "read_summary", "load", "gather"]


class Error(RuntimeError):
    """A failure inside spam or PETSc. str() is PETSc's message (it names the option to change),
    followed by the call chain; .message is the message alone and .code the PETSc error code."""

    def __init__(self, text, code=None):
        super().__init__(text)
        lines = text.split("\n")
        self.message = lines[0]
        self.frames = [ln.strip() for ln in lines[1:] if ln.strip()]
        self.code = code


class UnstableError(Error):
    """The library stopped the run as unstable (energy growth past -spam_blowup_energy or, with walls, of the energy
    balance's residual; a NaN; a particle through a wall; a jump past the Verlet skin; a state the EOS cannot hold).
    Raised by step(), run() and solve() once the run has stopped; the simulation stays open and whole: after solve()
    its figures and -spam_summary are written (summary()["status"] == "unstable"), and snapshot(), write() and
    checkpoint() show the state at the step that broke. Attributes: step (the step at which it broke), particle
    (the id to blame, -1 when none is), quantity (x, vy, e, E, energy_balance_residual, speed, ...), value (its
    value; NaN for a NaN) and why (the reason in words), as the figures unstable_step, unstable_particle,
    unstable_quantity, unstable_value and unstable_why give them."""

    def __init__(self, text, step=None, particle=None, quantity=None, value=None, why=None):
        super().__init__(text)
        self.step, self.particle, self.quantity, self.value, self.why = step, particle, quantity, value, why


_MSG_LEN = 4096
_PetscInt = np.dtype(f"i{ffi.sizeof('PetscInt')}")  # 32 or 64 bits, as PETSc was configured


def _check(rc):
    if rc:
        buf = ffi.new("char[]", _MSG_LEN)
        code = lib.spam_last_error(buf, _MSG_LEN)
        text = ffi.string(buf).decode(errors="replace") or f"PETSc error {rc}"
        raise Error(text, code or rc)


def _call(fn, *args, options=ffi.NULL):
    """Call a PETSc-style function of spam.h (or of the shim) with the shim's error handler around it: a nonzero
    code raises Error with PETSc's message. options: the database whose option a bad value's message names."""
    _check(lib.spam_py_begin(options))
    try:
        rc = fn(*args)
    except BaseException:  # an argument cffi refused: the call never ran
        lib.spam_py_end(0)
        raise
    _check(lib.spam_py_end(rc))


def _out(ctype, fn, *args):
    """Call fn(*args, out) with one output argument of type ctype (e.g. "PetscInt") and return its value."""
    out = ffi.new(ctype + " *")
    _call(fn, *args, out)
    return out[0]


def _take_string(pp):
    """Decode and free a string PETSc allocated."""
    text = ffi.string(pp[0]).decode() if pp[0] != ffi.NULL else ""
    _call(lib.SpamPyFree, pp[0])
    return text


# ------------------------------------------------------------------ PETSc lifecycle

_live = weakref.WeakSet()  # open simulations, closed before PETSc is finalized at exit
_atexit_registered = False


def _petsc_state():
    i, f, s = ffi.new("int *"), ffi.new("int *"), ffi.new("int *")
    _check(lib.spam_petsc_state(i, f, s))
    return bool(i[0]), bool(f[0]), bool(s[0])


def initialize(args=None):
    """Start PETSc for spam, once per process; later calls only add options.

    args: PETSc command-line options, a list (e.g. sys.argv[1:]) or a string ("-malloc_debug -log_view").
    If PETSc is already running (petsc4py imported and initialized first), spam uses it as it is and
    args go into its global options database; options read at PetscInitialize only (-log_view,
    -malloc_debug) then have no effect. Returns True if spam started PETSc."""
    global _atexit_registered
    if isinstance(args, str):
        args = shlex.split(args)
    argv = ["spam"] + [str(a) for a in args] if args else []
    cargs = [ffi.new("char[]", a.encode()) for a in argv]  # the C side copies them
    _check(lib.spam_initialize(len(cargs), ffi.new("char *[]", cargs) if cargs else ffi.NULL))
    # what C prints to stdout goes through sys.stdout; SPAM_C_STDOUT=1 keeps the C stream
    lib.spam_print_through_python(0 if os.environ.get("SPAM_C_STDOUT") == "1" else 1)
    if not _atexit_registered:
        atexit.register(_at_exit)
        _atexit_registered = True
    return _petsc_state()[2]


def _ensure_initialized():
    running, finalized, _ = _petsc_state()
    if finalized:
        raise Error("PETSc has been finalized in this process")
    if not running or not _atexit_registered:
        initialize()


def finalize():
    """Close every open simulation, then PetscFinalize if spam started PETSc (never petsc4py's)."""
    failure = None
    for sim in list(_live):
        try:
            sim.close()
        except Error as exc:  # finalize anyway; report the first failure afterwards
            failure = failure or exc
    _check(lib.spam_finalize())
    if failure:
        raise failure


def _at_exit():
    try:
        finalize()
    except Error as exc:  # nothing to raise to at exit
        print(f"spam: at exit: {exc}", file=sys.stderr)


def comm_world():
    """(rank, size) of PETSC_COMM_WORLD, the communicator of every Simulation."""
    _ensure_initialized()
    r, s = ffi.new("int *"), ffi.new("int *")
    _call(lib.SpamPyCommWorld, r, s)
    return r[0], s[0]


def memory_usage():
    """Bytes PETSc has allocated now (0 unless PETSc was started with -malloc_debug)."""
    _ensure_initialized()
    return _out("PetscLogDouble", lib.PetscMallocGetCurrentUsage)


def _option_get(options, name):
    value = ffi.new("char[]", _MSG_LEN)
    found = ffi.new("PetscBool *")
    _call(lib.SpamPyOptionGet, options, name.encode(), value, _MSG_LEN, found)
    return ffi.string(value).decode() if found[0] else None


def option(name):
    """The value of an option in PETSc's global database ('' for a flag), None if unset."""
    _ensure_initialized()
    return _option_get(ffi.NULL, name)


# ------------------------------------------------------------------ options as text

# keyword arguments with these prefixes are PETSc's own (or already spam's) and are passed as they are
_UNPREFIXED = ("ts_", "log_", "options_", "spam_")
_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(:[A-Za-z0-9]+[A-Za-z0-9_]*)?$")  # A:B: a pair of types (-spam_potential_atom:argon)


def _format_value(value):
    if value is None:
        return ""  # a flag
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)  # shortest text that reads back as the same double
    if isinstance(value, (list, tuple, np.ndarray)):
        # PETSc arrays: -spam_lattice_n 6,6; numbers and bools only, so that no element can bring a comma,
        # a blank or a quote of its own (names go as one comma-separated string: spam_headline="a,b")
        for v in (value.tolist() if isinstance(value, np.ndarray) else value):
            if isinstance(v, np.generic):
                v = v.item()
            if not isinstance(v, (bool, int, float)):
                raise ValueError(f"option list values take numbers or bools, not {type(v).__name__} {v!r}: "
                                 f"give names as one comma-separated string")
        return ",".join(_format_value(v) for v in value)
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if isinstance(value, str):
        if '"' in value:
            raise ValueError(f"option values cannot contain a double quote: {value!r}")
        return f'"{value}"' if (not value or any(c.isspace() for c in value)) else value
    raise TypeError(f"cannot pass a {type(value).__name__} as a PETSc option value")


def _format_options(options, kw):
    """('-key value' text, [names]) from a dict of option names (spam_h, -ts_dt; None: a bare flag) and
    keyword arguments (h -> -spam_h; ts_*, log_*, options_*, spam_* unchanged; None is an error: it would
    otherwise leave the option at its default without a word)."""
    items = []
    for key, value in (options or {}).items():
        items.append((str(key).lstrip("-"), value))
    for key, value in kw.items():
        name = key if key.startswith(_UNPREFIXED) else "spam_" + key
        if value is None:
            raise ValueError(f"keyword {key}=None: give a value (None does not mean the default: leave the keyword out for that; "
                             f"a bare flag is options={{{name!r}: None}})")
        items.append((name, value))
    words = []
    for key, value in items:
        if not _KEY.match(key):
            raise ValueError(f"not a PETSc option name: {key!r}")
        text = _format_value(value)
        words.append(f"-{key} {text}" if text else f"-{key}")
    return " ".join(words), [key for key, _ in items]


_TYPES = {"fluid": 0, "atom": 1, "wall": 2}


def _particle_arrays(particles, types=None):
    """Contiguous copies of Simulation(particles=dict(x=..., v=..., e=..., id=..., type=..., group=...)):
    x is n x dim (required); v n x dim; e, id, type (0/1/2/... or "fluid"/"atom"/"wall" and the names of
    spam_types, the comma list `types`) and group n each."""
    names = dict(_TYPES)
    if types:
        names = {t: k for k, t in enumerate(str(types).split(","))}
    if not isinstance(particles, dict):
        raise TypeError("particles must be a dict of arrays: x (n x dim), and optionally v, e, id, type, group")
    unknown = set(particles) - {"x", "v", "e", "id", "type", "group"}
    if unknown:
        raise ValueError(f"particles: unknown arrays {sorted(unknown)}; the arrays are x, v, e, id, type, group")
    if particles.get("x") is None:
        raise ValueError("particles needs x, the positions (n x dim)")
    x = np.ascontiguousarray(particles["x"], dtype=np.float64)
    if x.ndim == 1:
        x = x.reshape(-1, 1)
    if x.ndim != 2 or not 1 <= x.shape[1] <= 3:
        raise ValueError(f"particles: x must be n x dim with dim 1, 2 or 3, got shape {x.shape}")
    n, dim = x.shape
    out = {"n": n, "dim": dim, "x": x}
    shapes = {"v": (n, dim), "e": (n,), "id": (n,), "type": (n,), "group": (n,)}
    dtypes = {"v": np.float64, "e": np.float64, "id": np.int64, "type": np.intc, "group": np.intc}
    for key, shape in shapes.items():
        a = particles.get(key)
        if a is None:
            continue
        if key == "type" and np.asarray(a).dtype.kind in "US":
            try:
                a = [names[t] for t in np.asarray(a).tolist()]
            except KeyError as err:
                raise ValueError(f"particles: type {err.args[0]!r} is not one of {', '.join(names)}") from None
        a = np.asarray(a)
        if a.size == n * (dim if key == "v" else 1):
            a = a.reshape(shape)
        if a.shape != shape:
            raise ValueError(f"particles: {key} must have shape {shape}, got {a.shape}")
        if key in ("id", "type", "group") and a.dtype.kind == "f" and not np.all(a == np.round(a)):
            raise ValueError(f"particles: {key} must hold whole numbers")
        out[key] = np.ascontiguousarray(a, dtype=dtypes[key])
    return out


_BOX_FORMS = ("box takes (lo, hi) with lo and hi the corners, dim values each (box=([0, 0], [12, 12])); "
              "dict(lo=..., hi=..., periodic=...) (periodic: dim bools; default the file's, else all periodic); "
              "or dict(L=..., periodic=...), a box of lengths L centred on the origin, [-L/2, L/2) along each "
              "direction, as HOOMD's boxes")


def _box_options(box, dim=None):
    """box=(lo, hi), dict(lo=..., hi=..., periodic=...) or dict(L=..., periodic=...) (centred on the origin) ->
    spam_box_lo, spam_box_hi, spam_periodic. dim: the particles' dimension when known. Errors name box=."""
    periodic = None
    if isinstance(box, dict):
        unknown = set(box) - {"lo", "hi", "L", "periodic"}
        if unknown:
            raise ValueError(f"box: unknown keys {sorted(unknown)}: {_BOX_FORMS}")
        if "L" in box:
            if "lo" in box or "hi" in box:
                raise ValueError(f"box: give L or lo and hi, not both: {_BOX_FORMS}")
            L = np.atleast_1d(np.asarray(box["L"], dtype=np.float64))
            lo, hi = -0.5 * L, 0.5 * L
        elif "lo" in box and "hi" in box:
            lo, hi = box["lo"], box["hi"]
        else:
            raise ValueError(f"box: dict(lo=..., hi=...) needs both corners: {_BOX_FORMS}")
        periodic = box.get("periodic")
    else:
        try:
            lo, hi = box
        except (TypeError, ValueError):
            raise ValueError(f"box={box!r}: {_BOX_FORMS}") from None
    try:
        lo = np.atleast_1d(np.asarray(lo, dtype=np.float64))
        hi = np.atleast_1d(np.asarray(hi, dtype=np.float64))
    except (TypeError, ValueError):
        raise ValueError(f"box={box!r}: the corners must be numbers; {_BOX_FORMS}") from None
    if lo.ndim != 1 or lo.shape != hi.shape:
        raise ValueError(f"box={box!r}: lo and hi must have the same number of values; {_BOX_FORMS}")
    if dim is not None and len(lo) != dim:
        what = " (two numbers are read as lo and hi, not as lengths: for lengths say dict(L=...))" if len(lo) == 1 else ""
        raise ValueError(f"box={box!r} gives corners of {len(lo)} value(s) for {dim}-dimensional particles{what}; {_BOX_FORMS}")
    if not np.all(hi > lo):
        what = " (two numbers are read as lo and hi, not as lengths: for lengths say dict(L=...))" if len(lo) == 1 else ""
        raise ValueError(f"box={box!r}: hi must exceed lo in every direction, got lo = {lo.tolist()}, hi = {hi.tolist()}"
                         f"{what}; {_BOX_FORMS}")
    out = {"spam_box_lo": [float(v) for v in lo], "spam_box_hi": [float(v) for v in hi]}
    if periodic is not None:
        periodic = np.atleast_1d(periodic)
        if len(periodic) != len(lo):
            raise ValueError(f"box: periodic takes {len(lo)} bools (one per direction), got {periodic.tolist()}; {_BOX_FORMS}")
        out["spam_periodic"] = [bool(p) for p in periodic]
    return out


# What the C side's messages call the options that Simulation's keywords set: the messages are rewritten to name
# the keyword the user wrote (first match wins; (keyword, C text, Python text)).
_KEYWORD_TEXT = [
    ("box", "-spam_box_lo and -spam_box_hi with", "box=(lo, hi) (-spam_box_lo, -spam_box_hi) with"),
    ("box", "(-spam_box_lo, -spam_box_hi)", "(box=)"),
    ("box", "-spam_box_hi must exceed -spam_box_lo", "box=: hi must exceed lo"),
    ("box", "-spam_periodic", "box=dict(periodic=...) (-spam_periodic)"),
    ("box", "-spam_box_lo", "box= (its lo, -spam_box_lo)"),
    ("box", "-spam_box_hi", "box= (its hi, -spam_box_hi)"),
    ("particles", "SpamSimSetParticles() (Python: Simulation(particles=...))", "particles="),
    ("particles", "by SpamSimSetParticles() and by -spam_particles_file", "by particles= and by -spam_particles_file"),
    ("particles", "SpamSimSetParticles()", "particles="),
    ("particles_file", "-spam_particles_file", "particles="),
    ("restart", "-spam_restart", "restart="),
]


def _keyword_error(err, keywords):
    """err (spam.Error) with the C option names of the keywords used (box, particles, particles_file, restart)
    replaced by the keywords; err itself if nothing changes."""
    text = str(err)
    first, sep, rest = text.partition("\n")
    new, done = first, set()
    for key, c_text, py_text in _KEYWORD_TEXT:
        if key in keywords and key not in done and c_text in new:
            new = new.replace(c_text, py_text)
            done.add(key)
    if new == first:
        return err
    out = type(err)(new + sep + rest, err.code)
    out.__dict__.update({k: v for k, v in err.__dict__.items() if k not in ("message", "frames", "code")})
    return out


# ------------------------------------------------------------------ options text, files, frames


def _is_option_name(word):
    """PETSc's rule (PetscOptionsValidKey): a word is an option's name when it starts with one or two dashes and a
    letter (or _) and is not a number: -spam_h and --spam_h are names; -30,-30, -1e-3, -.5, -inf and -nan are values."""
    if len(word) < 2 or word[0] != "-":
        return False
    rest = word[2:] if word.startswith("--") else word[1:]
    if not rest or not (rest[0].isalpha() or rest[0] == "_"):
        return False
    try:
        float(word.split(",")[0])
        return False  # -inf, -nan, -infinity (and -inf,-inf)
    except ValueError:
        return True


def parse_options(text, quotes=True):
    """PETSc options text -> {name: value}: '-spam_h 1.8 -spam_box_lo -30,-30 -flag' gives {'spam_h': '1.8',
    'spam_box_lo': '-30,-30', 'flag': None} (names without the dash; values as text; None for a flag, as
    Simulation(options=...) takes one). A word is a name when it starts with a dash and a letter and is not a number
    (PETSc's rule), so negative numbers, -inf and -nan are values.

    quotes=True (text a user typed, e.g. a driver's --petsc): words are split as a shell does, so a value with
    blanks is quoted ("-spam_name 'my run'"), and a second value after a name is a ValueError. quotes=False (text a
    run recorded, PETSc's PetscOptionsGetAll(), which never quotes): words are split at blanks and the words after a
    name up to the next name are its value, joined by single blanks ("-spam_name my run" -> 'my run')."""
    words = shlex.split(text or "") if quotes else (text or "").split()
    out, key = {}, None
    for w in words:
        if _is_option_name(w):
            key = w.lstrip("-")
            out[key] = None
        elif key is not None and out[key] is None:
            out[key] = w
        elif key is not None and not quotes:
            out[key] += " " + w
        else:
            raise ValueError(f"{w!r} is not an option name or the value of one (quote a value with blanks)")
    return out


_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def _h5py():
    try:
        import h5py
    except ImportError as exc:  # Debian: python3-h5py-mpi (the HDF5 libspam uses)
        raise ImportError("reading spam's HDF5 files from Python needs h5py (apt-get install python3-h5py-mpi)") from exc
    return h5py


def _attr_text(value):
    """An HDF5 string attribute (fixed-length bytes, numpy.bytes_, or str) as str."""
    if isinstance(value, np.ndarray):
        value = value.item() if value.shape == () else value.tolist()[0]
    if isinstance(value, (bytes, np.bytes_)):
        return bytes(value).rstrip(b"\0").decode("utf-8", "replace")
    return str(value)


def read_options(file):
    """The options a run recorded in one of its files, as {name: value} of str (names without the dash; '' for a
    flag, as sim.option() gives): an HDF5 frame file (-spam_output, sim.write()), an HDF5 checkpoint
    (-spam_checkpoint, sim.checkpoint()) or a JSON summary (-spam_summary). The HDF5 files hold the whole options
    database as PETSc's text in the root attribute "options"; the summary holds it as its "options" object (where
    a flag is true, and a value with blanks keeps its first word only: the HDF5 files keep it whole). Values that
    start with a dash (-spam_box_lo -30,-30) are values (parse_options). Not collective; ValueError for a file of
    another kind."""
    path = os.fspath(file)
    with open(path, "rb") as fh:
        head = fh.read(8)
    if head == _HDF5_SIGNATURE:
        with _h5py().File(path, "r") as f:
            if "options" not in f.attrs:
                raise ValueError(f"{path}: an HDF5 file without spam's \"options\" attribute (not a spam frame file or checkpoint)")
            text = _attr_text(f.attrs["options"])
        return {k: ("" if v is None else v) for k, v in parse_options(text, quotes=False).items()}
    import json
    try:
        with open(path) as fh:
            data = json.load(fh)
    except (UnicodeDecodeError, ValueError):
        raise ValueError(f"{path} is neither a spam HDF5 file (-spam_output, -spam_checkpoint) nor a JSON summary "
                         f"(-spam_summary)") from None
    if not isinstance(data, dict) or not isinstance(data.get("options"), dict):
        raise ValueError(f"{path}: a JSON file without a summary's \"options\" object (not a -spam_summary file)")
    return {str(k): ("" if v is True else str(v)) for k, v in data["options"].items()}


def _with_status(summary):
    """Add the top-level "status" and "stopped" (see Simulation.summary) to a summary dict; returns it."""
    figures = summary.get("figures") or {}
    stopped = figures.get("stopped")
    if stopped is not None and str(stopped).startswith("no"):  # "no: continued to the end"
        stopped = None
    if figures.get("unstable") == 1:
        status = "unstable"
    elif stopped is not None:
        status = "stopped"
    elif "unstable" in figures or "ensemble_unstable_members" in figures:  # set when the figures are computed
        status = "finished"
    else:
        status = "running"
    summary["status"], summary["stopped"] = status, stopped
    return summary


def read_summary(file):
    """A -spam_summary JSON file as a dict, with the top-level "status" and "stopped" that Simulation.summary()
    adds (the file itself has the stop under figures["stopped"] only)."""
    import json
    with open(os.fspath(file)) as fh:
        return _with_status(json.load(fh))


def gather(array):
    """The rows of a per-particle array (n_local x ...) from every rank, concatenated in rank order, on every rank
    (collective on PETSC_COMM_WORLD; a new array of the input's dtype). Carried as float64, so integers are exact
    below 2^53. With one rank, a copy."""
    _ensure_initialized()
    a = np.ascontiguousarray(array)
    shape, dtype = a.shape[1:], a.dtype
    flat = np.ascontiguousarray(a, dtype=np.float64).ravel()
    _, size = comm_world()
    if size == 1:
        return a.copy()
    counts = ffi.new("int[]", size)
    _call(lib.SpamPyAllgatherCounts, int(flat.size), counts)
    total = sum(counts[r] for r in range(size))
    out = np.empty(total, dtype=np.float64)
    _call(lib.SpamPyAllgatherReals, ffi.cast("PetscReal *", ffi.from_buffer(flat)) if flat.size else ffi.NULL,
          int(flat.size), ffi.cast("PetscReal *", ffi.from_buffer(out)) if total else ffi.NULL, counts)
    return out.reshape((-1,) + shape).astype(dtype)


class Snapshot:
    """One frame of a run as numpy arrays: every particle (not this rank's only), sorted by id, as HOOMD's snapshots.
    Made by Simulation.snapshot() (collective; the whole frame on every rank) and spam.load(file, frame).

      n, dim          the particle count and the dimension
      time, step      the frame's time and step number
      positions       (n, dim) unwrapped positions (the state's, continuous in time; snapshot.wrapped() folds them)
      velocities      (n, dim)
      internal_energy (n,) the specific internal energy e (also as snapshot.e)
      density         (n,) the density sum at the frame
      ids, types      (n,) int64 ids (ascending) and int32 types (0 smoothed particle, 1 atom, 2 wall, 3... yours)
      groups          (n,) int32 wall groups (1, 2, ... for a wall's particles, else 0); None from a Simulation
      box_lo, box_hi  (dim,) the box's corners; box is (box_lo, box_hi)
      periodic        (dim,) bool
      energies        dict: kinetic, internal, potential, total (and momentum from a Simulation)

    Simulation(particles=snapshot) starts a run from it (its box too, unless box= is given)."""

    def __init__(self, **fields):
        self.__dict__.update(fields)

    @property
    def e(self):
        """The specific internal energy (internal_energy)."""
        return self.internal_energy

    @property
    def box(self):
        """(box_lo, box_hi)."""
        return self.box_lo, self.box_hi

    def wrapped(self):
        """The positions folded into [lo, hi) along the periodic directions (a new array)."""
        x = self.positions.copy()
        L = self.box_hi - self.box_lo
        for k in range(self.dim):
            if self.periodic[k]:
                x[:, k] = self.box_lo[k] + np.mod(x[:, k] - self.box_lo[k], L[k])
        return x

    def particles(self):
        """The arrays as Simulation(particles=...) takes them: dict(x, v, e, id, type[, group])."""
        out = dict(x=self.positions, v=self.velocities, e=self.internal_energy, id=self.ids, type=self.types)
        if self.groups is not None:
            out["group"] = self.groups
        return out

    def box_dict(self):
        """The box as Simulation(box=...) takes it: dict(lo=, hi=, periodic=)."""
        return dict(lo=self.box_lo, hi=self.box_hi, periodic=self.periodic)

    def __repr__(self):
        return f"<spam.Snapshot {self.n} particles, {self.dim}D, step {self.step}, t {self.time:g}>"


def load(file, frame=-1):
    """Frame `frame` of an HDF5 particle file (-spam_output, sim.write()) as a Snapshot, sorted by id: 0 the first,
    -1 (the default) the last, -2 the one before, ... (the file's frame_NNNNNN groups in order). Positions are the
    file's position_unwrapped (the state's, bit for bit). Not collective (each rank reads the file); IndexError for
    a frame the file does not have, ValueError for a file that is not spam's particle output."""
    path = os.fspath(file)
    with _h5py().File(path, "r") as f:
        fmt = _attr_text(f.attrs["format"]) if "format" in f.attrs else ""
        if fmt != "spam-particles":
            raise ValueError(f"{path} is not spam's particle output (format {fmt or 'none'}, not spam-particles): "
                             f"write one with -spam_output or sim.write(); a checkpoint restarts with restart=")
        frames = sorted(k for k in f if k.startswith("frame_"))
        if not frames:
            raise ValueError(f"{path} has no frame_NNNNNN groups")
        k = int(frame)
        if not -len(frames) <= k < len(frames):
            raise IndexError(f"{path} has {len(frames)} frame(s) (0 .. {len(frames) - 1}, or -1 .. -{len(frames)}): no frame {frame}")
        g = f[frames[k]]
        dim = int(f.attrs["dim"])
        ids = np.asarray(g["id"][()], dtype=np.int64)
        o = np.argsort(ids, kind="stable")
        x = g["position_unwrapped"][()] if "position_unwrapped" in g else g["position"][()]
        snap = Snapshot(
            n=len(ids), dim=dim, time=float(g.attrs["time"]), step=int(g.attrs["step"]),
            positions=np.asarray(x, dtype=np.float64).reshape(len(ids), -1)[o, :dim],
            velocities=np.asarray(g["velocity"][()], dtype=np.float64).reshape(len(ids), -1)[o, :dim],
            internal_energy=np.asarray(g["internal_energy"][()], dtype=np.float64)[o],
            density=np.asarray(g["density"][()], dtype=np.float64)[o] if "density" in g else None,
            ids=ids[o], types=np.asarray(g["type"][()], dtype=np.int32)[o],
            groups=np.asarray(g["wall_group"][()], dtype=np.int32)[o] if "wall_group" in g else None,
            box_lo=np.asarray(f.attrs["box_lo"], dtype=np.float64)[:dim], box_hi=np.asarray(f.attrs["box_hi"], dtype=np.float64)[:dim],
            periodic=np.asarray(f.attrs["periodic"]).astype(bool)[:dim],
            energies={k: float(g.attrs["energy_" + k]) for k in ("kinetic", "internal", "potential", "total") if "energy_" + k in g.attrs},
            file=path, frame=frames[k])
    return snap


# ------------------------------------------------------------------ "did you mean" for misspelled options

# PETSc's TS options the scenes and the README use (spam's own options are found in its sources)
_TS_OPTIONS = ["ts_type", "ts_dt", "ts_max_steps", "ts_max_time", "ts_rk_type", "ts_adapt_type", "ts_rtol", "ts_atol",
               "ts_exact_final_time", "ts_max_reject", "ts_max_snes_failures", "ts_adapt_dt_min", "ts_adapt_dt_max",
               "ts_monitor", "ts_view", "ts_time_step", "ts_init_time", "log_view", "options_left"]
_known = None


def _known_options():
    """Option names (without the dash) that spam reads: the -spam_* and -ts_* literals of libspam's sources (the
    source tree of this build or checkout, $SPAM_SOURCE_DIR; none for an installed package without it) and PETSc's
    usual TS options. Read once."""
    global _known
    if _known is None:
        names = set(_TS_OPTIONS)
        roots = []
        if os.environ.get("SPAM_SOURCE_DIR"):
            roots.append(os.environ["SPAM_SOURCE_DIR"])
        try:
            from . import _paths
            roots.append(_paths.SOURCE_DIR)
        except ImportError:
            pass
        roots.append(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", ".."))
        lit = re.compile(r'"-((?:spam|ts)_[A-Za-z0-9_]*[A-Za-z0-9])[" ]')
        for root in roots:
            src = os.path.join(root, "libspam", "src")
            if not os.path.isdir(src):
                continue
            for top, _, files in os.walk(src):
                for f in files:
                    if f.endswith(".c"):
                        with open(os.path.join(top, f), errors="replace") as fh:
                            names.update(lit.findall(fh.read()))
            break
        _known = sorted(names)
    return _known


def _did_you_mean(err, keyword_names, options=None):
    """err with, for each option its message says nothing read (SpamOptionsCheckUnused's "-a is given but nothing
    read it"), the keyword the user wrote and the known options closest to it (difflib); err itself otherwise."""
    import difflib
    first, sep, rest = str(err).partition("\n")
    m = re.match(r"^(.*?)\s+(?:is|are) given but nothing read", first)
    if not m:
        return err
    hints = []
    for word in m.group(1).split():
        name = word.strip(",").lstrip("-")
        if not name:
            continue
        keyword = keyword_names.get(name)
        close = [c for c in difflib.get_close_matches(name, _known_options(), n=3, cutoff=0.75) if c != name]
        if not close:
            continue
        def spell(opt):
            if keyword is not None and keyword == name:  # the keyword kept its name (spam_*, ts_*)
                return f"{opt}="
            if keyword is not None:
                return f"{opt[5:] if opt.startswith('spam_') else opt}= (-{opt})"
            return f"-{opt}"
        given = f"keyword {keyword}= (-{name})" if keyword is not None else f"-{name}"
        hints.append(f"{given}: did you mean {' or '.join(spell(c) for c in close)}?")
    if not hints:
        return err
    out = type(err)(first + " " + "; ".join(hints) + sep + rest, err.code)
    return out


# ------------------------------------------------------------------ scenes by name


def _scene_dirs():
    """Where scene files are looked for, in order: $SPAM_SCENES (directories, os.pathsep-separated),
    $SPAM_SOURCE_DIR/share/scenes, the source tree of a CMake build, the package's own copy (installed
    with pip), the checkout around bindings/python/spam, ./share/scenes."""
    dirs = [d for d in os.environ.get("SPAM_SCENES", "").split(os.pathsep) if d]
    if os.environ.get("SPAM_SOURCE_DIR"):
        dirs.append(os.path.join(os.environ["SPAM_SOURCE_DIR"], "share", "scenes"))
    try:
        from . import _paths  # written by CMake into the build tree
        dirs.append(os.path.join(_paths.SOURCE_DIR, "share", "scenes"))
    except ImportError:
        pass
    here = os.path.dirname(os.path.abspath(__file__))
    dirs.append(os.path.join(here, "share", "scenes"))  # an installed package carries them (setup.py)
    dirs.append(os.path.join(here, "..", "..", "..", "share", "scenes"))  # bindings/python/spam in a checkout
    dirs.append(os.path.join(os.getcwd(), "share", "scenes"))
    out = []
    for d in dirs:
        d = os.path.abspath(d)
        if os.path.isdir(d) and d not in out:
            out.append(d)
    return out


def scenes():
    """The scene names found (share/scenes/NAME.opts), each with its file: {name: path}."""
    found = {}
    for d in _scene_dirs():
        for f in sorted(os.listdir(d)):
            if f.endswith(".opts"):
                found.setdefault(f[:-5], os.path.join(d, f))
    return found


def scene_file(name):
    """The options file of scene NAME (the first found in the scene directories), or ValueError
    naming the scenes there are."""
    known = scenes()
    if name not in known:
        raise ValueError(f"unknown scene {name!r}: the scenes are {', '.join(sorted(known)) or '(none found)'} "
                         f"(looked in {', '.join(_scene_dirs()) or 'no directory'}; set SPAM_SCENES to add one)")
    return known[name]


# ------------------------------------------------------------------ the simulation

def _any_rank(flag):
    """True on every rank when flag is true on some rank (collective)."""
    return bool(_out("int", lib.SpamPyCommAny, 1 if flag else 0))


class _StateView:
    """sim.view(): zero-copy read-only arrays of a simulation's state, valid inside its with-block."""

    def __init__(self, sim):
        self._sim = sim

    def __enter__(self):
        self._sim._views = getattr(self._sim, "_views", 0) + 1
        self._u = self._sim._state_view()
        self._d = self._sim.dim
        return self

    def __exit__(self, *exc):
        self._sim._views -= 1
        self._u = None
        return False

    def _arr(self):
        if self._u is None:
            raise Error("the view's with-block has ended: its arrays are no longer valid")
        return self._u

    @property
    def state(self):
        """(nlocal, 2 dim + 1) read-only view: positions, velocities, e."""
        return self._arr()[:, :2 * self._d + 1]

    @property
    def positions(self):
        """(nlocal, dim) read-only view of the positions."""
        return self._arr()[:, :self._d]

    @property
    def velocities(self):
        """(nlocal, dim) read-only view of the velocities."""
        return self._arr()[:, self._d:2 * self._d]

    @property
    def internal_energy(self):
        """(nlocal,) read-only view of e."""
        return self._arr()[:, 2 * self._d]


class Simulation:
    """One spam run: SpamSimCreate, options, SpamSimSetFromOptions; set-up happens on first need.

    Simulation(options_file=None, options=None, scene=None, **kw)
      options_file  a PETSc options file (a scene, e.g. share/scenes/periodic36.opts)
      scene         a scene by name, e.g. "couette": its file from spam.scenes() (scene files include
                    each other by paths relative to themselves); -spam_scene, the scene *type*
                    (lattice, channel), is spam_scene="..."
      options       a dict of option names without or with the dash: {"spam_h": 1.5, "ts_max_steps": 100}
      **kw          h=1.5 means -spam_h 1.5; ts_dt=0.05 means -ts_dt 0.05 (ts_, log_, options_ and
                    spam_ names are passed unchanged); True/False -> true/false, lists -> comma-separated
                    arrays; None is an error (in options, None is a bare flag: {"log_view": None}).
      particles     your own particles (the particles scene, -spam_scene particles): a dict of arrays
                    dict(x=..., v=..., e=..., id=..., type=..., group=...) (x n x dim is required; v n x dim;
                    e, id, type and group n each; type 0/1/2/... or the names "fluid", "atom", "wall" and those
                    of spam_types; group a wall particle's wall 1, 2, ...; rank 0's arrays are read), a Snapshot
                    (sim.snapshot(), spam.load(): its box too unless box= is given), or a file name: a frame of
                    spam's HDF5 output or an extended-XYZ file (-spam_particles_file; spam_particles_frame=k picks
                    the frame, the last by default)
      box           the particles' box: (lo, hi), the corners with dim values each; dict(lo=..., hi=...,
                    periodic=...) (periodic: dim bools, default the file's, else periodic everywhere); or
                    dict(L=..., periodic=...), lengths L centred on the origin ([-L/2, L/2), HOOMD's convention).
                    box=[12, 12] is read as lo = 12, hi = 12 and refused: say dict(L=[12, 12]) for lengths
      restart       a checkpoint (Simulation.checkpoint(), -spam_checkpoint): -spam_restart; give the options
                    of the run that wrote it, and the run continues from its state (SpamSimCheckpoint)
    Later sources win: the global database, then scene, then options_file, then options, then keywords.
    Options files are read by spam (includes relative to the including file; an option given twice
    in one file, or an include cycle, is an error).
    Bad options raise spam.Error here or at set-up, with a message naming the option. An option given
    in options or as a keyword that nothing has read at set-up (a misspelling) is a spam.Error too,
    unless spam_unused="warn" or "ignore"; unused options of the files are left to unused_options().

    Arrays: positions, velocities, internal_energy, state, density, ids and types are copies of this
    rank's particles, in the swarm's order (sort by ids to compare runs). Zero-copy read-only views of
    the state exist inside `with sim.view() as v:` only, while stepping is refused.

    Collective calls (step, run, solve, energies, density, write, set_state, summary, snapshot, ...) must be
    made on every rank, in the same order: a call made on one rank only waits for the others forever.

    A run the library stops as unstable raises spam.UnstableError from step(), run() and solve(); errors about
    particles= and box= name those keywords, and a misspelled keyword is named with the options it is close to.
    """

    def __init__(self, options_file=None, options=None, scene=None, particles=None, box=None, restart=None, **kw):
        self._sp = None  # SpamSim *, PetscOptions *: the simulation and its private options database
        self._op = None
        self._setup = False
        given = None
        self._keywords = set()  # the keywords whose C options error messages are to name as keywords
        if isinstance(particles, Snapshot):
            if box is None:
                box = particles.box_dict()
            particles = particles.particles()
        if restart is not None:
            self._keywords.add("restart")
        if particles is not None:
            self._keywords.add("particles_file" if isinstance(particles, (str, os.PathLike)) else "particles")
        if box is not None:
            self._keywords.add("box")
        if restart is not None:
            kw = dict(kw)
            kw["spam_restart"] = os.path.abspath(os.fspath(restart))
        if isinstance(particles, (str, os.PathLike)):  # a file: spam's HDF5 frames or extended XYZ
            if os.fspath(particles).lower().endswith((".h5", ".hdf5", ".xyz", ".extxyz")) and not os.path.isfile(particles):
                # (another name: the library's message names the formats)
                raise FileNotFoundError(f"particles={os.fspath(particles)!r}: no such file (a frame file of -spam_output "
                                        f"or sim.write(), or extended XYZ)")
            kw = dict(kw)
            kw.setdefault("spam_scene", "particles")
            kw["spam_particles_file"] = os.path.abspath(os.fspath(particles))
        elif particles is not None:
            types = kw.get("spam_types", options.get("spam_types") if isinstance(options, dict) else None)  # names
            given = _particle_arrays(particles, types)
            kw = dict(kw)
            kw.setdefault("spam_scene", "particles")
            kw.setdefault("spam_dim", given["dim"])
        if box is not None:
            kw = dict(kw)
            kw.update(_box_options(box, given["dim"] if given is not None else None))
        self._keyword_names = {(k if k.startswith(_UNPREFIXED) else "spam_" + k): k for k in kw}  # option -> keyword
        text, self._given = _format_options(options, kw)  # reject bad names before creating anything
        scene_path = scene_file(scene) if scene is not None else None
        _ensure_initialized()
        sp, op = ffi.new("SpamSim *"), ffi.new("PetscOptions *")
        _call(lib.SpamPySimCreate, sp, op)
        self._sp, self._op = sp, op
        _live.add(self)
        try:
            h, opts = sp[0], op[0]
            if scene_path is not None:
                _call(lib.SpamOptionsInsertFile, opts, os.fsencode(scene_path))
            if options_file is not None:
                _call(lib.SpamOptionsInsertFile, opts, os.fsencode(options_file))
            if text:
                _call(lib.PetscOptionsInsertString, opts, text.encode())
            if given is not None:
                self._set_particles(given)
            _call(lib.SpamSimSetFromOptions, h, options=opts)
            # set-up stops with an error naming those of these that nothing read by then: misspellings
            names = [ffi.new("char[]", k.encode()) for k in self._given]
            _call(lib.SpamSimSetCheckUnused, h, len(names), ffi.new("char *[]", names) if names else ffi.NULL,
                  lib.PETSC_FALSE)
        except Error as err:
            self.close()
            raise _keyword_error(err, self._keywords) from None
        except BaseException:
            self.close()
            raise

    def _set_particles(self, g):
        rank, _ = comm_world()
        n = g["n"] if rank == 0 else 0  # rank 0 gives them all; migration places them
        keep = []

        def ptr(ctype, key):
            a = g.get(key)
            if a is None or n == 0:
                return ffi.NULL
            if ctype == "PetscInt *":
                a = a.astype(_PetscInt)
            keep.append(a)
            return ffi.cast(ctype, ffi.from_buffer(a))
        _call(lib.SpamSimSetParticles, self._h, g["dim"], n, ptr("PetscReal *", "x"), ptr("PetscReal *", "v"),
              ptr("PetscReal *", "e"), ptr("PetscInt *", "id"), ptr("PetscInt *", "type"), ptr("PetscInt *", "group"))

    def set_state(self, x=None, v=None, e=None, id=None):
        """SpamSimSetState: new positions x (n x dim), velocities v (n x dim) and specific internal energies e
        (n) of every particle, in the order of id (default: ids 0 .. n-1); None keeps a quantity. Only rank 0's
        arrays are read (collective). The lists, the integrator and the observation restart from the new state:
        energy drifts and averages refer to it."""
        self._no_view("set_state()")
        self.setup()
        n = self.nglobal
        keep = []

        def arr(a, dtype, shape, name):
            if a is None:
                return ffi.NULL
            a = np.ascontiguousarray(a, dtype=dtype)
            if a.size != int(np.prod(shape)):
                raise ValueError(f"set_state: {name} must have shape {shape}, got {a.shape}")
            if dtype is np.int64:
                a = a.astype(_PetscInt)
            keep.append(a)
            return ffi.cast("PetscInt *" if dtype is np.int64 else "PetscReal *", ffi.from_buffer(a))
        d = self.dim
        _call(lib.SpamSimSetState, self._h, n, arr(id, np.int64, (n,), "id"), arr(x, np.float64, (n, d), "x"),
              arr(v, np.float64, (n, d), "v"), arr(e, np.float64, (n,), "e"))

    # lifecycle
    @property
    def closed(self):
        """Whether close() has run (or a failed set-up closed the simulation)."""
        return self._sp is None or self._sp[0] == ffi.NULL

    @property
    def _h(self):
        if self.closed:
            raise Error("the simulation is closed")
        return self._sp[0]

    def setup(self):
        """SpamSimSetUp: build the scene, neighbours and TS (collective). Done by the first step or
        array access otherwise. A failed set-up closes the simulation. Returns self."""
        if not self._setup:
            h = self._h
            try:
                _call(lib.SpamSimSetUp, h, options=self._op[0])
            except Error as err:
                err = _did_you_mean(_keyword_error(err, self._keywords), self._keyword_names, self._op[0])
                self.close()
                raise err from None
            self._setup = True
        return self

    def close(self):
        """SpamSimDestroy and free the simulation's options (collective). Idempotent."""
        self._no_view("close()")
        if self.closed:
            return
        _live.discard(self)
        running, finalized, _ = _petsc_state()
        if not running or finalized:  # PETSc already took everything down
            self._sp[0], self._op[0] = ffi.NULL, ffi.NULL
            return
        _call(lib.SpamPySimDestroy, self._sp, self._op)

    destroy = close

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    def __repr__(self):
        if self.closed:
            return "<spam.Simulation (closed)>"
        if not self._setup:
            return "<spam.Simulation (not set up)>"
        return f"<spam.Simulation {self.nglobal} particles, {self.dim}D, step {self.step_number}, t {self.time:g}>"

    # running
    @contextlib.contextmanager
    def _stoppable(self):
        """SIGINT and SIGTERM stop the run at the end of the present step on every rank (spam's handler, the one
        before it restored afterwards); then KeyboardInterrupt, with the simulation whole and able to go on."""
        _call(lib.SpamSignalsPush)
        try:
            yield
        finally:
            _call(lib.SpamSignalsPop)
        self._raise_if_stopped()

    def _raise_if_stopped(self):
        sig, step = ffi.new("PetscInt *"), ffi.new("PetscInt *")
        _call(lib.SpamSimGetStopSignal, self._h, sig, step)
        if sig[0]:
            name = {int(signal.SIGINT): "SIGINT", int(signal.SIGTERM): "SIGTERM"}.get(int(sig[0]), f"signal {sig[0]}")
            raise KeyboardInterrupt(f"{name}: the run stopped after step {step[0]}; the simulation can continue")

    def step(self, n=1):
        """Advance n time steps (collective). SIGINT (Ctrl-C) or SIGTERM stops after the present step and raises
        KeyboardInterrupt; the simulation is whole then (step_number says how far it went). A run the library stops
        as unstable raises UnstableError after the step that broke (step_number is that step); the figures are
        computed by a solve() (which raises UnstableError again)."""
        self._no_view("step()")
        n = int(n)
        if n < 0:
            raise ValueError(f"step count must not be negative, got {n}")
        self.setup()
        sys.stdout.flush()  # before -spam_monitor lines from C
        with self._stoppable():
            _call(lib.SpamSimStep, self._h, n)
        lib.SpamPyFlushStdout()
        self._raise_if_unstable()

    def unstable(self):
        """None while the run is stable; once the library has stopped it as unstable, a dict: step, particle (the
        id to blame, -1 when none is), quantity, value, why (SpamSimGetUnstable; not collective). step(), run()
        and solve() raise UnstableError with the same then."""
        u, step, part = ffi.new("PetscBool *"), ffi.new("PetscInt *"), ffi.new("PetscInt *")
        q, w, v = ffi.new("const char **"), ffi.new("const char **"), ffi.new("PetscReal *")
        _call(lib.SpamSimGetUnstable, self._h, u, step, part, q, v, w)
        if not u[0]:
            return None
        return {"step": int(step[0]), "particle": int(part[0]), "quantity": ffi.string(q[0]).decode(),
                "value": float(v[0]), "why": ffi.string(w[0]).decode()}

    def _raise_if_unstable(self):
        u = self.unstable()
        if u is not None:
            where = f"; particle {u['particle']}" if u["particle"] >= 0 else ""
            what = f", {u['quantity']} = {u['value']:.6g}" if u["quantity"] else ""
            raise UnstableError(f"the run stopped as unstable at step {u['step']}: {u['why']}{where}{what} "
                                f"(UnstableError: .step, .particle, .quantity, .value; the figures and summary hold the same)",
                                u["step"], u["particle"], u["quantity"], u["value"], u["why"])

    def run(self, t_end, callback=None, every=1):
        """Step until the time reaches t_end (collective): whole steps of the TS's step size, the last of
        which ends on t_end if t_end is a whole number of steps away (to 1e-9 of a step) and passes it by
        less than a step otherwise; adaptive steps alike. callback(sim) is
        called after every `every` steps and at the end, on every rank; a callback returning False on any
        rank stops the run on all of them (the ranks agree, so none waits for the others forever).
        A run the library stops as unstable raises UnstableError; SIGINT (Ctrl-C) or SIGTERM stops it
        after the present step with KeyboardInterrupt, the simulation whole. Returns self."""
        t_end, every = float(t_end), int(every)
        if every < 1:
            raise ValueError(f"every must be a positive step count, got {every}")
        if not t_end > self.time:
            raise ValueError(f"t_end {t_end:g} is not after the present time {self.time:g}")
        taken = 0
        with self._stoppable():  # one handler for the whole run: a signal in a callback stops the next step
            while True:
                dt = self._dt()
                left = t_end - self.time
                if left <= 1e-9 * dt:
                    break
                self.step(1)  # UnstableError when the library stops the run
                taken += 1
                if callback is not None and taken % every == 0 and _any_rank(callback(self) is False):
                    return self
            if callback is not None and taken % every != 0:
                callback(self)
        return self

    def _dt(self):
        self.setup()
        return _out("PetscReal", lib.TSGetTimeStep, _out("TS", lib.SpamSimGetTS, self._h))

    def write(self, path):
        """Write the present particles (wrapped and unwrapped positions with image counts, velocities,
        internal energy, density, id, type, wall group; the run's box and options) to an HDF5 file with
        an XDMF sidecar for ParaView, or to extended XYZ for OVITO when the name ends in .xyz or .extxyz
        (the layouts of -spam_output and -spam_output_xyz, README "Particle files"; collective). Files
        appear only once complete. Returns the path."""
        self._no_view("write()")
        self.setup()
        _call(lib.SpamSimWrite, self._h, os.fsencode(os.fspath(path)))
        return path

    def checkpoint(self, path):
        """Write the whole state (every slot of every particle's record by id, the TS's time, step and step size,
        the Verlet skin, the counters) to an HDF5 checkpoint, from which Simulation(restart=path) with the same
        options continues bit for bit (SpamSimCheckpoint; collective). Written as path.part, then renamed.
        Returns the path."""
        self._no_view("checkpoint()")
        self.setup()
        _call(lib.SpamSimCheckpoint, self._h, os.fsencode(os.fspath(path)))
        return path

    def solve(self):
        """Run to -ts_max_steps / -ts_max_time, compute the run's figures and write -spam_summary
        if given (collective). SIGINT (Ctrl-C) or SIGTERM stops the run after the present step on every rank: the
        final checkpoint (-spam_checkpoint), output and summary ("stopped": "SIGINT at step N") are written whole,
        then KeyboardInterrupt; a further solve() or step() continues from there. A run the library stops as
        unstable computes its figures and writes its summary, then raises UnstableError (see there)."""
        self._no_view("solve()")
        self.setup()
        sys.stdout.flush()
        with self._stoppable():
            _call(lib.SpamSimSolve, self._h)
        lib.SpamPyFlushStdout()
        self._raise_if_unstable()

    # sizes and clock
    def _sizes(self):
        self.setup()
        h = self._h
        return (_out("PetscInt", lib.SpamSimGetDimension, h), _out("PetscInt", lib.SpamSimGetLocalSize, h),
                _out("PetscInt", lib.SpamSimGetGlobalSize, h))

    @property
    def dim(self):
        """The dimension, 1, 2 or 3 (-spam_dim)."""
        return self._sizes()[0]

    @property
    def nlocal(self):
        """Particles owned by this rank."""
        return self._sizes()[1]

    @property
    def nglobal(self):
        """Particles over all ranks."""
        return self._sizes()[2]

    def _clock(self):
        self.setup()
        h = self._h
        return _out("PetscReal", lib.SpamSimGetTime, h), _out("PetscInt", lib.SpamSimGetStepNumber, h)

    @property
    def time(self):
        """The TS's time."""
        return self._clock()[0]

    @property
    def step_number(self):
        """The steps taken (counted from the first run's start, through restarts)."""
        return self._clock()[1]

    # arrays
    def _state_view(self):
        """A read-only zero-copy array (nlocal, stride) over the swarm's memory: positions, velocities, e,
        then the wall ledgers and integrator slots. Valid only while that memory stays put."""
        self.setup()
        h = self._h
        n = _out("PetscInt", lib.SpamSimGetLocalSize, h)
        u, bs = ffi.new("const PetscReal **"), ffi.new("PetscInt *")
        _call(lib.SpamSimGetStateArray, h, u, bs)
        ptr, stride = u[0], bs[0]
        _call(lib.SpamSimRestoreStateArray, h, u)  # nulls u[0]; the memory stays the swarm's until it moves
        if n == 0 or ptr == ffi.NULL:
            arr = np.empty((0, stride))
            arr.flags.writeable = False
            return arr
        # a read-only buffer: numpy then refuses flags.writeable = True (writes would bypass the records)
        buf = memoryview(ffi.buffer(ptr, n * stride * ffi.sizeof("PetscReal"))).toreadonly()
        return np.frombuffer(buf, dtype=np.float64).reshape(n, stride)

    @property
    def state(self):
        """A copy (nlocal, 2*dim+1) of the owned particles' state: positions, velocities, e, in the swarm's
        order (see ids). Each access copies the swarm's memory into a new, writable array, which stays valid
        after later steps and close(); writing to it changes nothing in the simulation (set_state() does).
        For read-only arrays without copying, `with sim.view() as v: v.state` (valid inside the block only)."""
        d = self.dim
        return self._state_view()[:, :2 * d + 1].copy()

    @property
    def positions(self):
        """Copy (nlocal, dim) of the positions (unwrapped: continuous in time, not folded into the box)."""
        d = self.dim
        return self._state_view()[:, :d].copy()

    @property
    def velocities(self):
        """Copy (nlocal, dim) of the velocities."""
        d = self.dim
        return self._state_view()[:, d:2 * d].copy()

    @property
    def internal_energy(self):
        """Copy (nlocal,) of the specific internal energy e."""
        d = self.dim
        return self._state_view()[:, 2 * d].copy()

    def view(self):
        """Zero-copy read-only arrays of the state, for a with-block:

            with sim.view() as v:
                x, vel, e = v.positions, v.velocities, v.internal_energy   # no copies

        While the block is open the simulation refuses to step, solve, set a new state, write or close
        (each would move or free that memory); after it ends the arrays must not be used."""
        return _StateView(self)

    def _no_view(self, what):
        if getattr(self, "_views", 0):
            raise Error(f"{what}: a view of the state is open (with sim.view()): leave the with-block first, "
                        "or take copies (sim.positions)")

    @property
    def density(self):
        """Copy (nlocal,) of the densities at the current state (collective)."""
        return self._copy(lib.SpamSimGetDensity, "PetscReal", np.float64)

    @property
    def ids(self):
        """Copy (nlocal,) of the particles' global ids."""
        return self._copy(lib.SpamSimGetParticleIds, "PetscInt", np.int64)

    @property
    def types(self):
        """Copy (nlocal,) of the particle types: 0 smoothed particle, 1 MD atom, 2 wall."""
        return self._copy(lib.SpamSimGetParticleTypes, "PetscInt", np.intc)

    def _copy(self, fn, ctype, dtype):
        """A copy, as dtype, of a per-particle array the library lends (nlocal entries of ctype)."""
        n = self.nlocal
        p = _out(f"const {ctype} *", fn, self._h)
        if n == 0:
            return np.empty(0, dtype=dtype)
        src = np.frombuffer(ffi.buffer(p, n * ffi.sizeof(ctype)), dtype=np.float64 if ctype == "PetscReal" else _PetscInt)
        return src.astype(dtype)  # always a new array

    # observables
    def energies(self):
        """Totals over all ranks: kinetic, internal, potential, total, momentum (array of 3). Collective."""
        self.setup()
        out = ffi.new("SpamEnergies *")
        _call(lib.SpamSimGetEnergies, self._h, out)
        en = out[0]
        return {"kinetic": en.kinetic, "internal": en.internal, "potential": en.potential, "total": en.total,
                "momentum": np.array([en.momentum[0], en.momentum[1], en.momentum[2]])}

    def box(self):
        """(lo, hi): the corners of the box, arrays of dim values."""
        self.setup()
        d = self.dim
        lo, hi = ffi.new("PetscReal[]", 3), ffi.new("PetscReal[]", 3)
        _call(lib.SpamSimGetBox, self._h, lo, hi)
        return np.array([lo[k] for k in range(d)]), np.array([hi[k] for k in range(d)])

    def periodic(self):
        """Whether the box is periodic along each direction: a bool array of dim values."""
        self.setup()
        d = self.dim
        p = ffi.new("PetscBool[]", 3)
        _call(lib.SpamSimGetPeriodic, self._h, p)
        return np.array([bool(p[k]) for k in range(d)])

    def snapshot(self):
        """The present frame as a Snapshot: every particle's positions (unwrapped), velocities, internal energy,
        density, id and type, gathered from every rank and sorted by id, with the box, periodicity, time, step and
        energies (collective: call it on every rank; every rank gets the whole frame, n x (2 dim + 4) numbers).
        Simulation(particles=sim.snapshot()) starts a run from it."""
        self._no_view("snapshot()")
        self.setup()
        d = self.dim
        rho = self.density  # collective, first: the arrays below are then taken from memory that stays put
        rows = np.column_stack([self.ids.astype(np.float64), self.types.astype(np.float64), self.state, rho])
        rows = gather(rows.reshape(-1, 2 * d + 4))
        o = np.argsort(rows[:, 0], kind="stable")
        rows = rows[o]
        lo, hi = self.box()
        en = self.energies()
        return Snapshot(n=len(rows), dim=d, time=self.time, step=self.step_number,
                        positions=rows[:, 2:2 + d].copy(), velocities=rows[:, 2 + d:2 + 2 * d].copy(),
                        internal_energy=rows[:, 2 + 2 * d].copy(), density=rows[:, 3 + 2 * d].copy(),
                        ids=rows[:, 0].astype(np.int64), types=rows[:, 1].astype(np.int32), groups=None,
                        box_lo=lo, box_hi=hi, periodic=self.periodic(), energies=en, file=None, frame=None)

    def grid_fields(self, n):
        """Smoothed fields of the present state on the nodes of a grid of n = (nx, ny[, nz]) cells over the box, the
        nodes at the cells' centres (collective; every rank gets the whole grid): a dict with "rho", the density
        sum_j m_j w(|X - x_j|), shaped (ny, nx) (in 3D (nz, ny, nx): index [iy, ix]), "momentum", the momentum
        density, shaped (ny, nx, dim), and "x", "y" (and "z"), the nodes' coordinates along each direction."""
        self.setup()
        d = self.dim
        n = [int(k) for k in (n if np.ndim(n) else [n] * d)]
        if len(n) != d or min(n) < 1:
            raise Error(f"grid_fields: n takes {d} cell counts >= 1 (one per dimension), got {n}")
        N = int(np.prod(n))
        cn = ffi.new("PetscInt[]", n)
        rho, mom = np.zeros(N), np.zeros(N * d)
        _call(lib.SpamSimGetGridFields, self._h, cn, ffi.cast("PetscReal *", ffi.from_buffer(rho)), ffi.cast("PetscReal *", ffi.from_buffer(mom)))
        lo, hi = self.box()
        out = {"rho": rho.reshape(n[::-1]), "momentum": mom.reshape(n[::-1] + [d])}
        for k, name in enumerate("xyz"[:d]):
            out[name] = lo[k] + (np.arange(n[k]) + 0.5) * (hi[k] - lo[k]) / n[k]
        return out

    def cost(self):
        """wall_seconds (stepping), rhs_evaluations, pair_evaluations (over all ranks). Collective."""
        w, r, p = ffi.new("PetscReal *"), ffi.new("PetscInt64 *"), ffi.new("PetscInt64 *")
        _call(lib.SpamSimGetCost, self._h, w, r, p)
        return {"wall_seconds": w[0], "rhs_evaluations": r[0], "pair_evaluations": p[0]}

    def figure(self, name):
        """A figure of the run (most are computed by solve()); KeyError if it is not known."""
        v, found = ffi.new("PetscReal *"), ffi.new("PetscBool *")
        _call(lib.SpamSimGetFigure, self._h, name.encode(), v, found)
        if not found[0]:
            raise KeyError(f"no figure {name!r} (yet): solve() computes the run's figures")
        return v[0]

    def set_figure(self, name, value):
        """Record a figure of your own; it appears in summary() and view_figures()."""
        _call(lib.SpamSimSetFigure, self._h, name.encode(), float(value))

    def summary(self):
        """The JSON summary as a dict: figures, reference, cost, options, ... (collective; every rank
        gets it). NaN figures come back as None. Beside the C summary's members, the top level has
        "status": "running" (the run's figures are not computed yet), "finished", "stopped" (by SIGINT or SIGTERM)
        or "unstable", and "stopped": why a signal stopped it ("SIGINT at step N") or None. The same text stays
        under figures["stopped"] too, where the -spam_summary file has it (spam.read_summary() adds both keys)."""
        import json
        pp = ffi.new("char **")
        _call(lib.SpamSimGetSummary, self._h, pp)
        return _with_status(json.loads(_take_string(pp)))

    def figures(self):
        """All figures known now, as a dict (collective)."""
        return self.summary()["figures"]

    # options
    def option(self, name):
        """The value of an option in this simulation's database ('' for a flag), None if unset.
        name is the option's own name: "spam_h", "ts_dt" (a dash is allowed). Marks it as used."""
        self._h  # Error if closed
        return _option_get(self._op[0], name)

    def unused_options(self):
        """Names of options in this simulation's database that nothing has read so far: misspellings.
        (-spam_ref_* options are read only by summary() and view_figures().)"""
        pp = ffi.new("char **")
        self._h  # Error if closed
        _call(lib.SpamPyOptionsUnused, self._op[0], pp)
        return _take_string(pp).split()

    # printing (to the process's stdout, from rank 0)
    def view_config(self):
        """SpamSimView: the configuration (collective). (sim.view() gives zero-copy arrays.)"""
        self._print(lib.SpamSimView)

    def view_figures(self):
        """SpamSimViewFigures: figures beside their references, then the cost (collective)."""
        self._print(lib.SpamSimViewFigures)

    def _print(self, fn):
        h = self._h
        sys.stdout.flush()
        viewer = _out("PetscViewer", lib.SpamPyStdoutViewer)
        _call(fn, h, viewer)
        _call(lib.PetscViewerFlush, viewer)
        lib.SpamPyFlushStdout()

    # PETSc objects
    def _handles(self):
        self.setup()
        h = self._h
        return (_out("TS", lib.SpamSimGetTS, h), _out("DM", lib.SpamSimGetSwarm, h),
                _out("Vec", lib.SpamSimGetSolution, h))

    def ts_handle(self):
        """The TS pointer as an int (borrowed; valid while the simulation is open)."""
        return int(ffi.cast("uintptr_t", self._handles()[0]))

    def swarm_handle(self):
        """The DMSwarm pointer as an int (borrowed)."""
        return int(ffi.cast("uintptr_t", self._handles()[1]))

    def solution_handle(self):
        """The solution Vec pointer as an int (borrowed; replaced whenever particles are re-neighboured,
        so take it again after each step)."""
        return int(ffi.cast("uintptr_t", self._handles()[2]))

    def _petsc_object(self, pointer):
        from petsc4py import PETSc
        # petsc4py 3.18 cannot wrap a raw pointer; a composed object comes back typed, with a reference
        carrier = PETSc.Vec().create(comm=PETSc.COMM_SELF)
        try:
            _call(lib.PetscObjectCompose, ffi.cast("PetscObject", carrier.handle), b"spam_object",
                  ffi.cast("PetscObject", pointer))
            return carrier.query("spam_object")
        finally:
            carrier.destroy()

    def petsc_ts(self):
        """The TS as a petsc4py object. It holds a reference: use it only while the simulation is open."""
        return self._petsc_object(self._handles()[0])

    def petsc_swarm(self):
        """The DMSwarm as a petsc4py object (same rule as petsc_ts). Its field "u", the state, is held by the
        solution Vec (DMSwarmCreateGlobalVectorFromField keeps it active while it is the TS's solution), so
        swarm.getField("u") fails with PETSc's 'Field "u" is already active': read the state through
        sim.petsc_solution() (its array is the owned particles' records, nlocal x stride, positions, velocities
        and e first), sim.view() or sim.state. The other fields ("id", "type", ...) take getField/restoreField."""
        return self._petsc_object(self._handles()[1])

    def petsc_solution(self):
        """The solution Vec as a petsc4py object; stale after the next step (same rule as petsc_ts)."""
        return self._petsc_object(self._handles()[2])
