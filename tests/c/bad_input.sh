#!/usr/bin/env bash
# The bad-input corpus: every line of TABLE is "ARGS | PATTERN". Each case runs SPAM with its own -spam_summary and
# -spam_output in an empty directory (unless ARGS give their own) and must: exit non-zero, not by a signal (a crash)
# nor a timeout (a hang), print PATTERN (fixed text), and leave that directory empty (no output, no .part). ARGS may
# use $P36, $COUETTE, $TUBE, $SCENES, $OPTS (tests/c/options), $FIX (fixture files made here), $OUT (the case's
# directory), $RO (a read-only file system) and $FULL (a 64 KiB file system, left empty too). ARGS starting with
# @np2 run on 2 ranks (MPIEXEC, default mpiexec).
#   bad_input.sh SPAM TABLE [SECONDS]
# ($RO, $FULL: SPAM_BAD_NS=no skips the mounts, to try the fallback.) $RO and $FULL are tmpfs mounts in a mount namespace of this script's own (unshare -m: nothing is left mounted
# when it ends). Where mounting is refused (no privilege), the $RO cases are skipped with the reason printed and
# $FULL is a directory under `ulimit -f` (a write past 64 KiB fails with EFBIG; SIGXFSZ is ignored).
set -u
spam=$1 table=$2 limit=${3:-60}
if [ -z "${SPAM_BAD_NS:-}" ] && [ "$(id -u)" = 0 ] && command -v unshare > /dev/null && unshare -m true 2> /dev/null; then
  SPAM_BAD_NS=unshared exec unshare -m --propagation private "$0" "$@"
fi
MPIEXEC=${MPIEXEC:-mpiexec}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
root=$(cd "$(dirname "$0")/../.." && pwd)
SCENES=$root/share/scenes OPTS=$root/tests/c/options
P36="-options_file $SCENES/periodic36.opts" COUETTE="-options_file $SCENES/couette.opts" TUBE="-options_file $SCENES/shocktube.opts"
work=$(mktemp -d "${TMPDIR:-/tmp}/spam-bad-XXXXXX")
trap 'umount "$work/ro" "$work/full" 2> /dev/null; rm -rf "$work"' EXIT
FIX=$work/fix
mkdir -p "$FIX/adir"
printf -- '-spam_h 1.5\n\001\000\002\003 binary\n' > "$FIX/binary.opts"
printf -- '-spam_h 1.5\n-spam_mass 1\n-spam_h 2\n' > "$FIX/twice.opts"
printf -- '-options_file twice_inc.opts\n' > "$FIX/rec.opts"
printf -- '-options_file rec.opts\n' > "$FIX/twice_inc.opts"
printf -- '-spam_hh 1.5\n' > "$FIX/misspelled.opts"
# two smoothed particles at one point, one of them through the periodic wrap
printf '3\nLattice="4 0 0 0 4 0 0 0 1" Origin="0 0 0" pbc="T T F" Properties=species:S:1:pos:R:3:velo:R:3\n' > "$FIX/coincident.xyz"
printf 'fluid 1 1 0 0 0 0\nfluid 3 2 0 0 0 0\nfluid 5 1 0 0 0 0\n' >> "$FIX/coincident.xyz"
RO=$work/ro FULL=$work/full
mkdir -p "$RO" "$FULL"
ro_why="" full_ulimit=""
if [ "${SPAM_BAD_NS:-}" = unshared ] && mount -t tmpfs -o size=64k,ro tmpfs "$RO" 2> "$work/mount.err" && mount -t tmpfs -o size=64k tmpfs "$FULL" 2>> "$work/mount.err"; then
  echo "read-only and full file systems: tmpfs mounts at $RO, $FULL"
else
  ro_why="no read-only tmpfs: not root, no unshare -m, or mount refused $(head -1 "$work/mount.err" 2> /dev/null)"
  full_ulimit=64
  export PMIX_MCA_gds=hash # PMIx's shared-memory store is a file larger than the limit
  echo "skipping the \$RO cases: $ro_why; \$FULL is ulimit -f 64"
fi
: > "$FIX/empty.opts"
n=0 failed=0
while IFS= read -r line || [ -n "$line" ]; do
  case "$line" in '#'* | '') continue ;; esac
  args=${line%%|*} pattern=${line#*|}
  pattern=${pattern# } pattern=${pattern% }
  n=$((n + 1))
  OUT=$work/case$n
  mkdir -p "$OUT"
  case "$args" in *'$RO'*) if [ -n "$ro_why" ]; then
    echo "skip $n: $args ($ro_why)"
    n=$((n - 1))
    continue
  fi ;; esac
  case "$args" in *'$FULL'*'.h5'*) if [ -n "$full_ulimit" ]; then
    # HDF5 1.10 cannot close a file whose extension (ftruncate) failed with EFBIG, and crashes in its own clean-up
    # at MPI_Finalize (H5F__close_cb): a limit of ulimit -f, not of a full disk, where ftruncate makes a hole
    echo "skip $n: $args (HDF5 under ulimit -f: EFBIG from ftruncate, not a full disk)"
    n=$((n - 1))
    continue
  fi ;; esac
  launch=("$spam")
  case "$args" in @np2*) args=${args#@np2} launch=("$MPIEXEC" -n 2 "$spam") ;; esac
  eval "set -- $args"
  # the case's own summary or output paths replace the defaults (an option given twice is an error)
  defaults=()
  case " $args " in *" -spam_summary "*) ;; *) defaults+=(-spam_summary "$OUT/s.json") ;; esac
  case " $args " in *" -spam_output "* | *'$FULL'*) ;; *) defaults+=(-spam_output "$OUT/o.h5") ;; esac
  fsize=""
  case "$args" in *'$FULL'*) fsize=$full_ulimit ;; esac
  out=$(cd "$root" && { [ -z "$fsize" ] || { trap '' XFSZ && ulimit -f "$fsize"; }; } && timeout -s KILL "$limit" "${launch[@]}" "${defaults[@]}" "$@" 2>&1 < /dev/null)
  rc=$?
  why=""
  if [ $rc -eq 0 ]; then why="exit status 0"
  elif [ $rc -ge 124 ]; then why="exit status $rc: a crash, a signal or a hang (limit ${limit}s)"
  elif ! grep -qF -- "$pattern" <<<"$out"; then why="the message does not mention: $pattern"
  elif [ -n "$(find "$OUT" "$FULL" -mindepth 1)" ]; then why="left behind: $(find "$OUT" "$FULL" -mindepth 1 | tr '\n' ' ')"
  fi
  rm -rf "${FULL:?}"/* 2> /dev/null
  if [ -n "$why" ]; then
    failed=$((failed + 1))
    echo "FAIL $n: $args"
    echo "     $why"
    printf '%s\n' "$out" | tail -3 | sed 's/^/     | /'
  else
    echo "ok   $n: [$rc] $(printf '%s' "$out" | grep -F -- "$pattern" | head -1 | cut -c1-150)"
  fi
done < "$table"
echo "$((n - failed)) of $n bad-input cases ok"
[ $failed -eq 0 ] && [ $n -gt 0 ]
