#!/usr/bin/env bash
# mc_tool plan (the demo's plan request) shows contact_planner's progress, a line per transition
# planned, then the plan: the paper's stairs with the handrail from the scene's task file.
source "$(dirname "$0")/lib.sh"
URL="udpm://239.255.76.67:7814?ttl=0"
CFG="$MC_ROOT/config/services"
sed "s|^mode: .*|mode: lockstep|; s|\.\./|$MC_ROOT/config/|g" "$CFG/bullet_sim.yaml" >"$TMP/sim.yaml"
"$MODEL_PUBLISHER" --lcm-url "$URL" --config "$CFG/model_publisher.yaml" >"$TMP/model.out" 2>&1 &
PIDS+=($!)
"$BULLET_SIM" --lcm-url "$URL" --config "$TMP/sim.yaml" >"$TMP/sim.out" 2>&1 &
PIDS+=($!)
"$MC_BUILD_DIR/services/contact_planner/contact_planner" --lcm-url "$URL" --config "$CFG/contact_planner.yaml" \
  >"$TMP/planner.out" 2>&1 &
PIDS+=($!)
wait_for_line "$TMP/sim.out" "simulating"
"$MC_TOOL" reset --lcm-url "$URL" >/dev/null  # a state for the planner (lockstep publishes on commands)
"$MC_TOOL" plan --lcm-url "$URL" --timeout 90 >"$TMP/plan.out" || fail "no plan: $(cat "$TMP/plan.out")"
grep -q "^plan for toro: 18 contact sets" "$TMP/plan.out" || fail "$(cat "$TMP/plan.out")"
steps=$(grep -c "^planning: transition [0-9]*/17 .* planned$" "$TMP/plan.out" || true)
[ "$steps" -ge 3 ] || fail "$steps progress lines: $(cat "$TMP/plan.out")"
last=$(grep "^planning:" "$TMP/plan.out" | tail -1)
pass "$steps progress lines (the last: $last); $(tail -1 "$TMP/plan.out")"
