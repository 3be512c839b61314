#!/usr/bin/env bash
# The main job: the paper's experiment (Sec. VII) in simulation. Start the demo profile under the
# process manager with recording on (bullet_sim on the paper's stairs in real time, the robot
# balancing under whole_body_ctrl), ask contact_planner for the climb with the handrail from the
# scene's task file, let the controller execute it (minutes of motion: the plan is quasi-static),
# stop, and write the report (planned versus executed CoM, contact forces, torques against their
# limits) under out/demo.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
MC="$ROOT/scripts/mc"
BUILD=${MC_BUILD_DIR:-$ROOT/build}
LOGS=${MC_LOG_DIR:-$ROOT/logs}
OUT="$ROOT/out/demo"
mkdir -p "$OUT" "$LOGS"

# --lockstep: the simulator steps once per controller command, as fast as the machine allows (for
# a machine too slow for real time; bullet_sim says so on MC_STATUS)
profile=demo
case "${1:-}" in
  --lockstep)
    STATE=${MC_STATE_DIR:-$ROOT/.mc}
    mkdir -p "$STATE"
    sed "s|^mode: .*|mode: lockstep|; s|\.\./|$ROOT/config/|g" "$ROOT/config/services/bullet_sim.yaml" >"$STATE/bullet_sim_lockstep.yaml"
    sed "s|config/services/bullet_sim.yaml|$STATE/bullet_sim_lockstep.yaml|" "$ROOT/config/launch/demo.yaml" >"$STATE/demo_lockstep.yaml"
    profile="$STATE/demo_lockstep.yaml"
    echo "mc: the demo in lockstep: the simulation steps with the controller, not with the wall clock" ;;
  "") ;;
  *) echo "mc: error: demo: unknown option $1 (--lockstep)" >&2; exit 2 ;;
esac

before=$(ls "$LOGS"/*.lcmlog 2>/dev/null || true)
"$MC" up "$profile" --record
trap '"$MC" down >/dev/null 2>&1 || true' EXIT
sleep 2
# the simulation ran before the controller was up: start the robot again from the scene, balanced
"$BUILD/services/tools/mc_tool" reset
sleep 1
"$BUILD/services/tools/mc_tool" plan --timeout 120 | tee "$OUT/plan.txt" || { echo "mc: the plan request failed" >&2; exit 1; }
# follow the execution until the controller is done, holds, or went back to plain balancing
sleep 3
if [ "$profile" = demo ]; then
  sim=$("$BUILD/services/tools/mc_tool" status --timeout 6 | grep '^bullet_sim' || true)
  case "$sim" in
    *"slower than real time"*)
      echo "mc: this machine runs the simulation slower than real time, which the controller's timing checks do not" \
        "forgive: the climb may hold or fall. scripts/mc demo --lockstep runs it in lockstep instead." >&2 ;;
  esac
fi
deadline=$(( $(date +%s) + ${MC_DEMO_TIMEOUT:-900} ))
while :; do
  line=$("$BUILD/services/tools/mc_tool" status --timeout 1.5 | grep '^whole_body_ctrl' || true)
  case "$line" in
    *done*) echo "mc: the climb is done"; break ;;
    *held*|*balancing\ on*) echo "mc: the controller is not following the plan: $line" >&2; break ;;
  esac
  [ "$(date +%s)" -lt "$deadline" ] || { echo "mc: the climb did not finish in time" >&2; break; }
  echo "mc: climbing... ${line:-(no status)}" | cut -c 1-150
  sleep 15
done
sleep "${MC_DEMO_SECONDS:-2}"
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
"$BUILD/services/tools/mc_report" "$log" "$OUT" | tee -a "$OUT/summary.txt"
echo
echo "demo report: $OUT/index.html (plots and CSV files in $OUT)"
echo "replay it:   scripts/mc replay $log --only whole_body_ctrl   (with the live service running)"
