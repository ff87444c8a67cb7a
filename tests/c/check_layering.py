"""The layer order the code obeys (run by ctest as `layering`):
  - interact/ (the pure pair functions) includes nothing but petscsys.h and its own headers;
  - MPI outside parallel/ only for reductions, broadcasts of a decision and rank queries: no point-to-point
    messages, gathers, scatters or star forests;
  - no private header includes one of a layer above it, and ts/ (spam's TS types) reads the state layout, never
    SpamSim (no simimpl.h);
  - kernels, equations of state and potentials, and util/ (the registries' names for messages, below them
    all), know nothing of DM, TS or MPI;
  - no module calls a function defined in a module above it, in the order
    interact < util < kernel < eos < potential < stats < analysis < ts < parallel < pairs < terms < model < io < monitor < lyapunov
    < scene < sim; lyapunov/ sits above model/ (its tangent RHS composes the model's RHS, the sequencer) and
    monitor/ (it reports through a monitor and the figures), below sim/, which alone drives it (set-up, the
    steps' pre- and post-step calls); nothing below may know the tangent vectors;
  - every function of spam.h has a manual page.
Exits non-zero, naming file and line, at the first breach of each rule."""
import re
import sys
from pathlib import Path

src = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[2] / "libspam")
errors = []
include = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def includes(path):
    for n, line in enumerate(path.read_text().splitlines(), 1):
        m = include.match(line)
        if m:
            yield n, m.group(1)


for f in sorted((src / "src" / "interact").glob("*.h")):
    for n, inc in includes(f):
        if inc != "petscsys.h" and not (src / "src" / "interact" / inc).exists():
            errors.append(f"{f}:{n}: interact/ includes {inc}: pair functions know only petscsys.h and each other")

allowed = {"MPI_Allreduce", "MPIU_Allreduce", "MPI_Reduce", "MPI_Comm_rank", "MPI_Comm_size", "MPI_Bcast", "MPI_Barrier"}
call = re.compile(r"\b(MPIU?_[A-Z][a-z][A-Za-z_]*|PetscSF[A-Z][A-Za-z]*)\s*\(")
for f in sorted((src / "src").rglob("*.c")):
    if f.parent.name == "parallel":
        continue
    for n, line in enumerate(f.read_text().splitlines(), 1):
        for name in call.findall(line):
            if name not in allowed:
                errors.append(f"{f}:{n}: {name} outside parallel/: only reductions and rank queries belong there")

# layers of the private headers, lowest first: a header may include its own layer and those below
layers = ["types.h", "utilimpl.h", "tensor.h", "kernelimpl.h", "eosimpl.h", "potentialimpl.h", "statsimpl.h", "analysisimpl.h", "layoutimpl.h", "parallelimpl.h", "pairsimpl.h", "stageimpl.h", "termimpl.h", "modelimpl.h", "ioimpl.h", "monitorimpl.h", "lyapunovimpl.h", "sceneimpl.h", "simimpl.h"]
rank = {name: k for k, name in enumerate(layers)}
for f in sorted(list((src / "include" / "spam").glob("*.h")) + list((src / "include" / "spam" / "impl").glob("*.h"))):
    for n, inc in includes(f):
        base = Path(inc).name
        if base in rank and f.name in rank and rank[base] > rank[f.name]:
            errors.append(f"{f}:{n}: {f.name} includes {base}, a layer above it")
for sub, banned in (("ts", ("simimpl.h",)), ("util", ("simimpl.h", "petscdm", "petscts", "mpi.h")), ("kernel", ("simimpl.h", "petscdm", "petscts", "mpi.h")), ("eos", ("simimpl.h", "petscdm", "petscts", "mpi.h")),
                    ("potential", ("simimpl.h", "petscdm", "petscts", "mpi.h"))):
    for f in sorted((src / "src" / sub).glob("*.c")):
        for n, inc in includes(f):
            if any(b in inc for b in banned):
                errors.append(f"{f}:{n}: {sub}/ includes {inc}")
        text = f.read_text()
        if sub != "ts" and re.search(r"\b(MPI_|DMSwarm|TSStep|PetscSF)", text):
            errors.append(f"{f}: {sub}/ uses DM, TS or MPI")

# the call graph between modules, with comments and strings removed
order = ["interact", "util", "kernel", "eos", "potential", "stats", "analysis", "ts", "parallel", "pairs", "terms", "model", "io", "monitor", "lyapunov", "scene", "sim"]
level = {m: k for k, m in enumerate(order)}
strip = re.compile(r'/\*.*?\*/|//[^\n]*|"(?:\\.|[^"\\])*"', re.S)
definition = re.compile(r"^(?:PetscErrorCode|PetscReal|PetscBool|PetscInt|void\s*\*|void\s)\s*(Spam\w+)\s*\(", re.M)
defined, sources = {}, {}
for f in sorted((src / "src").rglob("*.c")):
    text = strip.sub(" ", f.read_text())
    sources[f] = text
    for name in definition.findall(text):
        defined[name] = f.parent.name
for f, text in sources.items():
    mod = f.parent.name
    if mod not in level:
        errors.append(f"{f}: module {mod} has no place in the layer order of check_layering.py")
        continue
    for name in sorted(set(re.findall(r"\b(Spam\w+)\s*\(", text))):
        callee = defined.get(name)
        if callee and callee != mod and level[callee] > level[mod]:
            errors.append(f"{f}: {mod}/ calls {name} of {callee}/, a module above it")

# every function of the public header has a PETSc-style manual page (/*@ ... @*/) at its definition
public = re.findall(r"PETSC_EXTERN\s+[\w\s\*]+?\b(Spam\w+)\s*\(", (src / "include" / "spam.h").read_text())
for name in public:
    for f in sorted((src / "src").rglob("*.c")):
        text = f.read_text()
        m = re.search(r"^(?:PetscErrorCode|PetscReal|void\s*\*)\s*" + name + r"\(", text, re.M)
        if m:
            before = text[: m.start()]
            if before.rfind("@*/") < max(before.rfind("}"), 0) or before.rfind("@*/") < 0:
                errors.append(f"{f}: the public function {name} has no manual page (/*@ ... @*/)")
            break
    else:
        errors.append(f"{name}: declared in spam.h, defined nowhere in libspam/src")

for e in errors:
    print(e)
print(f"layering: {len(errors)} breaches")
sys.exit(1 if errors else 0)
