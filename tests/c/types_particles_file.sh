#!/usr/bin/env bash
# User-named types through the particles scene: binary_md's first frame written as extended XYZ and read back by
# -spam_scene particles, once by the type column (the numbers of -spam_types) and once by the species names alone
# (the type column dropped), continues as the lattice run does, bit for bit:
#   types_particles_file.sh SPAM TEST_REGRESSION WORKDIR SCENE.opts
set -euo pipefail
spam=$1 reg=$2 work=$3 scene=$4
xyz=$work/types_particles.xyz names=$work/types_particles_names.xyz state=$work/types_particles.state
"$spam" -options_file "$scene" -ts_max_steps 1 -spam_output_xyz "$xyz" > /dev/null
"$reg" -options_file "$scene" -steps 200 -write "$state" > /dev/null
"$reg" -options_file "$scene" -spam_scene particles -spam_particles_file "$xyz" -spam_particles_frame 0 -steps 200 -rtol 0 -compare "$state"
# the first frame with the type column dropped: species by name (argon, atom) only
awk 'NR == 1 { n = $1 } NR == 2 { sub(/type:I:1:/, "") } NR > 2 && NR <= n + 2 { $9 = ""; $0 = $0; $1 = $1 } NR <= n + 2 { print }' "$xyz" > "$names"
grep -q "^argon " "$names"
"$reg" -options_file "$scene" -spam_scene particles -spam_particles_file "$names" -spam_particles_frame 0 -steps 200 -rtol 0 -compare "$state"
