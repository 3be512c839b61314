# mc replay --check of each computing service over a recorded lockstep run of Fig. 1: the run of
# udp.EndToEndUdp (eight processes over UDP, the short course of a 0.05 m step; every channel
# recorded by lcm-logger, depth images included), kept with MC_KEEP_LOGS. Each service is started
# again with the run's config and fed the log's inputs unpaced (as fast as it answers) and at the
# log's pace (speed 1); whole_body_ctrl at half of it too. Prints
#   BENCH replay_check_<service>_identical[_speed_1|_speed_0_5] %   messages identical (up to the
#                                                                     first divergence) of those recorded
#   BENCH replay_check_whole_body_ctrl_speed log_s_per_s              unpaced: log seconds per wall second
# and, on stderr, the reason of every figure under 100 %.
set -uo pipefail
: "${MC_ROOT:?}" "${MC_BUILD_DIR:?}"
export MC_BUILD_DIR MC_REPLAY_PORT=7853
MC="$MC_ROOT/scripts/mc"
TMP=$(mktemp -d)
before=$(ls /tmp/mc_e2e_*.lcmlog 2>/dev/null || true)
MC_KEEP_LOGS=1 "$MC_BUILD_DIR/test/test_e2e_udp" >"$TMP/run.txt" 2>&1 ||
  echo "replay bench: the recorded run failed: $(grep -m1 -A3 'Failure' "$TMP/run.txt")" >&2
log=$(comm -13 <(echo "$before" | sort) <(ls /tmp/mc_e2e_*.lcmlog 2>/dev/null | sort) | head -1)
[ -n "$log" ] || { echo "replay bench: the run left no log" >&2; exit 1; }
pid=${log#/tmp/mc_e2e_}
pid=${pid%.lcmlog}
trap 'rm -rf "$TMP" "$log" /tmp/mc_e2e_*_"$pid".*' EXIT
declare -A config=([surface_mapper]=mapper [step_planner]=steps [contact_planner]=contacts [mission]=mission
  [whole_body_ctrl]=ctrl)
for service in surface_mapper step_planner contact_planner mission whole_body_ctrl; do
  speeds="fast 1"
  [ "$service" = whole_body_ctrl ] && speeds="fast 1 0.5"
  for speed in $speeds; do
    args=() suffix=""
    [ "$speed" = fast ] || args=(--speed "$speed") suffix="_speed_${speed/./_}"
    "$MC" replay "$log" --only "$service" --check --config "/tmp/mc_e2e_${config[$service]}_$pid.yaml" \
      --timeout 300 "${args[@]}" >"$TMP/check.txt" 2>&1
    rc=$?
    line=$(grep '^summary: ' "$TMP/check.txt")
    if [ -z "$line" ]; then
      echo "replay bench: $service at speed $speed: no comparison: $(tail -3 "$TMP/check.txt")" >&2
      echo "BENCH replay_check_${service}_identical$suffix 0 %"
      continue
    fi
    [ "$rc" = 0 ] || echo "replay bench: $service at speed $speed: $(grep -E '^(diverged|inconclusive)' "$TMP/check.txt" | cut -c 1-400)" >&2
    echo "$line" | awk -v n="replay_check_${service}_identical$suffix" \
      '{k = $2; t = $4; printf "BENCH %s %.3f %%\n", n, (t > 0 ? 100 * k / t : 0)}'
    if [ "$service:$speed" = whole_body_ctrl:fast ]; then
      sed -n 's/.*(\([0-9.]*\) log seconds per wall second).*/BENCH replay_check_whole_body_ctrl_speed \1 log_s_per_s/p' \
        "$TMP/check.txt"
    fi
  done
done
