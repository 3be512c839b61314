#!/usr/bin/env bash
# scripts/mc echo: decoded messages as JSON lines from a recorded log and live, with --fields,
# --rate and --count; clear errors for a field or channel that does not exist.
source "$(dirname "$0")/lib.sh"
URL="udpm://239.255.76.67:7812?ttl=0"
export LCM_DEFAULT_URL=$URL
MC="$MC_ROOT/scripts/mc"
cat >"$TMP/model.yaml" <<YAML
urdf: $MC_ROOT/config/robots/toro/toro.urdf
rate: 4.0
YAML

# A log of ROBOT_MODEL and MC_STATUS for 2.5 s.
"$MC_BUILD_DIR/services/tools/mc_recorder" --lcm-url "$URL" --name rec --channels 'ROBOT_MODEL|MC_STATUS' \
  "$TMP/run.lcmlog" >"$TMP/rec.out" 2>&1 &
rec=$!
PIDS+=($rec)
wait_for_line "$TMP/rec.out" "running on"
"$MODEL_PUBLISHER" --lcm-url "$URL" --config "$TMP/model.yaml" >"$TMP/model.out" 2>&1 &
model=$!
PIDS+=($model)
sleep 2.5
kill -INT $rec
wait $rec || true

"$MC" echo ROBOT_MODEL "$TMP/run.lcmlog" --fields robot_name,content_hash,utime --count 1 >"$TMP/one.json"
python3 - "$TMP/one.json" <<'PY' || fail "ROBOT_MODEL from the log: $(cat "$TMP/one.json")"
import json, re, sys
lines = open(sys.argv[1]).read().splitlines()
assert len(lines) == 1, lines
m = json.loads(lines[0])
assert m["channel"] == "ROBOT_MODEL" and m["time"] > 0, m
assert m["msg"]["robot_name"] == "toro", m
assert re.fullmatch(r"[0-9a-f]{16}", m["msg"]["content_hash"]), m
assert m["msg"]["utime"] > 0, m
PY
# Whole messages: every ROBOT_MODEL of 2.5 s at 4 Hz, with every field.
"$MC" echo 'ROBOT_MODEL|MC_STATUS' "$TMP/run.lcmlog" >"$TMP/all.json"
models=$(grep -c '"channel": "ROBOT_MODEL"' "$TMP/all.json")
[ "$models" -ge 8 ] || fail "$models ROBOT_MODEL lines for 2.5 s at 4 Hz"
python3 -c "
import json, sys
for line in open('$TMP/all.json'):
    m = json.loads(line)
    if m['channel'] == 'ROBOT_MODEL':
        assert 'urdf' in m['msg'] and '<robot' in m['msg']['urdf'], m['msg'].keys()
" || fail "a ROBOT_MODEL line without its URDF"
# --rate 1: one a second of message time.
rated=$("$MC" echo ROBOT_MODEL "$TMP/run.lcmlog" --rate 1 | wc -l)
[ "$rated" -ge 2 ] && [ "$rated" -le 3 ] || fail "--rate 1 over 2.5 s printed $rated lines"
pass "from a log: $models ROBOT_MODEL lines, $rated at --rate 1, fields picked"

# Live, while model_publisher runs.
timeout 10 "$MC" echo ROBOT_MODEL --fields robot_name --count 2 >"$TMP/live.json" || fail "no live ROBOT_MODEL"
[ "$(grep -c '"robot_name": "toro"' "$TMP/live.json")" = 2 ] || fail "live: $(cat "$TMP/live.json")"
pass "live: $(head -1 "$TMP/live.json")"

# Live images of 614 kB: ten LCM fragments each, put together.
timeout 10 "$MC" echo CAMERA_DEPTH --fields width,height --count 3 >"$TMP/depth.json" &
echo_pid=$!
sleep 1
"$LCM_PEER" send-depth "$URL" 10 30 >/dev/null
wait $echo_pid || fail "no live CAMERA_DEPTH: $(cat "$TMP/depth.json")"
[ "$(grep -c '"width": 640, "height": 480' "$TMP/depth.json")" = 3 ] || fail "live images: $(cat "$TMP/depth.json")"
pass "live images from their fragments"

# Errors name what is wrong.
out=$("$MC" echo ROBOT_MODEL "$TMP/run.lcmlog" --fields nosuch 2>&1) && fail "a missing field is not an error"
echo "$out" | grep -q "ROBOT_MODEL has no field 'nosuch'; it has: utime, robot_name" || fail "$out"
out=$("$MC" echo NOSUCH_CHANNEL "$TMP/run.lcmlog" 2>&1) && fail "an unknown channel is not an error"
echo "$out" | grep -q "no channel matches 'NOSUCH_CHANNEL'; channels: ROBOT_MODEL" || fail "$out"
out=$("$MC" echo ROBOT_MODEL "$TMP/nosuch.lcmlog" 2>&1) && fail "a missing log is not an error"
echo "$out" | grep -q "no log file" || fail "$out"
pass "errors: a missing field, an unknown channel, a missing log"
