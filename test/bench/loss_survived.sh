# The largest packet loss between the simulation and the controller (each way, two network
# namespaces) at which the robot balances and absorbs a 40 N push (test_loss_netns): 5 % steps
# up to 30 %, stopping at the first level it does not survive. Prints BENCH lines.
set -uo pipefail
survived=0
for loss in 5 10 15 20 25 30; do
  if MC_LOSS_PERCENT=$loss bash "$(dirname "$0")/../integration/netns_loss.sh" LossNetns.BalancesAndAbsorbsAPushOverALossyLink \
    >/dev/null 2>&1; then
    survived=$loss
  else
    break
  fi
done
echo "BENCH control_loss_survived_balancing $survived %"
