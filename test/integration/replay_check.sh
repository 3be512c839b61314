# mc replay LOG --only SERVICE --check: a lockstep run of the paper's stairs climb is recorded
# with mc up --record (the robot reset, the scene's plan asked for and followed for a while);
# whole_body_ctrl and contact_planner, started again as recorded and fed the log's inputs on the
# log's clock, publish exactly what they published (byte for byte, planning times aside), twice;
# a controller blending into the plan faster diverges and the check says where.
source "$(dirname "$0")/lib.sh"
export MC_STATE_DIR="$TMP/state" MC_LOG_DIR="$TMP/logs"
export LCM_DEFAULT_URL="udpm://239.255.76.67:7841?ttl=0" MC_REPLAY_PORT=7842
MC="$MC_ROOT/scripts/mc"
down() { "$MC" down >/dev/null 2>&1 || true; }
trap 'down; cleanup' EXIT

sed "s|^mode: .*|mode: lockstep|; s|\.\./|$MC_ROOT/config/|g" "$MC_ROOT/config/services/bullet_sim.yaml" >"$TMP/sim.yaml"
# The plan starts 1 s of state time after the planner's latest state: in lockstep the simulation
# runs on while the plan travels, and a plan that arrives after its start time starts on arrival,
# a tick a replay cannot reproduce (whole_body_ctrl says so in its log); with a second's lead it
# waits for its start time, the same tick live and replayed.
{ sed "s|\.\./|$MC_ROOT/config/|g" "$MC_ROOT/config/services/contact_planner.yaml"; echo "start_lead: 1.0"; } >"$TMP/planner.yaml"
cat >"$TMP/climb.yaml" <<EOF
description: the paper's stairs in lockstep, for the replay check
services:
  - name: model_publisher
    args: [--config, config/services/model_publisher.yaml]
  - name: whole_body_ctrl
    args: [--config, config/services/whole_body_ctrl.yaml]
  - name: contact_planner
    args: [--config, $TMP/planner.yaml]
  - name: bullet_sim
    args: [--config, $TMP/sim.yaml]
EOF
# record_and_check: a recorded run, then the checks; returns 1 when lcm-logger lost an input of
# the run before 5000 controller messages (it loses about one state in 60 000 on a loaded 2-core
# machine), which proves too little: the run is then recorded once more
record_and_check() {
  rm -rf "$MC_LOG_DIR"
  "$MC" up "$TMP/climb.yaml" --record >"$TMP/up.txt" || fail "mc up: $(cat "$TMP/up.txt")"
  sleep 2
  "$MC_TOOL" reset --lcm-url "$LCM_DEFAULT_URL" >/dev/null
  sleep 1
  "$MC_TOOL" plan --timeout 120 --lcm-url "$LCM_DEFAULT_URL" >"$TMP/plan.txt" || fail "no plan: $(cat "$TMP/plan.txt")"
  sleep "${MC_REPLAY_FOLLOW:-15}"  # the plan followed for a while: grasps, a lift, contact switches
  "$MC" down >/dev/null
  log=$(ls "$MC_LOG_DIR"/*.lcmlog)
  [ -f "$log.services.yaml" ] || fail "mc up --record wrote no $log.services.yaml"
  grep -q "whole_body_ctrl" "$log.services.yaml" || fail "the manifest lacks whole_body_ctrl: $(cat "$log.services.yaml")"
  for service in whole_body_ctrl whole_body_ctrl contact_planner; do
    rc=0
    "$MC" replay "$log" --only "$service" --check >"$TMP/check.txt" 2>&1 || rc=$?
    if [ "$rc" = 2 ]; then
      # lcm-logger lost an input of the run (it does on a loaded machine): identical up to it, and
      # a climb's worth of commands before it, or the check proves too little
      n=$(sed -n 's/^inconclusive: .*: \([0-9]*\) messages identical up to there/\1/p' "$TMP/check.txt")
      if [ "${n:-0}" -le 5000 ]; then
        echo "the recording lost an input after only ${n:-0} messages: $(grep '^inconclusive' "$TMP/check.txt" | cut -c 1-200)"
        return 1
      fi
      pass "$service replayed identically up to an input the recording lost: $(grep '^inconclusive' "$TMP/check.txt" | cut -c 1-200)"
      continue
    fi
    [ "$rc" = 0 ] || fail "$service: $(cat "$TMP/check.txt")"
    grep -q "^identical: [0-9]* messages" "$TMP/check.txt" || fail "$service: $(cat "$TMP/check.txt")"
    n=$(sed -n 's/^identical: \([0-9]*\) messages.*/\1/p' "$TMP/check.txt")
    case $service in
      whole_body_ctrl) [ "$n" -gt 5000 ] || fail "only $n controller messages checked: $(cat "$TMP/check.txt")" ;;
      contact_planner) grep -q "WHOLE_BODY_PLAN [1-9]" "$TMP/check.txt" || fail "the plan was not checked: $(cat "$TMP/check.txt")" ;;
    esac
    # what lcm-logger dropped in the recording (a loaded machine) is counted, not compared: at most 1 %
    lost=$(sed -n 's/.*; \([0-9]*\) replayed messages are not in the recording.*/\1/p' "$TMP/check.txt")
    orphans=$(sed -n 's/.*; \([0-9]*\) recorded messages answer inputs the recording lacks.*/\1/p' "$TMP/check.txt")
    [ $((${lost:-0} + ${orphans:-0})) -le $((n / 100)) ] ||
      fail "$service: the recording lost too much to compare: $(cat "$TMP/check.txt")"
    pass "$service replayed: $(grep '^identical' "$TMP/check.txt")"
  done
}
record_and_check || record_and_check || fail "lcm-logger lost an early input in two recordings"

# another blend into the plan: the first command that differs is named, with both values
cp "$MC_ROOT/config/services/whole_body_ctrl.yaml" "$TMP/other.yaml"
echo "plan_blend_time: 1.5" >>"$TMP/other.yaml"
rc=0
"$MC" replay "$log" --only whole_body_ctrl --check --config "$TMP/other.yaml" >"$TMP/other.txt" 2>&1 || rc=$?
# (exit 2, inconclusive, when the divergence comes after an input the recording lost)
[ "$rc" = 1 ] || [ "$rc" = 2 ] ||
  fail "a controller with another blend time did not diverge (exit $rc): $(cat "$TMP/other.txt")"
grep -q -E "^(diverged|inconclusive): ROBOT_COMMAND message [0-9]* \(utime [0-9]*\), field .*: recorded .*, replayed" \
  "$TMP/other.txt" || fail "unclear divergence: $(cat "$TMP/other.txt")"
pass "another blend time diverges: $(grep -E '^(diverged|inconclusive)' "$TMP/other.txt" | cut -c 1-160)"
