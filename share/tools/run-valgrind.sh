#!/usr/bin/env bash
# Valgrind memcheck on short runs of periodic36, heatflow and couette (and the chaos twin), with Open MPI's and
# PMIx's suppressions; reports the errors whose stack holds one of spam's own frames (libspam, the driver) and the
# definite leaks allocated there. Zero is expected; the exit status is 1 otherwise.
#   share/tools/run-valgrind.sh [BUILD_DIR (build)] [STEPS (200)]
# Each run's full log is kept in BUILD_DIR/valgrind/SCENE.xml (all errors, MPI's and HDF5's too).
set -uo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$top/build} steps=${2:-200}
spam=$build/spam
[ -x "$spam" ] || { echo "no $spam: build first"; exit 1; }
command -v valgrind > /dev/null || { echo "valgrind is not installed (apt-get install valgrind)"; exit 1; }
supp=()
for f in /usr/share/openmpi/openmpi-valgrind.supp /usr/lib/x86_64-linux-gnu/pmix2/share/pmix/pmix-valgrind.supp; do
  [ -f "$f" ] && supp+=("--suppressions=$f")
done
out=$build/valgrind
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rc=0
cd "$top"
for scene in periodic36 heatflow couette chaos36; do
  t0=$(date +%s)
  valgrind --tool=memcheck --leak-check=full --show-leak-kinds=definite --num-callers=40 --track-origins=yes \
    "${supp[@]}" --xml=yes --xml-file="$out/$scene.xml" \
    "$spam" -options_file "share/scenes/$scene.opts" -ts_max_steps "$steps" -spam_summary "$out/$scene.json" \
    -spam_output "$out/$scene.h5" -spam_output_every 50 > "$out/$scene.log" 2>&1
  status=$?
  # the errors with a frame of spam's own: its library, its driver, or a function of its API (Spam*)
  /usr/bin/python3 - "$out/$scene.xml" "$scene" "$status" "$(($(date +%s) - t0))" << 'EOF' || rc=1
import sys, xml.etree.ElementTree as ET
path, scene, status, secs = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
root = ET.parse(path).getroot()
errs = root.findall("error")
ours = []
for e in errs:
    # the innermost frame past the allocator, the C library and PETSc's allocation wrappers: spam's or not (every
    # stack ends in spam's main, so "a spam frame anywhere" would count MPI_Init's own leaks)
    for f in e.find("stack").findall("frame"):
        obj, fn = f.findtext("obj") or "", f.findtext("fn") or ""
        if any(s in obj for s in ("vgpreload", "/libc.so", "/ld-linux")) or fn.startswith(("PetscMalloc", "PetscCalloc", "PetscRealloc", "PetscStrallocpy", "PetscTrMalloc", "PetscFree")):
            continue
        if "libspam" in obj or obj.endswith("/spam") or fn.startswith(("Spam", "Driver")):
            ours.append(e)
        break
print("%-11s exit %d, %s s: %d errors in all (MPI, HDF5, PETSc), %d in spam's frames" % (scene, status, secs, len(errs), len(ours)))
for e in ours[:10]:
    what = e.findtext("kind") + ": " + (e.findtext("what") or e.findtext("./xwhat/text") or "")
    print("  " + what)
    for f in e.findall("./stack/frame")[:8]:
        print("    %s %s:%s (%s)" % (f.findtext("fn"), f.findtext("file"), f.findtext("line"), f.findtext("obj")))
sys.exit(1 if ours or status not in (0, 3) else 0)
EOF
done
exit $rc
