# lcm-logger records a run; lcm-logplayer replays it byte for byte; `mc replay --only SERVICE`
# leaves out exactly the channels SERVICE publishes.
source "$(dirname "$0")/lib.sh"
MC_TOOL=${MC_TOOL:?}
URL_A="udpm://239.255.76.67:7733?ttl=0"
URL_B="udpm://239.255.76.67:7734?ttl=0"
URL_C="udpm://239.255.76.67:7735?ttl=0"

# record LOG URL: starts lcm-logger and waits until it listens (its UDP port is bound: LCM
# subscribes right after; a fixed sleep was not enough on a loaded machine)
record() {
  local port=${2##*:}
  port=${port%%\?*}
  lcm-logger --quiet --lcm-url="$2" "$1" &
  PIDS+=($!)
  for _ in $(seq 100); do
    ss -uln | grep -q ":$port " && break
    sleep 0.05
  done
  sleep 0.3
}
stop_recording() { kill -INT "${PIDS[-1]}"; wait "${PIDS[-1]}" || true; }

# 1. a run: every pipeline channel once, plus every type on test channels
record "$TMP/a.lcmlog" "$URL_A"
"$LCM_PEER" send-pipeline "$URL_A" 7
"$LCM_PEER" send-types "$URL_A" 7
sleep 0.5
stop_recording
"$MC_TOOL" logdump "$TMP/a.lcmlog" >"$TMP/a.txt"
# every pipeline channel once; every message type (lcm files starting with utime) 4 times
n_channels=$(grep -c -E '^[A-Z_]+:' "$MC_ROOT/config/channels.yaml")
n_types=$(grep -l -E '^\s*int64_t utime;' "$MC_ROOT"/lcmtypes/*.lcm | wc -l)
[ "$(grep -c -v '^TEST_' "$TMP/a.txt")" = "$n_channels" ] || fail "the log lacks pipeline channels: $(cat "$TMP/a.txt")"
[ "$(grep -c '^TEST_' "$TMP/a.txt")" = $((4 * n_types)) ] || fail "the log lacks test messages: $(cat "$TMP/a.txt")"

# Replays run at the recorded pace: at 20x the 1 ms spacing became a burst, and a logger delayed
# by a loaded machine can overflow LCM's default 30-message subscription queue (CI lost 7 in a row).

# 2. lcm-logplayer replays it byte for byte (channel, size and payload hash of every event, in order)
record "$TMP/b.lcmlog" "$URL_B"
lcm-logplayer --lcm-url="$URL_B" -s 1 "$TMP/a.lcmlog"
sleep 0.5
stop_recording
"$MC_TOOL" logdump "$TMP/b.lcmlog" >"$TMP/b.txt"
diff "$TMP/a.txt" "$TMP/b.txt" || fail "the replay differs from the recording"
pass "lcm-logplayer replayed $(wc -l <"$TMP/a.txt") events byte for byte"

# 3. mc replay --only bullet_sim leaves out EST_ROBOT_STATE, SCENE and MC_STATUS
record "$TMP/c.lcmlog" "$URL_C"
LCM_DEFAULT_URL="$URL_C" "$MC_ROOT/scripts/mc" replay "$TMP/a.lcmlog" --only bullet_sim --speed 1
sleep 0.5
stop_recording
"$MC_TOOL" logdump "$TMP/c.lcmlog" >"$TMP/c.txt"
grep -v -E '^(EST_ROBOT_STATE|SCENE|MC_STATUS) ' "$TMP/a.txt" >"$TMP/expected.txt"
diff "$TMP/expected.txt" "$TMP/c.txt" || fail "mc replay --only bullet_sim played the wrong channels"
grep -q '^EST_ROBOT_STATE ' "$TMP/a.txt" || fail "the recording lacks EST_ROBOT_STATE"
grep -q '^ROBOT_MODEL ' "$TMP/c.txt" || fail "the filtered replay lacks ROBOT_MODEL"
pass "mc replay --only bullet_sim left out exactly its channels"

# 4. an unknown service is an error, not a silent full replay
if "$MC_ROOT/scripts/mc" replay "$TMP/a.lcmlog" --only nosuch 2>"$TMP/err.txt"; then fail "unknown service accepted"; fi
grep -q "unknown service 'nosuch'" "$TMP/err.txt" || fail "unclear error: $(cat "$TMP/err.txt")"
pass "unknown service rejected"
