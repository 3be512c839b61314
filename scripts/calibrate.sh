#!/usr/bin/env bash
# scripts/mc calibrate [--out FILE] [--frames N] [--log LOG]: the head camera's CLAMS depth
# multipliers. Without --log it records a sequence first: the robot on flat ground in a lockstep
# bullet_sim (base held), camera_sim rendering its head camera, mc_calibrate_depth sweeping the
# neck, lcm-logger recording on a private LCM URL. Then mc_calibrate_depth learns the multipliers
# from the log (known surfaces: the SCENE; camera poses: CAMERA_DEPTH) and writes FILE, by
# default next to the robot's config (config/robots/toro/depth_multipliers.txt, not committed:
# it is made from the sensor model's configuration).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${MC_BUILD_DIR:-$ROOT/build}
CONFIG=${MC_CONFIG_DIR:-$ROOT/config}
out="$CONFIG/robots/toro/depth_multipliers.txt" frames=240 log=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=${2:?--out needs a file}; shift 2 ;;
    --frames) frames=${2:?--frames needs a number}; shift 2 ;;
    --log) log=${2:?--log needs a file}; shift 2 ;;
    *) echo "mc: calibrate: unknown option $1" >&2; exit 2 ;;
  esac
done

if [ -z "$log" ]; then
  url=${MC_CALIBRATION_URL:-udpm://239.255.76.67:7899?ttl=0}
  work=$(mktemp -d)
  log="$work/calibration.lcmlog"
  pids=()
  cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"; }
  trap cleanup EXIT
  lcm-logger --lcm-url="$url" --quiet -c 'CAMERA_DEPTH|SCENE|ROBOT_MODEL|EST_ROBOT_STATE' "$log" & pids+=($!)
  for _ in $(seq 100); do [ -f "$log" ] && break; sleep 0.05; done
  "$BUILD/services/model_publisher/model_publisher" --lcm-url "$url" --config "$CONFIG/services/model_publisher.yaml" \
    >"$work/model.log" 2>&1 & pids+=($!)
  "$BUILD/sim/bullet_sim/bullet_sim" --lcm-url "$url" --config "$CONFIG/services/bullet_sim_calibration.yaml" \
    >"$work/sim.log" 2>&1 & pids+=($!)
  "$BUILD/sim/camera_sim/camera_sim" --lcm-url "$url" --config "$CONFIG/services/camera_sim.yaml" \
    >"$work/camera.log" 2>&1 & pids+=($!)
  echo "mc: recording $frames calibration frames on $url"
  if ! "$BUILD/services/tools/mc_calibrate_depth" sweep "$url" "$frames"; then
    tail -n 5 "$work"/*.log >&2
    exit 1
  fi
  sleep 0.5  # the logger writes the last frames
  kill "${pids[0]}" 2>/dev/null || true
  wait "${pids[0]}" 2>/dev/null || true
fi
mkdir -p "$(dirname "$out")"
"$BUILD/services/tools/mc_calibrate_depth" learn "$log" "$out"
