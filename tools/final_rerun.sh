#!/bin/bash
# The final rerun of issue 20 on one commit, one suite at a time: ideal's occlusion, then d435i
# (occlusion, clutter, faults, a generated suite of 40 from seed 5309, paper_grid stratified to
# 140), then the rest of ideal (clutter, faults, paper_grid, the generated suite). Each suite
# writes its reports when it ends; every run's result is kept, so the script resumes where it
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
ideal_occlusion() {
  suite ideal occlusion $T scenarios sweep occlusion --realism ideal --workers 2 --out $out/ideal/occlusion
}
# ideal's occlusion first: on 894a175 it was the one suite worse than the ideal baseline
# (crowd_of_three_yaw300), and a failure there starts the whole rerun again
ideal_occlusion
for realism in d435i ideal; do
  o=$out
  [ "$realism" = ideal ] && o=$out/ideal
  # the suites whose failures the last fixes were for first (occlusion, then clutter, whose rows
  # meet the same staging logic): a failure there is the one most likely
  [ "$realism" = d435i ] && suite $realism occlusion $T scenarios sweep occlusion --realism $realism --workers 2 --out $o/occlusion
  suite $realism clutter $T scenarios sweep clutter --realism $realism --workers 2 --out $o/clutter
  suite $realism faults $T scenarios sweep faults --realism $realism --workers 2 --out $o/faults
  # seed 3141 served the reruns on 911c2f0 and fc54d7c, and its gen006 shaped the generator's
  # staging check: a seed not used while tuning. Under ideal, paper_grid (which has an ideal
  # baseline) before the generated suite (which has none)
  if [ "$realism" = d435i ]; then
    suite $realism generated $T scenarios sweep --generated 5309:40 --realism $realism --workers 2 --out $o/generated
    suite $realism paper_grid $T scenarios run paper_grid --grid-yaws 4 --realism $realism --workers 2 --out $o/paper_grid
  else
    suite $realism paper_grid $T scenarios run paper_grid --grid-yaws 4 --realism $realism --workers 2 --out $o/paper_grid
    suite $realism generated $T scenarios sweep --generated 5309:40 --realism $realism --workers 2 --out $o/generated
  fi
done
