#!/usr/bin/env bash
# The main job: set up, then run the periodic 36-particle gas of the seed's section 5 (10^4 RK4 steps),
# print its figures beside the paper's, and draw its energies to out/periodic36.png.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
source "$top/share/tools/setup.sh"
cd "$top"
mkdir -p out
build/spam -options_file share/scenes/periodic36.opts -spam_monitor 1000 -spam_summary out/periodic36.json -spam_output out/periodic36.h5 -spam_output_every 100
/usr/bin/python3 drivers/python/plot_energies.py out/periodic36.json out/periodic36.png
echo "summary: out/periodic36.json   picture: out/periodic36.png   particles: out/periodic36.h5 (+ .xmf for ParaView)"
