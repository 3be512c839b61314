# mc replay --check of each computing service over a recorded lockstep run of Fig. 1: the run of
# udp.EndToEndUdp (eight processes over UDP, the short course of a 0.05 m step; every channel
# recorded by lcm-logger, depth images included), kept with MC_KEEP_LOGS. The test itself checks
# step_planner, contact_planner, mission and surface_mapper unpaced (fed as fast as each answers);
# this script adds whole_body_ctrl unpaced, and every service paced at the log's clock (speed 1)
# and at half of it: the figures a wall-clock dependence would change. Prints
#   BENCH replay_check_<service>_identical[_speed_1|_speed_0_5] %   messages identical (up to the
#                                                                     first divergence) of those recorded
#   BENCH replay_check_whole_body_ctrl_speed log_s_per_s              unpaced: log seconds per wall second
# and, on stderr, the reason of every figure under 100 %. About 8 minutes.
set -uo pipefail
: "${MC_ROOT:?}" "${MC_BUILD_DIR:?}"
export MC_BUILD_DIR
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
# the test's own unpaced checks: "SERVICE: summary: K of N recorded messages identical"
awk '/^(step_planner|contact_planner|mission|surface_mapper): summary: / {
       service = $1; sub(":", "", service)
       printf "BENCH replay_check_%s_identical %.3f %%\n", service, ($5 > 0 ? 100 * $3 / $5 : 0)}' "$TMP/run.txt"
grep -E '^(step_planner|contact_planner|mission|surface_mapper): (diverged|inconclusive)' "$TMP/run.txt" |
  cut -c 1-400 >&2
check() {  # SERVICE SPEED PORT: the figure on stdout, the reason of one under 100 % on stderr
  local service=$1 speed=$2 port=$3 args=() suffix="" rc line out="$TMP/check_${1}_${2}.txt"
  [ "$speed" = fast ] || args=(--speed "$speed") suffix="_speed_${speed/./_}"
  MC_REPLAY_PORT=$port "$MC" replay "$log" --only "$service" --check \
    --config "/tmp/mc_e2e_${config[$service]}_$pid.yaml" --timeout 600 "${args[@]}" >"$out" 2>&1
  rc=$?
  line=$(grep '^summary: ' "$out")
  if [ -z "$line" ]; then
    echo "replay bench: $service at speed $speed: no comparison: $(tail -3 "$out")" >&2
    echo "BENCH replay_check_${service}_identical$suffix 0 %"
    return
  fi
  [ "$rc" = 0 ] || echo "replay bench: $service at speed $speed: $(grep -E '^(diverged|inconclusive)' "$out" | cut -c 1-400)" >&2
  echo "$line" | awk -v n="replay_check_${service}_identical$suffix" \
    '{k = $2; t = $4; printf "BENCH %s %.3f %%\n", n, (t > 0 ? 100 * k / t : 0)}'
  if [ "$service:$speed" = whole_body_ctrl:fast ]; then
    sed -n 's/.*(\([0-9.]*\) log seconds per wall second).*/BENCH replay_check_whole_body_ctrl_speed \1 log_s_per_s/p' \
      "$out"
  fi
}
# The controller unpaced, alone on the machine: its speed figure.
check whole_body_ctrl fast 7853
# Every service paced at the log's clock and at half of it, all at once (each on its own port;
# the feed awaits every answer, so a slower machine changes the wall time, not the figures).
port=7854
for service in step_planner contact_planner mission surface_mapper whole_body_ctrl; do
  for speed in 1 0.5; do
    check "$service" "$speed" "$port" >"$TMP/figure_${service}_${speed}.txt" &
    port=$((port + 1))
  done
done
wait
cat "$TMP"/figure_*.txt
