#!/bin/bash
# The final rerun of issue 20 on one commit, one suite at a time: d435i's clutter, ideal's
# occlusion, then the rest of d435i (occlusion, faults, a generated suite of 40 from seed 5309,
# paper_grid stratified to 140), then the rest of ideal (paper_grid, faults, clutter, the
# generated suite). Each suite writes its reports when it ends; every run's result is kept, so the
# script resumes where it
# stopped. Run it from a clean clone of the commit the results name:
#   [SKIP="d435i/clutter ..."] tools/final_rerun.sh OUT [ARCHIVE]
# ARCHIVE (from tools/carry_runs.sh save) is unpacked into OUT first when OUT does not exist yet.
# SKIP names realism/suite pairs whose reports are already committed for this code (the digests in
# their suite.json match), so a new machine does not spend the time on them again.
set -uo pipefail
out=${1:?usage: tools/final_rerun.sh OUT [ARCHIVE]}
archive=${2:-}
T=.venv/bin/trolleybot
if [ -n "$archive" ] && [ ! -d "$out" ]; then
  tools/carry_runs.sh restore "$archive" "$out" || exit 1
fi
skip=" ${SKIP:-} "
run() { echo "=== $(date -u +%FT%TZ) $*"; "$@"; echo "=== $(date -u +%FT%TZ) rc=$?"; }
suite() {  # suite REALISM NAME COMMAND...
  local realism=$1 name=$2; shift 2
  if [[ "$skip" == *" $realism/$name "* ]]; then echo "=== skip $realism/$name (SKIP)"; return; fi
  run "$@"
}
S="$T scenarios sweep" R="$T scenarios run" I=$out/ideal
# clutter first: its tight places meet the planner's Dubins paths (forward only) first. Then
# ideal's occlusion: on 894a175 it was the one suite worse than the ideal baseline
# (crowd_of_three_yaw300), and a failure there starts the whole rerun again. Seed 5309: 3141
# served the reruns on 911c2f0 and fc54d7c, and its gen006 shaped the generator's staging check.
# Under ideal, paper_grid first (c1968ed failed its bar), the generated suite (no baseline) last
suite d435i clutter $S clutter --realism d435i --workers 2 --out $out/clutter
suite ideal occlusion $S occlusion --realism ideal --workers 2 --out $I/occlusion
suite d435i occlusion $S occlusion --realism d435i --workers 2 --out $out/occlusion
suite d435i faults $S faults --realism d435i --workers 2 --out $out/faults
suite d435i generated $S --generated 5309:40 --realism d435i --workers 2 --out $out/generated
suite d435i paper_grid $R paper_grid --grid-yaws 4 --realism d435i --workers 2 --out $out/paper_grid
suite ideal paper_grid $R paper_grid --grid-yaws 4 --realism ideal --workers 2 --out $I/paper_grid
suite ideal faults $S faults --realism ideal --workers 2 --out $I/faults
suite ideal clutter $S clutter --realism ideal --workers 2 --out $I/clutter
suite ideal generated $S --generated 5309:40 --realism ideal --workers 2 --out $I/generated
