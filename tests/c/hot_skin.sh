#!/usr/bin/env bash
# The hot periodic36 gas (e0 1, kinetic energy 36) whose particles jump past half the default skin in one step
# right after a rebuild: the skin grows instead of the run stopping, the summary says so.
#   hot_skin.sh SPAM SCENE SEED SUMMARY
set -eu
spam=$1 scene=$2 seed=$3 summary=$4
rm -f "$summary"
"$spam" -options_file "$scene" -spam_e0 1 -spam_kinetic_energy 36 -spam_seed "$seed" -ts_max_steps 2000 -spam_summary "$summary" > /dev/null
/usr/bin/python3 - "$summary" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
f, c = d["figures"], d["cost"]
assert f["steps"] == 2000 and f["unstable"] == 0, (f["steps"], f["unstable"])
# RK4 at dt 0.05 with these speeds: the drift of a run with -spam_skin 1 (1.1e-5 to 1.5e-5), not more
assert abs(f["energy_drift_rel"]) <= 5e-5, f["energy_drift_rel"]
assert c["skin_start"] < c["skin_max"] <= 4.5 + 1e-12, c
assert c["skin_history"][0] == [0, c["skin_start"]] and c["skin_changes"] >= 1 and c["rebuilds"] > 0, c
print("ok: 2000 steps, drift %.3g, skin %g -> max %g, final %g, %d rebuilds" % (f["energy_drift_rel"], c["skin_start"], c["skin_max"], c["skin_final"], c["rebuilds"]))
PY
