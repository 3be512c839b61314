# mc up starts a profile under supervisord, mc status reports it, a killed service is
# restarted, mc down leaves nothing running.
source "$(dirname "$0")/lib.sh"
export MC_STATE_DIR="$TMP/state" MC_LOG_DIR="$TMP/logs"
export LCM_DEFAULT_URL="udpm://239.255.76.67:7736?ttl=0"
MC="$MC_ROOT/scripts/mc"
down() { "$MC" down >/dev/null 2>&1 || true; }
trap 'down; cleanup' EXIT

"$MC" up test --record >"$TMP/up.txt"
grep -q "model_publisher *RUNNING" "$TMP/up.txt" || fail "model_publisher not running: $(cat "$TMP/up.txt")"
grep -q "channel_monitor *RUNNING" "$TMP/up.txt" || fail "channel_monitor not running: $(cat "$TMP/up.txt")"
grep -q "lcm_logger *RUNNING" "$TMP/up.txt" || fail "lcm_logger not running: $(cat "$TMP/up.txt")"
if "$MC" up test 2>/dev/null; then fail "a second mc up must be refused"; fi
"$MC" up nosuchprofile 2>"$TMP/err.txt" && fail "an unknown profile was accepted"
grep -q "no profile 'nosuchprofile'; profiles: .*test" "$TMP/err.txt" || fail "unclear profile error: $(cat "$TMP/err.txt")"

"$MC" restart nosuch 2>"$TMP/err.txt" && fail "restarting an unknown service was accepted"
# said once, naming the services there are
[ "$(grep -c . "$TMP/err.txt")" = 1 ] && grep -q "no service 'nosuch'; services: .*model_publisher" "$TMP/err.txt" ||
  fail "unclear restart error: $(cat "$TMP/err.txt")"

MC_STATUS_WAIT=2.5 "$MC" status >"$TMP/status.txt"
grep -q -E "^model_publisher +ok" "$TMP/status.txt" || fail "no model_publisher heartbeat: $(cat "$TMP/status.txt")"
grep -q -E "^lcm_logger +ok .*recording .*lcmlog" "$TMP/status.txt" || fail "no recording heartbeat: $(cat "$TMP/status.txt")"
grep -q -E "^channel_monitor +ok" "$TMP/status.txt" || fail "no channel_monitor heartbeat: $(cat "$TMP/status.txt")"
pass "mc up and mc status"

pid_of() { supervisorctl -c "$MC_STATE_DIR/supervisord.conf" pid "$1"; }
old=$(pid_of model_publisher)
kill -9 "$old"
for i in $(seq 1 60); do
  new=$(pid_of model_publisher)
  [ "$new" != "$old" ] && [ "$new" != 0 ] && supervisorctl -c "$MC_STATE_DIR/supervisord.conf" status model_publisher | grep -q RUNNING && break
  sleep 0.1
done
[ "$new" != "$old" ] && [ "$new" != 0 ] || fail "model_publisher was not restarted"
pass "killed model_publisher ($old) was restarted ($new)"

"$MC" logs model_publisher | grep -q "publishing toro" || fail "mc logs shows no model_publisher output"
"$MC" restart channel_monitor | grep -q "started" || fail "mc restart failed"

pids="$(pid_of model_publisher) $(pid_of channel_monitor) $(pid_of lcm_logger) $(supervisorctl -c "$MC_STATE_DIR/supervisord.conf" pid)"
"$MC" down
for p in $pids; do
  ! kill -0 "$p" 2>/dev/null || fail "process $p is still running after mc down"
done
ls "$MC_LOG_DIR"/*.lcmlog >/dev/null || fail "mc up --record wrote no LCM log"
"$MC_TOOL" logdump "$MC_LOG_DIR"/*.lcmlog >"$TMP/dump.txt"  # whole: grep -q would cut the pipe
grep -q "^ROBOT_MODEL [0-9]* [0-9a-f]* utime=[0-9]* robot_name=\"toro\"" "$TMP/dump.txt" || fail "the recording has no ROBOT_MODEL: $(head -3 "$TMP/dump.txt")"
pass "mc down left nothing running; the recording holds ROBOT_MODEL"

# a service that cannot start: mc up says which and exits non-zero
cat >"$TMP/broken.yaml" <<EOF
description: one service that starts, one whose config does not exist
services:
  - name: model_publisher
    args: [--config, config/services/model_publisher.yaml]
  - name: channel_monitor
    args: [--config, /nonexistent/channel_monitor.yaml]
EOF
if "$MC" up "$TMP/broken.yaml" >"$TMP/up2.txt" 2>&1; then fail "mc up exited 0 with a service that cannot start"; fi
grep -q "these services did not start: channel_monitor" "$TMP/up2.txt" || fail "unclear: $(cat "$TMP/up2.txt")"
"$MC" down >/dev/null
pass "mc up names the service that did not start and exits non-zero"

# record_decimate: the profile's channel kept one message in N by the recorder, in one log
cat >"$TMP/decimated.yaml" <<EOF
description: model_publisher recorded with one ROBOT_MODEL in 2
record_decimate: {ROBOT_MODEL: 2}
services:
  - name: model_publisher
    args: [--config, config/services/model_publisher.yaml]
EOF
rm -f "$MC_LOG_DIR"/*.lcmlog
"$MC" up "$TMP/decimated.yaml" --record >"$TMP/up3.txt" 2>&1 || fail "mc up with record_decimate: $(cat "$TMP/up3.txt")"
sleep 3
"$MC_TOOL" status --timeout 1.5 >"$TMP/status3.txt"
grep -q -E "^lcm_logger +ok .*recording .*lcmlog: [0-9.]* MB and [0-9]+ of [0-9]+ decimated messages" "$TMP/status3.txt" ||
  fail "the recording does not decimate: $(cat "$TMP/status3.txt")"
"$MC" down >/dev/null
"$MC_TOOL" logdump "$MC_LOG_DIR"/*.lcmlog >"$TMP/dump3.txt"
grep -q "^ROBOT_MODEL " "$TMP/dump3.txt" || fail "the decimated recording has no ROBOT_MODEL: $(head -3 "$TMP/dump3.txt")"
grep -q "^MC_STATUS " "$TMP/dump3.txt" || fail "the decimated recording lost the other channels"
pass "record_decimate: $(grep -o 'recording .*decimated messages' "$TMP/status3.txt")"
sed -i 's/{ROBOT_MODEL: 2}/{NO_SUCH_CHANNEL: 2}/' "$TMP/decimated.yaml"
if "$MC" up "$TMP/decimated.yaml" --record >"$TMP/up4.txt" 2>&1; then fail "mc up took an unknown channel to decimate"; fi
grep -q "record_decimate must map channels of config/channels.yaml" "$TMP/up4.txt" || fail "unclear: $(cat "$TMP/up4.txt")"
"$MC" down >/dev/null 2>&1 || true
pass "an unknown channel to decimate is named: $(grep -o 'record_decimate must.*' "$TMP/up4.txt" | cut -c 1-120)"
