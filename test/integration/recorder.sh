#!/usr/bin/env bash
# mc_recorder: lcm-logger under watch. A recording says on MC_STATUS what it holds; a log it
# wrote replays; when the disk fills, lcm-logger's own reason is on MC_STATUS as ERROR within a
# second; a path it cannot write is an ERROR too. (As root: a 1 MB tmpfs is the full disk.)
source "$(dirname "$0")/lib.sh"
[ "$(id -u)" = 0 ] || fail "needs root to mount a small tmpfs"
URL="udpm://239.255.76.67:7809?ttl=0"
RECORDER="$MC_BUILD_DIR/services/tools/mc_recorder"
status() { LCM_DEFAULT_URL=$URL "$MC_BUILD_DIR/services/tools/mc_tool" status --timeout 1.5 2>/dev/null | grep "^$1 " || true; }

# A healthy recording: OK with its size; its file replays the images sent.
"$RECORDER" --lcm-url "$URL" --name rec_ok --channels CAMERA_DEPTH "$TMP/ok-%Y.lcmlog" >"$TMP/ok.out" 2>&1 &
ok=$!
PIDS+=($ok)
wait_for_line "$TMP/ok.out" "running on"
sleep 0.5
"$LCM_PEER" send-depth "$URL" 20 30 >/dev/null
line=$(status rec_ok)
echo "$line" | grep -q " ok .*recording $TMP/ok-$(date +%Y).lcmlog: [0-9.]* MB" || fail "no OK recording status: $line"
kill -INT $ok
wait $ok || fail "mc_recorder exited non-zero on SIGINT: $(cat "$TMP/ok.out")"
events=$(PYTHONPATH="$(dirname "$0")" python3 -c \
  "import lcm_log, sys; print(sum(1 for _ in lcm_log.events(sys.argv[1])))" "$TMP/ok-$(date +%Y).lcmlog")
[ "$events" -ge 18 ] || fail "the log holds $events of the 20 images sent"
pass "recorded $events of 20 images with an OK status"

# Decimated: every 5th depth image kept, every other channel whole, one log in time order.
"$RECORDER" --lcm-url "$URL" --name rec_dec --decimate CAMERA_DEPTH=5 "$TMP/dec.lcmlog" >"$TMP/dec.out" 2>&1 &
dec=$!
PIDS+=($dec)
wait_for_line "$TMP/dec.out" "running on"
sleep 0.5
"$LCM_PEER" send-pipeline "$URL" 1
"$LCM_PEER" send-depth "$URL" 40 30 >/dev/null
"$LCM_PEER" send-pipeline "$URL" 2
line=$(status rec_dec)
echo "$line" | grep -q " ok .*recording $TMP/dec.lcmlog: [0-9.]* MB and [0-9]* of [0-9]* decimated messages" ||
  fail "no decimation in the recording's status: $line"
kill -INT $dec
wait $dec || fail "mc_recorder exited non-zero on SIGINT: $(cat "$TMP/dec.out")"
[ ! -e "$TMP/dec.lcmlog.decimated" ] || fail "the decimated side log was left beside the log"
PYTHONPATH="$(dirname "$0")" python3 - "$TMP/dec.lcmlog" "$MC_ROOT/config/channels.yaml" <<'PY' ||
  fail "the decimated log is wrong"
import lcm_log, sys, yaml
counts, last, numbers = {}, -1, []
for number, stamp, channel, _ in lcm_log.events(sys.argv[1]):
    assert stamp >= last, f"event {number} on {channel} goes back in time"
    last = stamp
    numbers.append(number)
    counts[channel] = counts.get(channel, 0) + 1
assert numbers == list(range(len(numbers))), "the events are not numbered 0..n-1"
# 42 images heard (one of each pipeline burst, 40 sent): the 1st, 6th, ... kept
assert counts.get("CAMERA_DEPTH") in (8, 9), f"{counts.get('CAMERA_DEPTH')} depth images kept of 42, not 9"
others = [c for c in yaml.safe_load(open(sys.argv[2])) if c != "CAMERA_DEPTH"]
missing = [c for c in others if counts.get(c, 0) < 2]
assert not missing, f"channels recorded without decimation lost messages: {missing} ({counts})"
print(f"{counts['CAMERA_DEPTH']} images of 42, {sum(counts.values())} events in time order")
PY
pass "decimated: $line"
"$RECORDER" --lcm-url "$URL" --decimate CAMERA_DEPTH=1 "$TMP/x.lcmlog" >"$TMP/baddec.out" 2>&1 && fail "--decimate CAMERA_DEPTH=1 was accepted"
grep -q "decimate needs CHANNEL=N .* N >= 2" "$TMP/baddec.out" || fail "unclear --decimate error: $(cat "$TMP/baddec.out")"
pass "a bad decimation: $(head -1 "$TMP/baddec.out")"

# Nearly full: the recording stops before the disk is full, an ERROR saying so, room left.
mnt="$TMP/tiny"
mkdir -p "$mnt"
mount -t tmpfs -o size=8m tmpfs "$mnt" || fail "cannot mount a tmpfs"
trap 'umount "$mnt" 2>/dev/null || true; cleanup' EXIT
"$RECORDER" --lcm-url "$URL" --name rec_floor --min-free-mb 4 "$mnt/floor.lcmlog" >"$TMP/floor.out" 2>&1 &
PIDS+=($!)
wait_for_line "$TMP/floor.out" "running on"
"$LCM_PEER" send-depth "$URL" 20 5 >/dev/null  # 12 MB at 3 MB/s: the 4 MB floor is crossed within a second
sleep 1.5
line=$(status rec_floor)
echo "$line" | grep -q " error .*recording stopped: .* only [0-9.]* MB are free .*--min-free-mb 4.*the disk is not filled" ||
  fail "a nearly full disk does not stop the recording with an ERROR: $line"
free_kb=$(df -k --output=avail "$mnt" | tail -1)
[ "$free_kb" -ge 2048 ] || fail "the recording filled the disk: $free_kb kB left"
pass "nearly full: $line ($free_kb kB left)"
rm -f "$mnt/floor.lcmlog"

# Full (no floor): ERROR with lcm-logger's reason, and the size recorded.
umount "$mnt"
mount -t tmpfs -o size=1m tmpfs "$mnt" || fail "cannot mount a tmpfs"
"$RECORDER" --lcm-url "$URL" --name rec_full --min-free-mb 0 "$mnt/full.lcmlog" >"$TMP/full.out" 2>&1 &
PIDS+=($!)
wait_for_line "$TMP/full.out" "running on"
sleep 0.5
"$LCM_PEER" send-depth "$URL" 10 30 >/dev/null
wait_for_line "$TMP/full.out" "No space left on device" 2
line=$(status rec_full)
echo "$line" | grep -q " error .*lcm-logger stopped (exit 1): .*No space left on device; .* holds 1.0 MB" ||
  fail "a full disk is not an ERROR on MC_STATUS: $line"
pass "a full disk: $line"

# A path it cannot write.
"$RECORDER" --lcm-url "$URL" --name rec_bad "/proc/no/such/dir/x.lcmlog" >"$TMP/bad.out" 2>&1 &
PIDS+=($!)
wait_for_line "$TMP/bad.out" "lcm-logger stopped" 3
pass "an unwritable path: $(grep 'lcm-logger stopped' "$TMP/bad.out")"
