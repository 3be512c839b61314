# The CLI's usage and the clear start-up errors of a service.
source "$(dirname "$0")/lib.sh"
MC="$MC_ROOT/scripts/mc"

"$MC" help | grep -q "replay LOG" || fail "mc help does not list replay"
set +e
"$MC" frobnicate >/dev/null 2>"$TMP/err.txt"
rc=$?
set -e
[ "$rc" = 2 ] || fail "unknown subcommand exited $rc, not 2"
grep -q "usage: scripts/mc" "$TMP/err.txt" || fail "no usage on unknown subcommand"
[ "$(head -1 "$TMP/err.txt")" = "mc: error: unknown command 'frobnicate'" ] || fail "$(head -1 "$TMP/err.txt")"
touch "$TMP/empty.lcmlog"
for speed in abc 0 -1 1e; do
  set +e
  out=$("$MC" replay "$TMP/empty.lcmlog" --speed "$speed" 2>&1)
  rc=$?
  set -e
  [ "$rc" = 1 ] && echo "$out" | grep -q "needs a positive number (1 = real time), not '$speed'" ||
    fail "replay --speed $speed: $rc $out"
done
set +e
out=$(MC_STATE_DIR="$TMP/state" "$MC" logs nosuch 2>&1)
set -e
echo "$out" | grep -q "no log for 'nosuch' in $TMP/state/logs; services with a log: none (scripts/mc up first)" ||
  fail "mc logs nosuch: $out"
# (the help captured first: grep -q exits at its match, and under pipefail a writer still
# writing would fail the pipeline with SIGPIPE)
help=$("$MC_TOOL" --help)
grep -q "logdump FILE" <<<"$help" || fail "mc_tool --help does not describe its commands"
"$MC_TOOL" frobnicate 2>/dev/null && fail "mc_tool accepted an unknown command"
pass "mc help, an unknown command named, a bad --speed, an unknown service's log, mc_tool --help"

export LCM_DEFAULT_URL="udpm://239.255.76.67:7737?ttl=0"
expect_error() {  # expect_error TEXT ARGS...: model_publisher exits 1 and says TEXT
  local text=$1
  shift
  set +e
  "$MODEL_PUBLISHER" "$@" >"$TMP/out.txt" 2>&1
  local rc=$?
  set -e
  [ "$rc" = 1 ] || fail "model_publisher $* exited $rc: $(cat "$TMP/out.txt")"
  grep -q -- "$text" "$TMP/out.txt" || fail "model_publisher $* did not say '$text': $(cat "$TMP/out.txt")"
}
printf 'urdf: /nonexistent/robot.urdf\n' >"$TMP/missing.yaml"
expect_error "/nonexistent/robot.urdf: cannot open the URDF file" --config "$TMP/missing.yaml"
printf 'urfd: x.urdf\n' >"$TMP/typo.yaml"
expect_error "unknown key 'urfd' (did you mean 'urdf'?)" --config "$TMP/typo.yaml"
printf 'rate: often\n' >"$TMP/type.yaml"
expect_error "key 'rate': expected a number, got 'often'" --config "$TMP/type.yaml"
expect_error "cannot open the config file" --config "$TMP/none.yaml"
[ "$(grep -c "cannot open the config file" "$TMP/out.txt")" = 1 ] || fail "a config error said more than once: $(cat "$TMP/out.txt")"
grep -q -E "^[0-9]{2}:[0-9]{2}:[0-9]{2}\.[0-9]{3} \[model_publisher\] ERROR " "$TMP/out.txt" ||
  fail "a log line without its time: $(cat "$TMP/out.txt")"
expect_error "config key 'urdf' is not set"
set +e
"$MODEL_PUBLISHER" --frobnicate >/dev/null 2>&1
rc=$?
set -e
[ "$rc" = 2 ] || fail "an unknown flag exited $rc, not 2"
help=$("$MODEL_PUBLISHER" --help)
grep -q "rate (a number" <<<"$help" || fail "--help does not list the config keys"
pass "service start-up errors name the file, the key and the flag"

# bullet_sim: a broken scene file names the entry, and the process exits with an error.
BULLET_SIM=${BULLET_SIM:?}
printf 'name: broken\nshapes:\n  - {name: step_1, type: box, position: [0, 0, 0], size: [1, 1]}\n' >"$TMP/scene.yaml"
printf 'urdf: %s\nscene: %s\n' "$MC_ROOT/config/robots/toro/toro.urdf" "$TMP/scene.yaml" >"$TMP/sim.yaml"
set +e
"$BULLET_SIM" --config "$TMP/sim.yaml" >"$TMP/sim.txt" 2>&1
rc=$?
set -e
[ "$rc" = 1 ] || fail "bullet_sim with a broken scene exited $rc"
grep -q "shapes\[0\] (step_1): 'size' must be a list of 3 numbers" "$TMP/sim.txt" || fail "unclear scene error: $(cat "$TMP/sim.txt")"
printf 'urdf: %s\nscene: %s\nmode: slowmo\n' "$MC_ROOT/config/robots/toro/toro.urdf" "$MC_ROOT/config/scenes/flat.yaml" >"$TMP/sim2.yaml"
set +e
"$BULLET_SIM" --config "$TMP/sim2.yaml" >"$TMP/sim2.txt" 2>&1
rc=$?
set -e
[ "$rc" = 1 ] && grep -q "mode must be realtime or lockstep, not 'slowmo'" "$TMP/sim2.txt" || fail "bad mode: $(cat "$TMP/sim2.txt")"
pass "bullet_sim start-up errors name the scene entry and the key"

# whole_body_ctrl: balance gains are configuration, checked at start with the key named.
WHOLE_BODY_CTRL=${WHOLE_BODY_CTRL:?}
help=$("$WHOLE_BODY_CTRL" --help)
grep -q "gains.com_stiffness (a list of numbers, default \[1500, 1500, 3000\])" <<<"$help" ||
  fail "whole_body_ctrl --help does not list the balance gains"
for bad in "gains: {com_stiffness: [1500, 1500]}" "gains: {hip_damping: [40, -1, 30]}"; do
  printf '%s\n' "$bad" >"$TMP/wbc.yaml"
  set +e
  "$WHOLE_BODY_CTRL" --config "$TMP/wbc.yaml" >"$TMP/wbc.txt" 2>&1
  rc=$?
  set -e
  key=$(echo "$bad" | sed 's/gains: {\([a-z_]*\):.*/\1/')
  [ "$rc" = 1 ] && grep -q "config key 'gains.$key': 3 numbers >= 0" "$TMP/wbc.txt" ||
    fail "whole_body_ctrl with '$bad' exited $rc: $(cat "$TMP/wbc.txt")"
done
pass "whole_body_ctrl refuses balance gains of the wrong size or sign, naming the key"

# .ci/run is `scripts/mc test`, and fails when the tests fail (here: a filter matching none).
set +e
MC_CTEST_ARGS="-R no_such_test_anywhere" bash "$MC_ROOT/.ci/run" >"$TMP/ci.txt" 2>&1
rc=$?
set -e
[ "$rc" != 0 ] || fail ".ci/run exited 0 although ctest failed: $(cat "$TMP/ci.txt")"
grep -q "No tests were found" "$TMP/ci.txt" || fail "unexpected .ci/run output: $(cat "$TMP/ci.txt")"
pass ".ci/run fails when the tests fail"

# Collision meshes: a missing one stops model_publisher with an error naming link and URI; one
# without volume is left out and reported on MC_STATUS (DEGRADED), not dropped silently.
cat >"$TMP/mesh.urdf" <<'URDF'
<robot name="meshy">
  <link name="base"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="package://meshy/arm.stl"/></geometry></collision></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>
URDF
printf 'urdf: %s\nrate: 5\n' "$TMP/mesh.urdf" >"$TMP/mesh.yaml"
status_of() {  # NAME: its line of `mc_tool status`, waiting for its heartbeat
  local line="" i
  for i in $(seq 1 20); do
    line=$("$MC_TOOL" status --timeout 0.5 2>/dev/null | grep "^$1 " || true)
    [ -n "$line" ] && break
  done
  echo "$line"
}
set +e
timeout 10 "$MODEL_PUBLISHER" --name missing_mesh --config "$TMP/mesh.yaml" >"$TMP/missing.out" 2>&1
rc=$?
set -e
[ "$rc" != 0 ] && [ "$rc" != 124 ] || fail "model_publisher with a missing collision mesh exited $rc"
grep -q "ERROR .*link 'arm': collision mesh 'package://meshy/arm.stl': package 'meshy' not found" "$TMP/missing.out" ||
  fail "a missing collision mesh was not an error: $(cat "$TMP/missing.out")"
pass "a missing collision mesh is an error naming link and URI"
# package://meshy is the directory meshy beside the URDF; its arm.stl a flat square
mkdir -p "$TMP/meshy"
{
  echo "solid flat"
  for t in "0 0 0;1 0 0;0 1 0" "1 0 0;1 1 0;0 1 0"; do
    echo " facet normal 0 0 1"
    echo "  outer loop"
    IFS=';' read -r -a v <<<"$t"
    for p in "${v[@]}"; do echo "   vertex $p"; done
    echo "  endloop"
    echo " endfacet"
  done
  echo "endsolid flat"
} >"$TMP/meshy/arm.stl"
"$MODEL_PUBLISHER" --name flat_mesh --config "$TMP/mesh.yaml" >"$TMP/flat.out" 2>&1 &
PIDS+=($!)
line=$(status_of flat_mesh)
echo "$line" | grep -q "degraded .*link 'arm': collision mesh .*arm.stl is left out: the points span no volume" ||
  fail "a flat collision mesh was not reported: ${line:-no heartbeat} $(cat "$TMP/flat.out")"
pass "a collision mesh left out is reported: link 'arm'"

