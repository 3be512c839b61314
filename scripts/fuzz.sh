#!/usr/bin/env bash
# The fuzz campaign: the pipeline's services on one multicast group, mc_fuzz publishing seeded
# hostile messages on every channel (and LCM fragments), then the verdict: a service that is
# gone crashed; one that is up but sends no heartbeat hung. Prints BENCH lines and exits
# non-zero on any crash or hang.
#   fuzz.sh BUILD_DIR [--messages N per channel] [--seed S] [--minutes M] [--port P]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:?build directory}
shift
messages=2000 seed=1 minutes=0 port=7795
while [ $# -gt 0 ]; do
  case "$1" in
    --messages) messages=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --minutes) minutes=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    *) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
url="udpm://239.255.76.67:$port?ttl=0"
tmp=$(mktemp -d)
declare -A pid
stop_all() {
  for name in "${!pid[@]}"; do kill "${pid[$name]}" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap 'stop_all; rm -rf "$tmp"' EXIT

# bullet_sim in lockstep: the simulated robot only moves when told to (a STEP, a command)
sed 's/^mode: realtime/mode: lockstep/' "$ROOT/config/services/bullet_sim.yaml" >"$tmp/bullet_sim.yaml"
sed -i "s|\.\./|$ROOT/config/|g" "$tmp/bullet_sim.yaml"
start() {  # NAME BINARY CONFIG
  "$2" --lcm-url "$url" --config "$3" >"$tmp/$1.log" 2>&1 &
  pid[$1]=$!
}
start model_publisher "$BUILD/services/model_publisher/model_publisher" "$ROOT/config/services/model_publisher.yaml"
start bullet_sim "$BUILD/sim/bullet_sim/bullet_sim" "$tmp/bullet_sim.yaml"
start contact_planner "$BUILD/services/contact_planner/contact_planner" "$ROOT/config/services/contact_planner.yaml"
start whole_body_ctrl "$BUILD/services/whole_body_ctrl/whole_body_ctrl" "$ROOT/config/services/whole_body_ctrl.yaml"
start channel_monitor "$BUILD/services/channel_monitor/channel_monitor" "$ROOT/config/services/channel_monitor.yaml"
start camera_sim "$BUILD/sim/camera_sim/camera_sim" "$ROOT/config/services/camera_sim.yaml"
sed "s|^multipliers:.*|multipliers: ''|" "$ROOT/config/services/surface_mapper.yaml" >"$tmp/surface_mapper.yaml"
start surface_mapper "$BUILD/services/surface_mapper/surface_mapper" "$tmp/surface_mapper.yaml"
# step_planner with a capability map of TORO's steps as a box (the real one takes twenty minutes
# to build), keyed as a real map so that requests reach the search
read -r key hash < <("$BUILD/services/tools/mc_capability_map" "$ROOT/config/robots/toro/toro.urdf" \
  "$ROOT/config/robots/toro/capability.yaml" - --key)
awk -v key="$key" -v hash="$hash" 'BEGIN {
  n = 0
  for (i = 0; i <= 18; i++) for (j = 0; j <= 8; j++) for (k = 0; k <= 16; k++) for (h = 0; h <= 4; h++)
    line[n++] = sprintf("%.3f %.3f %.3f %.2f", -0.1 + 0.025 * i, 0.15 + 0.025 * j, -0.2 + 0.025 * k, -0.3 + 0.15 * h)
  print "mc_capability_map 2"; print key, hash, 0, 1
  print "0.025 -0.2 0.45 0.1 0.45 -0.2 0.2 18 2.6179938779914944"; print n, n
  for (m = 0; m < n; m++) print line[m]
}' >"$tmp/capability_map.txt"
printf 'capability_map: %s\ncapability_options: %s\nsurfaces: map\n' "$tmp/capability_map.txt" \
  "$ROOT/config/robots/toro/capability.yaml" >"$tmp/step_planner.yaml"
start step_planner "$BUILD/services/step_planner/step_planner" "$tmp/step_planner.yaml"
# the viewer on a free port: what it converts for the page must survive any message too
printf 'port: 0\n' >"$tmp/viewer.yaml"
start viewer "$BUILD/services/viewer/viewer" "$tmp/viewer.yaml"

heartbeats() { LCM_DEFAULT_URL=$url "$BUILD/services/tools/mc_tool" status --timeout "${1:-2.5}" 2>/dev/null || true; }
for i in $(seq 1 20); do
  up=$(heartbeats 1.5)
  missing=""
  for name in "${!pid[@]}"; do echo "$up" | grep -q -E "^$name " || missing+=" $name"; done
  [ -z "$missing" ] && break
done
[ -z "$missing" ] || { echo "fuzz.sh: no heartbeat from$missing before fuzzing" >&2; exit 1; }

rounds=1
[ "$minutes" != 0 ] && rounds=1000000
deadline=$((SECONDS + ${minutes%.*} * 60))
total=0
for round in $(seq 1 $rounds); do
  out=$("$BUILD/services/tools/mc_fuzz" --lcm-url "$url" --seed $((seed + round - 1)) --messages "$messages")
  echo "$out"
  total=$((total + $(echo "$out" | sed -E 's/.*sent ([0-9]+) messages.*/\1/')))
  [ "$minutes" = 0 ] || [ $SECONDS -lt $deadline ] || break
done

sleep 1.5
after=$(heartbeats 3)
crashes=0 hangs=0
for name in "${!pid[@]}"; do
  if ! kill -0 "${pid[$name]}" 2>/dev/null; then
    crashes=$((crashes + 1))
    wait "${pid[$name]}" && rc=0 || rc=$?
    echo "fuzz.sh: $name died (exit $rc); its last lines:" >&2
    tail -n 5 "$tmp/$name.log" >&2
    unset "pid[$name]"
  elif ! echo "$after" | grep -q -E "^$name "; then
    hangs=$((hangs + 1))
    echo "fuzz.sh: $name is running but sent no heartbeat within 3 s (hung)" >&2
  fi
done
rejected=$(echo "$after" | awk 'NR > 1 && $6 ~ /^[0-9]+$/ {s += $6} END {print s + 0}')
echo "$after"
echo "BENCH fuzz_messages $total 1"
echo "BENCH fuzz_rejected $rejected 1"
echo "BENCH fuzz_crashes $crashes 1"
echo "BENCH fuzz_hangs $hangs 1"
# every service still stops cleanly
for name in "${!pid[@]}"; do
  kill "${pid[$name]}"
  if wait "${pid[$name]}"; then :; else
    echo "fuzz.sh: $name did not stop cleanly (exit $?)" >&2
    crashes=$((crashes + 1))
  fi
  unset "pid[$name]"
done
[ "$crashes" = 0 ] && [ "$hangs" = 0 ]
