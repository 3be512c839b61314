#!/usr/bin/env bash
# The main job: the paper's experiment (Sec. VII) in simulation. Start the demo profile under the
# process manager with recording on (bullet_sim on the paper's stairs in real time, the robot
# balancing under whole_body_ctrl), ask contact_planner for the climb with the handrail from the
# scene's task file, let the controller execute it (minutes of motion: the plan is quasi-static),
# stop, and write the report (planned versus executed CoM, contact forces, torques against their
# limits) under out/demo.
#   --e2e       Fig. 1 end to end instead (config/launch/e2e.yaml): the building stairs 1 m ahead,
#               camera_sim, surface_mapper, step_planner and contact_planner on the perceived
#               surfaces (the handrail from the scene as a known affordance), whole_body_ctrl and
#               the mission, given the goal stance of the scene's task file (on the landing) that
#               the robot has not seen yet. Not yet reliable (issue 16).
#   --scene NAME  with --e2e: config/scenes/NAME.yaml instead, the goal stance and the hand holds
#               from config/tasks/NAME.yaml (stairs_paper_approach: the paper's stairs 1 m ahead)
#   --lockstep  the simulator steps once per controller command, as fast as the machine allows
#               (for a machine too slow for real time; bullet_sim says so on MC_STATUS)
# With --lockstep, MC_DEMO_SIM_CONFIG and MC_DEMO_CAMERA_CONFIG may name other bullet_sim and
# camera_sim configs (absolute paths; the e2e benchmark's seeded variations), MC_DEMO_OUT another
# report directory.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
MC="$ROOT/scripts/mc"
BUILD=${MC_BUILD_DIR:-$ROOT/build}
LOGS=${MC_LOG_DIR:-$ROOT/logs}
OUT=${MC_DEMO_OUT:-$ROOT/out/demo}
mkdir -p "$OUT" "$LOGS"

scripted=1 lockstep=0 scene=""
while [ $# -gt 0 ]; do
  case "$1" in
    --lockstep) lockstep=1 ;;
    --e2e) scripted=0 ;;
    --scene)
      [ $# -ge 2 ] || { echo "mc: error: demo: --scene needs a name (config/scenes/NAME.yaml)" >&2; exit 2; }
      scene=$2
      shift ;;
    *) echo "mc: error: demo: unknown option $1 (--lockstep, --e2e, --scene NAME)" >&2; exit 2 ;;
  esac
  shift
done
if [ "$scripted" = 1 ]; then profile=demo sim_config=bullet_sim.yaml; else profile=e2e sim_config=bullet_sim_approach.yaml; fi
STATE=${MC_STATE_DIR:-$ROOT/.mc}
mkdir -p "$STATE"
sim_default=$ROOT/config/services/$sim_config
if [ -n "$scene" ]; then
  # another scene for the end-to-end demo: its task file gives the goal stance and the hand holds
  [ "$scripted" = 0 ] || { echo "mc: error: demo: --scene goes with --e2e" >&2; exit 2; }
  [ -f "$ROOT/config/scenes/$scene.yaml" ] || { echo "mc: error: demo: no scene config/scenes/$scene.yaml" >&2; exit 2; }
  [ -f "$ROOT/config/tasks/$scene.yaml" ] ||
    { echo "mc: error: demo: no task file config/tasks/$scene.yaml (the goal stance and the hand holds)" >&2; exit 2; }
  sim_default=$STATE/bullet_sim_$scene.yaml
  sed "s|^scene: .*|scene: $ROOT/config/scenes/$scene.yaml|; s|\.\./|$ROOT/config/|g" "$ROOT/config/services/$sim_config" \
    >"$sim_default"
  if [ "$lockstep" = 0 ]; then
    sed "s|config/services/$sim_config|$sim_default|" "$ROOT/config/launch/$profile.yaml" >"$STATE/${profile}_$scene.yaml"
    profile="$STATE/${profile}_$scene.yaml"
  fi
else
  scene=$(sed -n 's|^scene: \.\./scenes/\(.*\)\.yaml.*|\1|p' "$sim_default")
fi
if [ "$lockstep" = 1 ]; then
  sim_source=${MC_DEMO_SIM_CONFIG:-$sim_default}
  sed "s|^mode: .*|mode: lockstep|; s|\.\./|$ROOT/config/|g" "$sim_source" >"$STATE/${profile}_sim_lockstep.yaml"
  sed "s|config/services/$sim_config|$STATE/${profile}_sim_lockstep.yaml|" "$ROOT/config/launch/$profile.yaml" >"$STATE/${profile}_lockstep.yaml"
  [ -z "${MC_DEMO_CAMERA_CONFIG:-}" ] || sed -i "s|config/services/camera_sim.yaml|$MC_DEMO_CAMERA_CONFIG|" "$STATE/${profile}_lockstep.yaml"
  profile="$STATE/${profile}_lockstep.yaml"
  echo "mc: the demo in lockstep: the simulation steps with the controller, not with the wall clock"
fi
before=$(ls "$LOGS"/*.lcmlog 2>/dev/null || true)
"$MC" up "$profile" --record
trap '"$MC" down >/dev/null 2>&1 || true' EXIT
echo "mc: watch it in a browser: http://127.0.0.1:8765/ (the viewer; scripts/mc view LOG plays the recording afterwards)"
sleep 2
# the simulation ran before the controller was up: start the robot again from the scene, balanced
"$BUILD/services/tools/mc_tool" reset
sleep 1
if [ "$scripted" = 0 ]; then
  # the goal stance of the scene's task file
  goal=$(python3 -c "import yaml,sys; g=yaml.safe_load(open(sys.argv[1]))['goal']; p=g['position']; print(f\"{p[0]},{p[1]},{p[2]},{g.get('yaw',0)}\")" "$ROOT/config/tasks/$scene.yaml")
  echo "mc: the goal: a stance at $goal (x, y, z, yaw) on $scene; the robot has not seen it yet"
  "$BUILD/services/tools/mc_tool" go --goal "$goal" --timeout "${MC_DEMO_TIMEOUT:-1800}" | tee "$OUT/mission.txt" ||
    echo "mc: the mission did not reach the goal (the reason is above and in $OUT/mission.txt)" >&2
else
"$BUILD/services/tools/mc_tool" plan --timeout 120 | tee "$OUT/plan.txt" || { echo "mc: the plan request failed" >&2; exit 1; }
# follow the execution until the controller is done, holds, or went back to plain balancing
sleep 3
if [ "$lockstep" = 0 ]; then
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
fi
sleep "${MC_DEMO_SECONDS:-2}"
# the viewer's picture of the end of the run, for the report (headless Chromium, as in its tests)
rm -f "$OUT/viewer.png"
if command -v node >/dev/null && [ -x /usr/bin/chromium ]; then
  NODE_PATH="$ROOT/services/viewer/web/node_modules" node "$ROOT/test/viewer/page_info.cjs" http://127.0.0.1:8765/ \
    "i.links > 0 && i.shapes > 0 && i.statesApplied > 5" "$OUT/viewer.png" 60 1 >/dev/null 2>"$OUT/viewer.log" ||
    echo "mc: no viewer screenshot ($OUT/viewer.log)" >&2
fi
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
echo "check it:    scripts/mc replay $log --only whole_body_ctrl --check   (the controller fed the log's inputs: identical?)"
