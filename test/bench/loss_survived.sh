# The largest packet loss between the simulation and the controller (each way, two network
# namespaces) that the robot survives (test_loss_netns), stopping at the first level it does not:
#   control_loss_survived_balancing   balances and absorbs a 40 N push; 5 % steps up to 30 %
#   control_loss_survived             climbs the paper's stairs from the scene's plan (about 3
#                                     minutes in real time each); 10, 15, 20 %
# Prints BENCH lines.
set -uo pipefail
largest() {  # TEST LEVEL...: the last level passed before the first failure
  local test=$1 survived=0
  shift
  for loss in "$@"; do
    if MC_LOSS_PERCENT=$loss bash "$(dirname "$0")/../integration/netns_loss.sh" "LossNetns.$test" >/dev/null 2>&1; then
      survived=$loss
    else
      break
    fi
  done
  echo "$survived"
}
balancing=$(largest BalancesAndAbsorbsAPushOverALossyLink 5 10 15 20 25 30)
echo "BENCH control_loss_survived_balancing $balancing %"
climb=$(largest ClimbsThePaperStairsOverALossyLink 10 15 20)
echo "BENCH control_loss_survived $climb %"
