#!/usr/bin/env python3
"""How tangled the library's data is: five counts, ratcheted by ctest (`structure_counts`).

    /usr/bin/python3 share/tools/structure_counts.py                # the counts and what makes them up
    /usr/bin/python3 share/tools/structure_counts.py --owners       # ... and the field -> owning module table
    /usr/bin/python3 share/tools/structure_counts.py --json         # the counts as JSON
    /usr/bin/python3 share/tools/structure_counts.py --check share/tools/structure_counts.json
                                                                    # exit 1 if a count is above its bound
    /usr/bin/python3 share/tools/structure_counts.py --selftest     # the counter on a synthetic tree

The counts (each one is better when smaller):

 1. sim_fields: the fields of struct _p_SpamSim (libspam/include/spam/impl/simimpl.h). Each declared name counts
    (`PetscReal a, b[3];` is 2); the members of a nested anonymous struct count as fields (`obs.cap`, ...),
    the struct's own name does not; PETSCHEADER(...) counts 0.

 2. files_seeing_sim: the .c files of libspam/src and the private headers (libspam/src/**/*.h,
    libspam/include/spam/impl/*.h) that can see the definition of _p_SpamSim, directly or through includes
    (`#include <X>` resolves against libspam/include, `#include "X"` against the including file's directory,
    then libspam/include). simimpl.h itself, the definition, is not counted.

 3. foreign_writes: the writes to a SpamSim field from a module (libspam/src/<module>/) other than the field's
    owner, counted once per (file, line, field). A field's owner is the module that writes it most (ties: the
    module of the alphabetically first file that mentions it), unless OWNER_OVERRIDES below says otherwise.
    A write is
      - X->f = ..., X->f[...] = ..., X->f.m = ..., and the compound assignments (+=, |=, ...); also a write
        through a pointer field, X->f->m = ... or X->f[k]->m = ... (sim->lyap->every = 1 writes lyap's data);
      - X->f++, ++X->f, X->f--, --X->f (with any [...], .m, ->m after f);
      - &X->f... as an argument of a function call (PetscOptionsReal(..., &sim->h, ...) is a write by the
        module that calls it; PetscMalloc1(n, &sim->rec) too), unless the function's prototype in libspam
        declares that parameter a pointer to const (PairKind(const SpamRuleTable *, ...) only reads
        &sim->rules), or READ_ARGS lists it (MPIU_Allreduce's send buffer, PetscArraycpy's source, ...);
        A write of the first kind whose function is defined in the field's owning module (SpamHaloDestroy(&sim->halo)
        from sim/sim.c, SpamRuleTableSetUp(&sim->model.rules) from anywhere) is the owner's own write, made for the
        module that holds the field: it is not foreign (the report says how many such calls there are);
      - X->f... as an argument that a known function writes through (WRITER_ARGS: PetscFree*, PetscStrncpy,
        PetscArrayzero, PetscOptionsString's value, PetscOptionsRealArray's array...): array fields decay to
        pointers, so `PetscStrncpy(sim->twin_type, ...)` writes twin_type without an `&`; PetscFree(sim->rec)
        sets sim->rec to NULL;
      - the same, through a local pointer that aliases a field: `SpamNeighbors *nb = &sim->nbr; nb->nsym = 0;`
        is a write of nbr (non-const pointers declared with an initialiser `= &X->f...` only; such writes are
        listed with "via NAME").
    X is a SpamSim: a variable or parameter declared SpamSim in the enclosing function (or at file scope),
    (*p) for a SpamSim *p, a[k] for SpamSim a[N] or SpamSim *a, ((SpamSim)ctx), a SpamSim-typed field of a
    SpamSim (sim->twin->f), and a SpamSim member of another struct (fx->sim->f). A field that is itself a
    SpamSim (twin) followed by -> starts a new access: sim->twin->is_twin writes is_twin, not twin. Writes in
    libspam/src only (the private headers under include/ write nothing today).

 4. pair_kind_switches: the functions of libspam/src that branch on a pair kind: a `case SPAM_PAIR_X:` label or
    an ==/!= comparison with one of SPAM_PAIR_NONE, _DENSITY, _GRADIENT, _CONTINUUM, _MD, in an if, a ?:, a
    loop condition, a return or an initialiser alike (rules.c's `return kind == SPAM_PAIR_NONE || ...` decides
    on the kind just as an if would). Assigning a constant, or passing one as an argument, is no switch. Each
    function counts once, except those of the one table of pair kinds (TABLE, libspam/src/pairs/kinds.h), which
    together count as one place: the goal is that the table is the only one.

 5. pair_loops: hand-written loops over pairs, one per `for` statement:
      - over a neighbour list: `for (... q = A[i]; q < A[i + 1]; ...)` where A is a *_start member
        (nb->sym_start, sim->nbr.one_start), or a local initialised from one
        (`const PetscInt *start = pass ? nb->one_start : nb->sym_start`), or any A when the loop's body reads
        a neighbour array with the loop variable (`j = nbr[q]`, `nb->sym_nbr[q]`: FillList gets its
        `start` and `nbr` as parameters);
      - over the pair table: a condition `k < ...npairs` (pt->npairs, sim->pairs.npairs, or a local
        initialised from one).
    The same shape over another array (the linked cells' `start` in pairs/neighbors.c's list build, whose
    body reads perm[k]) is no pair loop: it is listed as "not counted" with the reason.

    The issue counted 11; this finds 12 (at the commit that added this script): pairs/passes.c 7 (FillList's
    walk of the lists into the pair table, the gradient and rates table loops, the density, MD and private
    sweeps over the lists, the exchange visit over the table), lyapunov/jvp.c 3 table loops, lyapunov/trace.c
    1 list walk, and pairs/neighbors.c's SpamNeighborsCheckCoincident, the set-up check that walks the lists
    for coincident particles. Ten of them evaluate pair physics; FillList (which builds the table) and the
    coincidence check are hand-written walks over the neighbour lists all the same, and either would need
    changing if the list layout changed, so both are counted; the issue's 11 most likely left one of them
    out. A `while` loop over pairs would not be found (there is none).

Parsing: comments and string/character literals are blanked before anything is matched (offsets and lines
stay those of the file), preprocessor lines too (after the includes are read); functions are the top-level
`name(...) { ... }` blocks. This is pattern matching, not a C parser: a write through a pointer copied from a
field without `&` (PetscReal *x = sim->rec; x[i] = 0) or inside a macro is not seen.
Dependency-free (the standard library only).
"""
import argparse
import fnmatch
import json
import re
import shutil
import sys
import tempfile
from bisect import bisect_right
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

# The ratcheted counts, in the order they are printed and checked.
COUNTS = ("sim_fields", "files_seeing_sim", "foreign_writes", "pair_kind_switches", "pair_loops")

# Ownership by hand where "the module that writes it most" names the module that sets a field up (sim/sim.c
# reads the options into it, a scene fills it in, io/checkpoint.c restores it) rather than the module whose
# state it is. Patterns are fnmatch patterns on the field's name (an anonymous struct's members are named
# obs.cap, ...); the first matching pattern wins.
OWNER_OVERRIDES = [
    ("skin", "model"),  # model/rebuild.c adapts the skin
    ("skin_*", "model"),
    ("lists.nbr", "pairs"),  # pairs/neighbors.c builds the lists
    ("lists.wide", "pairs"),
    ("lists.*", "model"),  # the skin and the ranges: model/rebuild.c
    ("lists", "model"),
    ("mon.*", "monitor"),  # the monitors' settings, series (the walls') and verdicts
    ("mon", "monitor"),
    ("scene.*", "scene"),
    ("scene", "scene"),
    ("checkpoint_*", "io"),  # io/checkpoint.c
    ("restart_file", "io"),
    ("ckpt_*", "io"),
    # ties that the alphabetical rule would give to io/checkpoint.c, whose restart writes everything once
    ("rlist", "model"),  # the list radius: skin + rcut (model/rebuild.c's SkinSet)
    ("X", "model"),  # borrowed from the swarm between rebuilds (model/rebuild.c)
    ("rhs_evals", "model"),  # the cost counters: model/pipeline.c, model/rebuild.c
    ("pair_evals", "model"),
    ("rebuilds", "model"),
    ("redos", "sim"),  # sim/solve.c redoes a step after a stale-list rebuild
    # SpamModel: built by model/ at set-up (options read elsewhere into it are foreign writes, to be moved), the
    # terms' parameters by their terms; SpamStage: the passes compute into it, the halo fills its type views
    ("model.transport_params", "terms"),  # each term points the model at its own parameters
    ("model.artvisc_params", "terms"),
    ("model.gravity_params", "terms"),
    ("particles.nglobal_slots", "terms"),  # the terms register the global state slots (terms/term.c)
    ("particles.global_names", "terms"),
    ("model.nxaux", "terms"),  # the terms register their ghost fields (terms/term.c)
    ("model.xaux_names", "terms"),
    ("model.*", "model"),
    ("model", "model"),
    ("stage.ptype", "parallel"),
    ("stage.pgroup", "parallel"),
    # the stage's per-particle storage grows with the halo (parallel/work.c); the passes fill it
    ("stage.rec", "parallel"),
    ("stage.aux", "parallel"),
    ("stage.xaux", "parallel"),
    ("stage.flux", "parallel"),
    ("stage.grad", "parallel"),
    ("stage.time", "model"),  # the sequencer stamps the state's time on the stage it loads (model/pipeline.c)
    ("offset", "parallel"),  # the wrap offsets of the work arrays (parallel/work.c)
    ("stage.*", "pairs"),
    ("stage", "model"),  # the sequencer loads the RHS's stage and hands it to the passes (model/pipeline.c)
]

# Functions that write through some of their arguments without an `&` (argument indices from 0; None: every
# argument). Only an argument that is exactly a SpamSim field access (X->f, X->f[k], X->f.m, maybe cast)
# counts; `&X->f` arguments count for every function anyway.
WRITER_ARGS = {
    **{name: None for name in ("PetscFree", "PetscFree2", "PetscFree3", "PetscFree4", "PetscFree5", "PetscFree6", "PetscFree7")},
    **{name: (0,) for name in ("PetscStrncpy", "PetscStrcpy", "PetscStrcat", "PetscStrlcat", "PetscSNPrintf", "PetscArraycpy", "PetscArraymove", "PetscArrayzero", "PetscMemcpy",
                               "PetscMemmove", "PetscMemzero", "memcpy", "memmove", "memset", "strcpy", "strncpy", "snprintf")},
    "PetscOptionsString": (4,),  # (opt, text, man, current, value, len, set)
    "PetscOptionsFList": (5,),  # (opt, text, man, list, current, value, len, set)
    **{name: (3,) for name in ("PetscOptionsRealArray", "PetscOptionsIntArray", "PetscOptionsBoolArray", "PetscOptionsStringArray", "PetscOptionsScalarArray",
                               "PetscOptionsGetString", "PetscOptionsGetRealArray", "PetscOptionsGetIntArray", "PetscOptionsGetBoolArray", "PetscOptionsGetStringArray")},
    "PetscOptionsEnumArray": (4,),  # (opt, text, man, list, value, n, set)
    "PetscOptionsGetEnumArray": (4,),
}

# The views that hand a file the simulation's objects without its definition (parallel/views.c), and the field
# each one is: writes through a pointer they return count as writes of that field's members.
VIEWS = {"SpamSimParticles": "particles", "SpamSimModel": "model", "SpamSimStage": "stage", "SpamSimLists": "lists", "SpamSimObservers": "obs", "SpamSimMonitoring": "mon", "SpamSimScene": "scene", "SpamSimLyapunov": "lyap"}

TABLE = "libspam/src/pairs/kinds.h"  # the one table of pair kinds: its functions count as one place
PAIR_KINDS = ("SPAM_PAIR_NONE", "SPAM_PAIR_DENSITY", "SPAM_PAIR_GRADIENT", "SPAM_PAIR_CONTINUUM", "SPAM_PAIR_MD")
KEYWORDS = {"if", "while", "for", "switch", "return", "sizeof", "do", "else", "case", "goto", "typedef", "struct", "union", "enum", "static", "const", "volatile", "extern", "inline", "_Alignof", "defined"}

IDENT = re.compile(r"[A-Za-z_]\w*")
ASSIGN_OP = re.compile(r"\s*(<<=|>>=|[-+*/%&|^]=|\+\+|--|=(?!=))")

# ------------------------------------------------------------------------------------------------ C text


_LEXEMES = re.compile(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\\n])*"?|\'(?:\\.|[^\'\\\n])*\'?', re.S)
_PREPROCESSOR = re.compile(r"^[ \t]*#(?:[^\n]*\\\n)*[^\n]*", re.M)


def _blank(s):
    return re.sub(r"[^\n]", " ", s)


def strip_c(text, strings=True):
    """The text with comments blanked (and string and character literals' contents, with strings=True); the
    length and the line breaks stay, so that offsets and line numbers are the file's."""

    def repl(m):
        s = m.group()
        if s.startswith("/"):
            return _blank(s)
        if not strings:
            return s
        q = s[0]
        return q + _blank(s[1:-1]) + (s[-1] if len(s) > 1 and s[-1] == q else " ")

    return _LEXEMES.sub(repl, text)


def code_of(text):
    """What the matchers see: no comments, no literals' contents, no preprocessor lines."""
    return _PREPROCESSOR.sub(lambda m: _blank(m.group()), strip_c(text))


class Lines:
    """Offset -> 1-based line number."""

    def __init__(self, text):
        self.starts = [0] + [m.end() for m in re.finditer(r"\n", text)]

    def __call__(self, offset):
        return bisect_right(self.starts, offset)


def match_forward(code, i):
    """The index of the bracket that closes the one at code[i] ( ([{ ), or len(code)."""
    pairs = {"(": ")", "[": "]", "{": "}"}
    stack = []
    for j in range(i, len(code)):
        c = code[j]
        if c in pairs:
            stack.append(pairs[c])
        elif c in ")]}":
            if stack and stack[-1] == c:
                stack.pop()
                if not stack:
                    return j
    return len(code)


def match_backward(code, j):
    """The index of the bracket that opens the one at code[j] ( )]} ), or -1."""
    pairs = {")": "(", "]": "[", "}": "{"}
    stack = []
    for i in range(j, -1, -1):
        c = code[i]
        if c in pairs:
            stack.append(pairs[c])
        elif c in "([{":
            if stack and stack[-1] == c:
                stack.pop()
                if not stack:
                    return i
    return -1


def skip_ws(code, i):
    n = len(code)
    while i < n and code[i].isspace():
        i += 1
    return i


def skip_ws_back(code, i):
    while i >= 0 and code[i].isspace():
        i -= 1
    return i


def split_top(s, sep):
    """s split at the separators outside brackets, with each piece's offset in s."""
    pieces, depth, start = [], 0, 0
    for i, c in enumerate(s):
        if c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == sep and depth == 0:
            pieces.append((start, s[start:i]))
            start = i + 1
    pieces.append((start, s[start:]))
    return pieces


def expression_end(code, i):
    """The end of an initialiser starting at i: the first , ; ) or } outside brackets."""
    depth = 0
    for j in range(i, len(code)):
        c = code[j]
        if c in "([{":
            depth += 1
        elif c in ")]}":
            if depth == 0:
                return j
            depth -= 1
        elif c in ",;" and depth == 0:
            return j
    return len(code)


def statement_end(code, i):
    """The index of the end (its `;` or `}`) of the statement that starts at or after code[i]."""
    i = skip_ws(code, i)
    if code.startswith("{", i):
        return match_forward(code, i)
    depth = 0
    for j in range(i, len(code)):
        c = code[j]
        if c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == ";" and depth == 0:
            return j
    return len(code)


class Func:
    def __init__(self, name, start, body, end):
        self.name, self.start, self.body, self.end = name, start, body, end  # start: the declaration's


def function_name(head):
    """The name of the function whose definition's head this is (the text before a top-level `{`), or None."""
    h = head.rstrip()
    if not h.endswith(")"):
        return None
    k = match_backward(h, len(h) - 1)
    if k < 0 or "=" in re.sub(r"\([^()]*\)", "", h[:k]):
        return None
    m = re.search(r"([A-Za-z_]\w*)\s*$", h[:k])
    if not m or m.group(1) in KEYWORDS:
        return None
    return m.group(1)


def top_level_blocks(code):
    """The functions of the file and the other top-level brace blocks (struct bodies, initialisers)."""
    funcs, others = [], []
    depth, seg, name, opened = 0, 0, None, 0
    for m in re.finditer(r"[{};]", code):
        ch, p = m.group(), m.start()
        if depth == 0:
            if ch == "{":
                name, opened, depth = function_name(code[seg:p]), p, 1
            else:
                seg = p + 1
        elif ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
            if depth == 0:
                (funcs.append(Func(name, seg, opened, p + 1)) if name else others.append((opened, p + 1)))
                seg = p + 1
    return funcs, others


# ------------------------------------------------------------------------------------- the SpamSim struct


def parse_fields(text):
    """The fields of struct _p_SpamSim in a header's text: (names, nested, sim_typed), where names are the
    counted fields in order (an anonymous struct's members as obs.cap), nested maps an anonymous struct's
    name to its members' names, and sim_typed is the set of fields that are SpamSims themselves."""
    code = code_of(text)
    m = re.search(r"struct\s+_p_SpamSim\s*\{", code)
    if not m:
        raise SystemExit("structure_counts: no struct _p_SpamSim { ... } found")
    body = code[m.end():match_forward(code, m.end() - 1)]
    names, nested, sim_typed = [], {}, set()

    def declarations(body):
        for _, decl in split_top(body, ";"):
            decl = decl.strip()
            if decl:
                yield decl

    def declarators(decl):
        """(type text, [(name, is_pointer)]) of one declaration."""
        pieces = [p.strip() for _, p in split_top(decl, ",")]
        out, typ = [], ""
        for k, p in enumerate(pieces):
            p = re.sub(r"\[[^\]]*\]", "", p).split("=")[0].strip()
            fp = re.search(r"\(\s*\*\s*([A-Za-z_]\w*)\s*\)", p)  # a function pointer (*name)(...)
            if fp:
                out.append((fp.group(1), True))
                continue
            ids = list(IDENT.finditer(p))
            if not ids:
                continue
            last = ids[-1]
            if k == 0:
                typ = p[:last.start()]
            out.append((last.group(), "*" in p[:last.start()] if k else "*" in typ))
        return typ, out

    for decl in declarations(body):
        if re.match(r"PETSCHEADER\s*\(", decl):
            continue
        brace = decl.find("{")
        if brace >= 0:  # a nested struct: its members count, under its declarator's name
            close = match_forward(decl, brace)
            inner = decl[brace + 1:close]
            tag = re.match(r"(struct|union)\s+([A-Za-z_]\w*)?", decl)
            outer = [n for n, _ in declarators("int " + decl[close + 1:])[1]]
            members = [n for d in declarations(inner) for n, _ in declarators(d)[1]]
            if tag and tag.group(2) and not outer:
                continue  # a struct type declared inside, no member
            for o in outer:
                nested[o] = members
                names.extend(f"{o}.{n}" for n in members)
            continue
        typ, decls = declarators(decl)
        for n, ptr in decls:
            names.append(n)
            if not ptr and re.fullmatch(r"\s*SpamSim\s*", typ):
                sim_typed.add(n)
    return names, nested, sim_typed


# ----------------------------------------------------------------------------------------- the includes


def include_closure(lib):
    """For each file of interest: does it see struct _p_SpamSim's definition? Returns (seeing, c_files,
    headers), the sets of paths (relative to lib's parent) and the file lists."""
    inc_root = lib / "include"
    simimpl = (inc_root / "spam" / "impl" / "simimpl.h").resolve()
    c_files = sorted((lib / "src").rglob("*.c"))
    headers = sorted(list((lib / "src").rglob("*.h")) + list((inc_root / "spam" / "impl").glob("*.h")))
    include = re.compile(r'^[ \t]*#[ \t]*include[ \t]*([<"])([^>"]+)[>"]', re.M)
    edges = {}

    def deps(path):
        if path not in edges:
            text = strip_c(path.read_text(errors="replace"), strings=False)
            out = []
            for m in include.finditer(text):
                kind, name = m.groups()
                cands = ([path.parent / name] if kind == '"' else []) + [inc_root / name]
                for c in cands:
                    if c.is_file():
                        out.append(c.resolve())
                        break
            edges[path] = out
        return edges[path]

    memo = {}

    def sees(path, stack=()):
        path = path.resolve()
        if path == simimpl:
            return True
        if path in memo:
            return memo[path]
        if path in stack:
            return False  # an include cycle (guarded headers): decided by the outer call
        r = any(sees(d, stack + (path,)) for d in deps(path))
        memo[path] = r
        return r

    seeing = {f for f in c_files + headers if f.resolve() != simimpl and sees(f)}
    return seeing, c_files, [h for h in headers if h.resolve() != simimpl]


# ------------------------------------------------------------------------------------- accesses, writes


class Scope:
    """The SpamSim names visible in a function: plain variables, pointers (SpamSim *p) and arrays."""

    def __init__(self):
        self.plain, self.ptr, self.arr = set(), set(), set()

    def merged(self, other):
        s = Scope()
        s.plain, s.ptr, s.arr = self.plain | other.plain, self.ptr | other.ptr, self.arr | other.arr
        return s


_DECLARATOR = re.compile(r"\s*(?:const\s+)?(\*?)\s*(?:const\s+)?([A-Za-z_]\w*)")


def sim_declarations(code, lo, hi, scope):
    """Add the SpamSim names declared in code[lo:hi] (parameters and declarations, `SpamSim a, *b, c[2]`)."""
    for m in re.finditer(r"\bSpamSim\b", code[lo:hi]):
        pos = lo + m.end()
        # inside parentheses (a parameter list): one declarator; else a declaration, maybe several
        depth, j = 0, lo + m.start() - 1
        while j >= lo and not (code[j] in ";{}" and depth == 0):
            if code[j] == ")":
                depth += 1
            elif code[j] == "(":
                depth -= 1
            j -= 1
        multi = depth >= 0
        while True:
            d = _DECLARATOR.match(code, pos)
            if not d or d.group(2) in KEYWORDS:
                break
            pos, arr = d.end(), False
            while True:
                b = re.compile(r"\s*\[").match(code, pos)
                if not b:
                    break
                pos, arr = match_forward(code, b.end() - 1) + 1, True
            (scope.ptr if d.group(1) else scope.arr if arr else scope.plain).add(d.group(2))
            e = re.compile(r"\s*=(?!=)").match(code, pos)
            if e:
                pos = expression_end(code, e.end())
            c = re.compile(r"\s*,").match(code, pos)
            if not (multi and c):
                break
            pos = c.end()


class Model:
    """What the matchers know of the SpamSim struct."""

    def __init__(self, names, nested, sim_typed, sim_members, readonly):
        self.names = names
        self.top = {n.split(".")[0] for n in names}
        self.nested = nested
        self.sim_typed = sim_typed  # fields of _p_SpamSim that are SpamSims (twin)
        self.sim_members = sim_members  # SpamSim members of other structs (the flux monitor's sim)
        self.readonly = readonly  # function -> the indices of its pointer-to-const parameters


def base_start(code, p, scope, model, lo):
    """If the expression that ends just before code[p] (where a `->` starts) is a SpamSim, its start."""
    j = skip_ws_back(code, p - 1)
    if j < lo:
        return None
    if code[j] == "]":  # sims[k]->
        k = match_backward(code, j)
        i = skip_ws_back(code, k - 1)
        m = re.search(r"([A-Za-z_]\w*)$", code[max(lo, i - 80):i + 1])
        if m and (m.group(1) in scope.arr or m.group(1) in scope.ptr):
            start = i + 1 - len(m.group(1))
            before = skip_ws_back(code, start - 1)
            if not (code[before] == "." or code[before - 1:before + 1] == "->"):
                return start
        return None
    if code[j] == ")":  # (*simp)->, ((SpamSim)ctx)->
        k = match_backward(code, j)
        inner = code[k + 1:j].strip()
        m = re.fullmatch(r"\*\s*([A-Za-z_]\w*)", inner)
        if m and m.group(1) in scope.ptr:
            return k
        if re.fullmatch(r"\(\s*SpamSim\s*\)\s*[A-Za-z_]\w*", inner):
            return k
        return None
    m = re.search(r"([A-Za-z_]\w*)$", code[max(lo, j - 80):j + 1])
    if not m:
        return None
    name, start = m.group(1), j + 1 - len(m.group(1))
    before = skip_ws_back(code, start - 1)
    if before >= lo and (code[before - 1:before + 1] == "->" or (code[before] == "." and not code[before - 1].isdigit())):
        op = before - 1 if code[before] == ">" else before
        if name in model.sim_members:  # fx->sim->, w.sim->: of another struct, whatever holds it
            chain = re.search(r"[A-Za-z_]\w*(?:\s*(?:->|\.)\s*[A-Za-z_]\w*)*\s*$", code[max(lo, op - 200):op])
            return max(lo, op - 200) + chain.start() if chain else None
        if name in model.sim_typed and code[op] == "-":  # X->twin->: a SpamSim if X is one
            return base_start(code, op, scope, model, lo)
        return None
    return start if name in scope.plain else None


def postfix_end(code, p, top, model):
    """(field name, end): the field (obs.cap for a nested member) and the end of the [..], .m, ->m after it."""
    name = top
    q = skip_ws(code, p)
    if top in model.nested and code.startswith(".", q):
        m = IDENT.match(code, skip_ws(code, q + 1))
        if m and m.group() in model.nested[top]:
            name, p = f"{top}.{m.group()}", m.end()
    while True:
        q = skip_ws(code, p)
        if code.startswith("[", q):
            p = match_forward(code, q) + 1
        elif code.startswith(".", q) and not code[q + 1:q + 2].isdigit():
            m = IDENT.match(code, skip_ws(code, q + 1))
            if not m:
                break
            p = m.end()
        elif code.startswith("->", q) and top not in model.sim_typed:
            m = IDENT.match(code, skip_ws(code, q + 2))
            if not m:
                break
            p = m.end()
        else:
            break
    return name, p


def enclosing_call(code, k, lo):
    """(name, argument index) of the call whose argument list holds code[k], or None (grouping parentheses
    are looked through; a statement's or a block's boundary stops)."""
    depth, commas, j = 0, 0, k - 1
    while j >= lo:
        c = code[j]
        if c in ")]":
            depth += 1
        elif c in "([":
            if depth == 0:
                if c == "[":
                    return None
                m = re.search(r"([A-Za-z_]\w*)\s*$", code[max(lo, j - 80):j])
                if m:
                    return None if m.group(1) in KEYWORDS else (m.group(1), commas)
                commas = 0  # a grouping parenthesis: the call is further out
            else:
                depth -= 1
        elif c == "," and depth == 0:
            commas += 1
        elif c in ";{}" and depth == 0:
            return None
        j -= 1
    return None


def unary_before(code, i, lo):
    """The unary operator (&, ++, --, *) just before code[i], or ''."""
    j = skip_ws_back(code, i - 1)
    if j < lo:
        return ""
    two = code[j - 1:j + 1]
    if two in ("++", "--"):
        return two
    if code[j] in "&*" and code[j - 1] != code[j]:
        k = skip_ws_back(code, j - 1)
        prev = code[k] if k >= lo else ";"
        if prev in "(,=?:!{};[" or code[max(lo, k - 5):k + 1].endswith("return"):
            return code[j]
        if prev == ")":  # a cast: (void **)&sim->rec
            o = match_backward(code, k)
            if re.fullmatch(r"\(\s*(?:const\s+)?[A-Za-z_]\w*(?:\s*\*)*\s*\)", code[o:k + 1]):
                return code[j]
    return ""


def write_kind(code, start, end, lo, model, plain_ok=True):
    """How the access code[start:end] is written, or None: '=', '+=', '++', '&f()' (an address passed to f,
    unless f's prototype or READ_ARGS says that argument points to const)."""
    m = ASSIGN_OP.match(code, end)
    u = unary_before(code, start, lo)
    if m and (plain_ok or u == "*"):
        return m.group(1)
    if not plain_ok:  # a bare alias: ++v moves the pointer, &v is the pointer's address
        return None
    if u in ("++", "--"):
        return u
    if u == "&":
        j = skip_ws_back(code, start - 1)
        call = enclosing_call(code, j, lo)
        if call and call[1] not in model.readonly.get(call[0], ()):
            return f"&{call[0]}()"
    return None


def writer_call_args(code, lo, hi):
    """(function, arg start, arg end) of the arguments that WRITER_ARGS functions write through."""
    for m in re.finditer(r"\b(" + "|".join(WRITER_ARGS) + r")\s*\(", code[lo:hi]):
        open_ = lo + m.end() - 1
        close = match_forward(code, open_)
        args = split_top(code[open_ + 1:close], ",")
        which = WRITER_ARGS[m.group(1)]
        for k, (off, a) in enumerate(args):
            if which is None or k in which:
                s = open_ + 1 + off
                e = s + len(a)
                s = skip_ws(code, s)
                while True:  # a cast before the argument
                    c = re.compile(r"\(\s*(?:const\s+)?[A-Za-z_]\w*(?:\s*\*)*\s*\)\s*").match(code, s)
                    if not c or c.end() >= e:
                        break
                    s = c.end()
                yield m.group(1), s, skip_ws_back(code, e - 1) + 1


# Functions without a prototype in the tree (MPI, PETSc macros) and their arguments that are only read.
READ_ARGS = {
    "MPI_Allreduce": (0,), "MPIU_Allreduce": (0,), "MPI_Reduce": (0,), "MPI_Send": (0,), "MPI_Isend": (0,), "MPI_Gather": (0,), "MPI_Allgather": (0,),
    "PetscArraycpy": (1,), "PetscArraymove": (1,), "PetscMemcpy": (1,), "PetscMemmove": (1,), "PetscArraycmp": (0, 1), "PetscMemcmp": (0, 1),
    "memcpy": (1,), "memcmp": (0, 1), "PetscStrcmp": (0, 1), "PetscStrcasecmp": (0, 1), "PetscStrlen": (0,),
}

_CONST_POINTER = re.compile(r"\s*(?:const\s+[\w\s]*?|[\w\s]*?\bconst\s*)\*\s*(?:const\s*)?\w*\s*"  # const T *p, T const *p
                            r"|\s*const\s+[\w\s]*?\w*\s*\[[^\]]*\]\s*")  # const T p[]


def readonly_parameters(lib):
    """function -> indices of its parameters that point to const, from the prototypes and definitions in
    libspam (include/ and src/), merged with READ_ARGS."""
    out, declared = {k: set(v) for k, v in READ_ARGS.items()}, {}
    for path in sorted(lib.rglob("*.[ch]")):
        code = code_of(path.read_text(errors="replace"))
        funcs, others = top_level_blocks(code)
        inside = sorted([(f.body, f.end) for f in funcs] + others)
        pos = 0
        for a, b in inside + [(len(code), len(code))]:
            for m in re.finditer(r"\b([A-Za-z_]\w*)\s*\(", code[pos:a]):
                if m.group(1) in KEYWORDS:
                    continue
                open_ = pos + m.end() - 1
                close = match_forward(code, open_)
                nxt = code[skip_ws(code, close + 1):skip_ws(code, close + 1) + 1]
                if close >= a or nxt not in (";", "{", ""):
                    continue
                params = [p for _, p in split_top(code[open_ + 1:close], ",")]
                ro = {k for k, p in enumerate(params) if p.count("*") == 1 and _CONST_POINTER.fullmatch(p) or "*" not in p and _CONST_POINTER.fullmatch(p)}
                # two declarations of one name (static functions of two files) must both say const
                declared[m.group(1)] = declared[m.group(1)] & ro if m.group(1) in declared else ro
            pos = b
    for name, ro in declared.items():
        out[name] = out.get(name, set()) | ro
    return out


class Access:
    def __init__(self, file, line, field, func, how, via=None):
        self.file, self.line, self.field, self.func, self.how, self.via = file, line, field, func, how, via

    def where(self):
        return f"{self.file}:{self.line}"


def scan_file(rel, text, model, out):
    """Accesses and writes of SpamSim fields, pair-kind switches and pair loops in one file, into out."""
    code = code_of(text)
    line = Lines(text)
    funcs, others = top_level_blocks(code)
    module = rel.split("/")[2] if rel.startswith("libspam/src/") and rel.count("/") >= 3 else "(none)"
    filescope = Scope()
    inside = sorted([(f.start, f.end) for f in funcs] + others)
    pos = 0
    for a, b in inside + [(len(code), len(code))]:
        sim_declarations(code, pos, a, filescope)
        pos = b
    access = re.compile(r"->\s*([A-Za-z_]\w*)")
    for f in funcs:
        scope = Scope()
        sim_declarations(code, f.start, f.end, scope)
        scope = scope.merged(filescope)
        lo = f.start
        found = {}  # (start, end) of each access -> field (sim->twin and sim->twin->a share a start)
        for m in access.finditer(code, f.body, f.end):
            if m.group(1) not in model.top:
                continue
            b = base_start(code, m.start(), scope, model, lo)
            if b is None:
                continue
            name, end = postfix_end(code, m.end(), m.group(1), model)
            found[(b, end)] = name
            out.mentions[name].append((rel, module))
            how = write_kind(code, b, end, lo, model)
            if how:
                out.writes.append((module, Access(rel, line(b), name, f.name, how)))
        wargs = {s: (fn, e) for fn, s, e in writer_call_args(code, f.body, f.end)}
        for (s, end), name in found.items():
            if s in wargs and wargs[s][1] == end:
                out.writes.append((module, Access(rel, line(s), name, f.name, f"{wargs[s][0]}()")))
        # local pointers that alias a field: `T *v = &X->f...` or `..., *v = &X->f...` (not const)
        longest = {}  # access start -> (end, field) of the longest access starting there
        for (b, end), name in found.items():
            if end > longest.get(b, (-1, None))[0]:
                longest[b] = (end, name)
        for m in re.finditer(r"(?:\b([A-Za-z_]\w*)\s*|,\s*)\*\s*([A-Za-z_]\w*)\s*=\s*&\s*", code[f.body:f.end]):
            if m.group(1) in KEYWORDS:
                continue
            s = f.body + m.end()
            if s not in longest:
                continue
            stmt = max(code.rfind(c, f.body, f.body + m.start()) for c in ";{}")
            if re.search(r"\bconst\b", code[stmt + 1:f.body + m.start()]):
                continue
            alias, (decl_end, field) = m.group(2), longest[s]
            for u in re.finditer(r"\b" + alias + r"\b", code[decl_end:f.end]):
                a, after = decl_end + u.start(), decl_end + u.end()
                prev = skip_ws_back(code, a - 1)
                if code[prev] == "." or code[prev - 1:prev + 1] == "->":
                    continue  # a member of the same name
                _, end = postfix_end(code, after, "", model)
                chained = end > after and code[skip_ws(code, after)] in "[.-"
                how = write_kind(code, a, end, lo, model, plain_ok=chained)
                if not how and chained and a in wargs and wargs[a][1] == end:
                    how = f"{wargs[a][0]}()"
                if how:
                    out.writes.append((module, Access(rel, line(a), field, f.name, how, via=alias)))
        # local pointers from the views of files that do not see the simulation: `SpamParticles *P =
        # SpamSimParticles(sim); P->nown = n;` is a write of particles.nown (VIEWS)
        for m in re.finditer(r"\*\s*([A-Za-z_]\w*)\s*=\s*(" + "|".join(VIEWS) + r")\s*\(", code[f.body:f.end]):
            alias, field = m.group(1), VIEWS[m.group(2)]
            decl_end = expression_end(code, f.body + m.end())
            for u in re.finditer(r"\b" + alias + r"\s*->\s*([A-Za-z_]\w*)", code[decl_end:f.end]):
                a = decl_end + u.start()
                prev = skip_ws_back(code, a - 1)
                if code[prev] == "." or code[prev - 1:prev + 1] == "->":
                    continue
                member = u.group(1)
                name = f"{field}.{member}" if member in model.nested.get(field, ()) else field
                _, end = postfix_end(code, decl_end + u.end(), "", model)
                how = write_kind(code, a, end, lo, model, plain_ok=True)
                if not how and a in wargs and wargs[a][1] == end:
                    how = f"{wargs[a][0]}()"
                if not how:
                    for fn, s0, e0 in writer_call_args(code, a - 1, end + 1):
                        if s0 == a and e0 == end:
                            how = f"{fn}()"
                if how:
                    out.mentions[name].append((rel, module))
                    out.writes.append((module, Access(rel, line(a), name, f.name, how, via=alias)))
        scan_pair_kinds(code, f, rel, line, out)
        scan_pair_loops(code, f, rel, line, out)


def scan_pair_kinds(code, f, rel, line, out):
    lines = []
    for m in re.finditer(r"\b(" + "|".join(PAIR_KINDS) + r")\b", code[f.body:f.end]):
        s, e = f.body + m.start(), f.body + m.end()
        j = skip_ws_back(code, s - 1)
        before = code[j - 1:j + 1]
        after = code[skip_ws(code, e):skip_ws(code, e) + 2]
        if before in ("==", "!=") or after in ("==", "!=") or code[max(f.body, j - 3):j + 1] == "case":
            lines.append(line(s))
    if lines:
        out.kind_switches.append((f.name, rel, sorted(set(lines))))


def scan_pair_loops(code, f, rel, line, out):
    ftext = code[f.start:f.end]

    def initialised_from(name, pattern):
        """Is the local `name` declared or assigned in this function from an expression matching pattern?"""
        for m in re.finditer(r"\b" + re.escape(name) + r"\s*=(?!=)", ftext):
            rhs = ftext[m.end():expression_end(ftext, m.end())]
            if re.search(pattern, rhs):
                return True
        return False

    start_member = r"(?:->|\.)\s*\w+_start\b"
    npairs_member = r"(?:->|\.)\s*npairs\b"
    for m in re.finditer(r"\bfor\s*\(", code[f.body:f.end]):
        open_ = f.body + m.end() - 1
        head = code[open_ + 1:match_forward(code, open_)]
        parts = [p.strip() for _, p in split_top(head, ";")]
        if len(parts) != 3:
            continue
        init, cond, _ = parts
        where = f"{rel}:{line(open_)}"
        a = re.fullmatch(r"(?:[A-Za-z_]\w*\s+)?([A-Za-z_]\w*)\s*=\s*([\w.>\s-]+?)\s*\[\s*(\w+)\s*\]", init)
        if a:
            var, arr, idx = a.group(1), re.sub(r"\s+", "", a.group(2)), a.group(3)
            b = re.fullmatch(re.escape(var) + r"\s*<\s*([\w.>\s-]+?)\s*\[\s*" + re.escape(idx) + r"\s*\+\s*1\s*\]", cond)
            if b and re.sub(r"\s+", "", b.group(1)) == arr:
                body_start = match_forward(code, open_) + 1
                body = code[body_start:statement_end(code, body_start) + 1]
                if re.search(start_member, arr) or (IDENT.fullmatch(arr) and initialised_from(arr, start_member)):
                    out.pair_loops.append((where, "neighbour list", f.name))
                elif re.search(r"\b(?:\w+_)?nbr\s*\[\s*" + re.escape(var) + r"\s*\]", body):
                    out.pair_loops.append((where, "neighbour list (reads nbr[%s])" % var, f.name))
                else:
                    out.not_pair_loops.append((where, f"{arr}[{idx}] .. {arr}[{idx} + 1] is neither a *_start neighbour array nor read with *nbr[{var}]", f.name))
                continue
        c = re.fullmatch(r"([A-Za-z_]\w*)\s*<\s*(.+)", cond)
        if c:
            rhs = c.group(2).strip()
            if re.search(npairs_member, rhs) or (IDENT.fullmatch(rhs) and initialised_from(rhs, npairs_member)):
                out.pair_loops.append((where, "pair table", f.name))


# ------------------------------------------------------------------------------------------- the counts


class Found:
    def __init__(self):
        self.mentions = defaultdict(list)  # field -> [(file, module)] of every access
        self.writes = []  # [(module, Access)]
        self.kind_switches = []  # [(function, file, lines)]
        self.pair_loops = []  # [(file:line, kind, function)]
        self.not_pair_loops = []


def owners_of(found, names, overrides):
    """field -> (owner module, how it was decided)."""
    by_module = defaultdict(lambda: defaultdict(int))
    for module, w in found.writes:
        by_module[w.field][module] += 1
    owners = {}
    for name in names:
        rule = next((mod for pat, mod in overrides if fnmatch.fnmatchcase(name, pat)), None)
        if rule:
            owners[name] = (rule, "override")
            continue
        counts = by_module.get(name)
        if not counts:
            mods = sorted({m for _, m in found.mentions.get(name, [])})
            owners[name] = (mods[0] if mods else "-", "no writes")
            continue
        best = max(counts.values())
        tied = [m for m, c in counts.items() if c == best]
        if len(tied) > 1:  # the module of the alphabetically first file that mentions the field
            first = sorted((f, m) for f, m in found.mentions[name] if m in tied)
            tied = [first[0][1]] if first else sorted(tied)
        owners[name] = (tied[0], f"writes {best}" + (" (tie)" if list(counts.values()).count(best) > 1 else ""))
    return owners


def analyse(root, overrides=None):
    overrides = OWNER_OVERRIDES if overrides is None else overrides
    lib = root / "libspam"
    simimpl = lib / "include" / "spam" / "impl" / "simimpl.h"
    names, nested, sim_typed = parse_fields(simimpl.read_text())
    # members that are objects of their own (SpamModel model, SpamStage stage: spam/impl/stageimpl.h) count as one
    # field of SpamSim, and their own fields are tracked for the writes as model.dim, stage.rec, ...
    sim_code = code_of(simimpl.read_text())
    for tag, typ in (("_n_SpamModel", "SpamModel"), ("_n_SpamStage", "SpamStage"), ("_n_SpamLists", "SpamLists"), ("_n_SpamParticles", "SpamParticles"),
                     ("_n_SpamObservers", "SpamObservers"), ("_n_SpamMonitoring", "SpamMonitoring"), ("_n_SpamScene", "SpamScene")):
        for header in sorted((lib / "include" / "spam" / "impl").glob("*.h")):
            text = header.read_text()
            if re.search(r"struct\s+" + tag + r"\s*\{", code_of(text)):
                members = [n.split(".", 1)[1] for n in parse_fields(text.replace(tag, "_p_SpamSim"))[0] if "." in n] or parse_fields(text.replace(tag, "_p_SpamSim"))[0]
                for m in re.finditer(r"\b" + typ + r"\s+([A-Za-z_]\w*)\s*;", sim_code[sim_code.find("struct _p_SpamSim"):]):
                    nested[m.group(1)] = [n for n in members if "." not in n]
                break

    seeing, c_files, headers = include_closure(lib)
    rel = lambda p: p.relative_to(root).as_posix()

    sources = sorted(list((lib / "src").rglob("*.c")) + list((lib / "src").rglob("*.h")))
    texts = {rel(p): p.read_text(errors="replace") for p in sources}
    sim_members = set()  # SpamSim members of other structs
    for text in texts.values():
        code = code_of(text)
        for a, b in top_level_blocks(code)[1]:
            s = Scope()
            sim_declarations(code, a + 1, b - 1, s)
            sim_members |= s.plain
    model = Model(names, nested, sim_typed, sim_members, readonly_parameters(lib))
    found = Found()
    for r, text in texts.items():
        scan_file(r, text, model, found)

    seen, sites = set(), []  # one write a (file, line, field, alias): PetscCalloc4(.., &w->a, .., &w->b) is one site
    for module, w in found.writes:
        key = (w.file, w.line, w.field, w.via)
        if key not in seen:
            seen.add(key)
            sites.append((module, w))
    found.writes = sites
    # the module that defines each function of libspam/src: an address handed to the owner's own function
    # (SpamHaloDestroy(&sim->halo) from sim/) is written by the owner's code, the caller only holds the field
    defined = {}
    for r, text in texts.items():
        if r.endswith(".c") and r.count("/") >= 3:
            for f in top_level_blocks(code_of(text))[0]:
                defined.setdefault(f.name, r.split("/")[2])
    owners = owners_of(found, names + [f"{o}.{m}" for o in nested for m in nested[o] if f"{o}.{m}" not in names], overrides)
    foreign = defaultdict(list)
    delegated = 0
    for module, w in found.writes:
        if owners[w.field][0] == module:
            continue
        m = re.fullmatch(r"&([A-Za-z_]\w*)\(\)", w.how)
        if m and defined.get(m.group(1)) == owners[w.field][0]:
            delegated += 1
            continue
        foreign[w.field].append((module, w))

    seeing_c = [rel(f) for f in c_files if f in seeing]
    seeing_h = [rel(h) for h in headers if h in seeing]
    return {
        "counts": {
            "sim_fields": len(names),
            "files_seeing_sim": len(seeing_c) + len(seeing_h),
            "foreign_writes": sum(len(v) for v in foreign.values()),
            "pair_kind_switches": len([k for k in found.kind_switches if k[1] != TABLE]) + any(k[1] == TABLE for k in found.kind_switches),
            "pair_loops": len(found.pair_loops),
        },
        "info": {
            "c_files": len(c_files),
            "c_files_seeing_sim": len(seeing_c),
            "headers_seeing_sim": len(seeing_h),
            "writes": len(found.writes),
            "delegated": delegated,
        },
        "fields": names,
        "seeing_c": seeing_c,
        "seeing_h": seeing_h,
        "not_seeing_c": [rel(f) for f in c_files if f not in seeing],
        "owners": owners,
        "foreign": foreign,
        "found": found,
    }


# ---------------------------------------------------------------------------------------------- output


def report(r, owners_table=False):
    c, info, out = r["counts"], r["info"], []
    out.append(f"sim_fields: {c['sim_fields']}  (struct _p_SpamSim, libspam/include/spam/impl/simimpl.h)")
    out.append(f"files_seeing_sim: {c['files_seeing_sim']}  ({info['c_files_seeing_sim']} of the {info['c_files']} .c files, {info['headers_seeing_sim']} private headers)")
    out.append("  .c files that see it:")
    out += [f"    {f}" for f in r["seeing_c"]]
    out.append("  private headers that see it:")
    out += [f"    {f}" for f in r["seeing_h"]]
    out.append("  .c files that do not:")
    out += [f"    {f}" for f in r["not_seeing_c"]]
    out.append(f"foreign_writes: {c['foreign_writes']}  (of {info['writes']} writes of SpamSim fields; {info['delegated']} more are addresses handed to the owner's own functions)")
    for field, ws in sorted(r["foreign"].items(), key=lambda kv: (-len(kv[1]), kv[0])):
        owner, why = r["owners"][field]
        out.append(f"  {field} ({len(ws)}; owner {owner}, {why}):")
        for _, w in sorted(ws, key=lambda mw: (mw[1].file, mw[1].line)):
            via = f" via {w.via}" if w.via else ""
            out.append(f"    {w.where()}  {w.func}  {w.how}{via}")
    out.append(f"pair_kind_switches: {c['pair_kind_switches']}  (functions comparing with SPAM_PAIR_* or with case SPAM_PAIR_*)")
    for fn, f, lines in r["found"].kind_switches:
        out.append(f"  {fn}  {f}:{','.join(map(str, lines))}")
    out.append(f"pair_loops: {c['pair_loops']}  (for loops over a neighbour list or the pair table)")
    for where, kind, fn in r["found"].pair_loops:
        out.append(f"  {where}  {kind}  {fn}")
    if r["found"].not_pair_loops:
        out.append("  not counted:")
        for where, why, fn in r["found"].not_pair_loops:
            out.append(f"    {where}  {fn}: {why}")
    if owners_table:
        out.append("owners (field: module, rule):")
        for name in r["fields"]:
            owner, why = r["owners"][name]
            out.append(f"  {name}: {owner} ({why})")
    return "\n".join(out)


def check(r, path, print=print):
    """0 if every count is within its bound in the JSON file at path, else 1 (naming each count above)."""
    bounds = json.loads(Path(path).read_text())
    status = 0
    for key in COUNTS:
        if key not in bounds:
            print(f"structure_counts: {path} has no bound for {key} (now {r['counts'][key]}): add it")
            status = 1
            continue
        now, bound = r["counts"][key], bounds[key]
        if now > bound:
            print(f"structure_counts: {key} is {now}, above its bound {bound} in {path}: the data got more tangled "
                  f"(run share/tools/structure_counts.py to see where)")
            status = 1
        elif now < bound:
            print(f"structure_counts: note: {key} is {now}, below its bound {bound}: lower the bound in {path}")
    if status == 0:
        print("structure_counts: " + ", ".join(f"{k} {r['counts'][k]} <= {bounds[k]}" for k in COUNTS))
    return status


# --------------------------------------------------------------------------------------------- selftest

SELFTEST_FILES = {
    "libspam/include/spam/impl/simimpl.h": """
/* struct _p_SpamSim { PetscInt fake_in_a_comment; }; */
#include <spam/impl/lowimpl.h>
struct _p_SpamSim {
  PETSCHEADER(struct _SpamSimOps);
  PetscReal a, b[3]; /* two fields; c is not one */
  PetscInt  n;
  SpamSim   twin;
  char      name[8], *label;
  struct {
    PetscInt   cap;
    PetscReal *rec, *rho;
  } obs;
  PetscErrorCode (*hook)(SpamSim, PetscInt);
};
""",
    "libspam/include/spam/impl/lowimpl.h": "typedef struct { PetscInt *sym_start, *sym_nbr; } SpamNeighbors;\n",
    "libspam/include/spam/impl/upimpl.h": "#include <spam/impl/simimpl.h>\n",
    "libspam/src/alpha/local.h": '#include "../../include/spam/impl/upimpl.h"\nPetscReal Peek(const PetscReal *x);\nvoid Poke(PetscInt *, const char[]);\n',
    "libspam/src/alpha/a.c": """
#include <spam/impl/simimpl.h>
static PetscErrorCode Set(SpamSim sim, SpamNeighbors *nb, PetscInt kind)
{
  PetscInt cell_start[4], *start = nb->sym_start;
  sim->a = 1.0;                                 /* sim->n = 3; a comment: no write */
  sim->a += 2.0;
  PetscCall(PetscOptionsReal("-a", "sim->n = 4", "Set", sim->a, &sim->a, NULL));
  if (sim->a == 1.0 && sim->n >= 2) return 0;   /* comparisons: no write */
  for (PetscInt i = 0; i < 3; i++)
    for (PetscInt q = start[i]; q < start[i + 1]; q++) (void)q;       /* a pair loop */
  for (PetscInt k = cell_start[i]; k < cell_start[i + 1]; k++) (void)k; /* cells: none */
  if (kind == SPAM_PAIR_MD) return 1;
  return 0;
}
static void Walk(const PetscInt *start, const PetscInt *nbr, const PetscInt *perm, PetscInt n)
{
  for (PetscInt i = 0; i < n; i++) {
    for (PetscInt q = start[i]; q < start[i + 1]; q++) { PetscInt j = nbr[q]; (void)j; } /* a pair loop */
    for (PetscInt k = start[i]; k < start[i + 1]; k++) { PetscInt j = perm[k]; (void)j; } /* cells: none */
  }
}
static PetscInt Kind(PetscInt kind, PetscBool flag)
{
  PetscInt k = flag ? SPAM_PAIR_MD : SPAM_PAIR_NONE; /* no switch */
  switch (kind) {
  case SPAM_PAIR_NONE: return k;
  default: return 0;
  }
}
""",
    "libspam/src/beta/b.c": """
#include "../alpha/local.h"
typedef struct { SpamSim sim; } Ctx;
PetscErrorCode Other(SpamSim sim, SpamSim *simp, Ctx *ctx, SpamPairTable *pt)
{
  SpamSim    twin = sim->twin, pair[2] = {sim, twin};
  PetscReal *pa   = &sim->a;
  const PetscReal *ra = &sim->a;
  sim->n = 1;
  twin->n++;
  (*simp)->n = 0;
  sim->a = 5.0;             /* foreign: alpha writes a most */
  sim->twin->a = 0.0;       /* foreign, through the twin */
  *pa = 2.0;                /* foreign, through an alias */
  x = ra[0] + sim->b[0];
  PetscCall(PetscStrncpy(sim->name, "x", 8));
  PetscCall(PetscFree(sim->label));
  sim->obs.cap = 3;         /* foreign by the override: obs.* belongs to gamma */
  ctx->sim->b[1] = 1.0;
  pair[1]->b[2] = 1.0;
  const char *s = "sim->a = 7;";
  for (PetscInt k = 0; k < pt->npairs; k++) (void)k; /* a pair loop */
  y = Peek(&sim->a);        /* a const pointer: no write */
  Poke(&sim->n, sim->name); /* a write of n */
  return 0;
}
""",
    "libspam/src/gamma/c.c": """
typedef struct { PetscReal a; } *Foo;
void F(Foo s) { s->a = 1; }  /* not a SpamSim */
""",
}
SELFTEST_OVERRIDES = [("obs.*", "gamma")]


def selftest():
    tmp = Path(tempfile.mkdtemp(prefix="structure_counts_"))
    try:
        for rel, text in SELFTEST_FILES.items():
            (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
            (tmp / rel).write_text(text)
        failures = []
        try:
            r = analyse(tmp, SELFTEST_OVERRIDES)
        except Exception as e:  # a crash is a failure too, with its cause
            import traceback
            traceback.print_exc()
            print(f"structure_counts selftest: FAILED ({e!r})")
            return 1

        def expect(what, got, want):
            if got != want:
                failures.append(f"{what}: got {got!r}, want {want!r}")

        expect("fields", r["fields"], ["a", "b", "n", "twin", "name", "label", "obs.cap", "obs.rec", "obs.rho", "hook"])
        expect("sim_fields", r["counts"]["sim_fields"], 10)
        expect("seeing .c", r["seeing_c"], ["libspam/src/alpha/a.c", "libspam/src/beta/b.c"])
        expect("seeing headers", r["seeing_h"], ["libspam/include/spam/impl/upimpl.h", "libspam/src/alpha/local.h"])
        expect("c files", r["info"]["c_files"], 3)
        writes = sorted((m, w.field, w.line, w.how, w.via) for m, w in r["found"].writes)
        expect("writes", writes, sorted([
            ("alpha", "a", 6, "=", None), ("alpha", "a", 7, "+=", None), ("alpha", "a", 8, "&PetscOptionsReal()", None),
            ("beta", "n", 9, "=", None), ("beta", "n", 10, "++", None), ("beta", "n", 11, "=", None),
            ("beta", "a", 12, "=", None), ("beta", "a", 13, "=", None), ("beta", "a", 14, "=", "pa"),
            ("beta", "name", 16, "PetscStrncpy()", None), ("beta", "label", 17, "PetscFree()", None),
            ("beta", "obs.cap", 18, "=", None), ("beta", "b", 19, "=", None), ("beta", "b", 20, "=", None), ("beta", "n", 24, "&Poke()", None)]))
        expect("owner of a", r["owners"].get("a", (None, None))[0], "alpha")
        expect("owner of n", r["owners"].get("n", (None, None))[0], "beta")
        expect("owner of obs.cap", r["owners"].get("obs.cap", (None, None)), ("gamma", "override"))
        expect("foreign", sorted((f, w.line) for f, ws in r["foreign"].items() for _, w in ws), [("a", 12), ("a", 13), ("a", 14), ("obs.cap", 18)])
        expect("foreign_writes", r["counts"]["foreign_writes"], 4)
        expect("kind switches", [(fn, f) for fn, f, _ in r["found"].kind_switches], [("Set", "libspam/src/alpha/a.c"), ("Kind", "libspam/src/alpha/a.c")])
        expect("pair loops", [(w, k) for w, k, _ in r["found"].pair_loops],
               [("libspam/src/alpha/a.c:11", "neighbour list"), ("libspam/src/alpha/a.c:19", "neighbour list (reads nbr[q])"), ("libspam/src/beta/b.c:22", "pair table")])
        expect("not pair loops", [w for w, _, _ in r["found"].not_pair_loops], ["libspam/src/alpha/a.c:12", "libspam/src/alpha/a.c:20"])
        expect("pair_loops", r["counts"]["pair_loops"], 3)
        # the ratchet: a count above its bound fails, below it passes with a note, a missing bound fails
        bounds = tmp / "bounds.json"
        for given, status in ((dict(r["counts"]), 0), ({**r["counts"], "pair_loops": 2}, 1), ({**r["counts"], "foreign_writes": 9}, 0), ({"sim_fields": 10}, 1)):
            bounds.write_text(json.dumps(given))
            expect(f"--check with {given}", check(r, bounds, print=lambda *a: None), status)
        expect("strip", strip_c('x = "a/*b" /* c "d" */ // e\n'), 'x = "    " ' + ' ' * 11 + ' ' + ' ' * 4 + '\n')
        for f in failures:
            print(f"structure_counts selftest: {f}")
        print(f"structure_counts selftest: {'FAILED' if failures else 'ok'}")
        return 1 if failures else 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter, epilog="See the top of the script for the definitions.")
    ap.add_argument("--root", type=Path, default=ROOT, help="the project's root (default: two levels above this script)")
    ap.add_argument("--json", action="store_true", help="print the counts as JSON")
    ap.add_argument("--check", metavar="FILE", help="compare the counts with the upper bounds in FILE (JSON): exit 1 if one is above")
    ap.add_argument("--owners", action="store_true", help="also print the owner of every field")
    ap.add_argument("--selftest", action="store_true", help="run the counter on a synthetic tree with known answers")
    args = ap.parse_args(argv)
    if args.selftest:
        return selftest()
    r = analyse(args.root.resolve())
    if args.check:
        return check(r, args.check)
    if args.json:
        print(json.dumps({**r["counts"], **r["info"]}, indent=2))
        return 0
    print(report(r, args.owners))
    return 0


if __name__ == "__main__":
    sys.exit(main())
