#!/usr/bin/env bash
# The main job, as far as the pipeline exists: start the demo profile under the process
# manager with recording on (the paper's stairs in real time, the robot balancing under
# whole_body_ctrl), ask contact_planner for the stairs climb with the handrail from the scene's
# task file, show the services' health, stop, and summarise the recording. Executing the climb
# in closed loop is still open (issue #6).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
MC="$ROOT/scripts/mc"
BUILD=${MC_BUILD_DIR:-$ROOT/build}
LOGS=${MC_LOG_DIR:-$ROOT/logs}
OUT="$ROOT/out/demo"
mkdir -p "$OUT" "$LOGS"

before=$(ls "$LOGS"/*.lcmlog 2>/dev/null || true)
"$MC" up demo --record
trap '"$MC" down >/dev/null 2>&1 || true' EXIT
sleep 2
# the simulation ran before the controller was up: start the robot again from the scene, balanced
"$BUILD/services/tools/mc_tool" reset
sleep 1
"$BUILD/services/tools/mc_tool" plan --timeout 90 | tee "$OUT/plan.txt" || echo "mc: the plan request failed (see above)" >&2
sleep "${MC_DEMO_SECONDS:-3}"
MC_STATUS_WAIT=2 "$MC" status | tee "$OUT/status.txt"
"$MC" down
trap - EXIT

log=$(comm -13 <(echo "$before" | sort) <(ls "$LOGS"/*.lcmlog | sort) | tail -n 1)
[ -n "$log" ] || { echo "mc: error: no recording was written" >&2; exit 1; }
{
  echo "recording: $log"
  echo "messages per channel:"
  "$BUILD/services/tools/mc_tool" logdump "$log" | awk '{n[$1]++} END {for (c in n) printf "  %-20s %d\n", c, n[c]}' | sort
} | tee "$OUT/summary.txt"
echo
echo "demo report: $OUT/summary.txt"
echo "replay it:   scripts/mc replay $log --only model_publisher   (with the live service running)"
