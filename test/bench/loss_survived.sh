# The largest packet loss between the simulation and the controller (each way, two network
# namespaces) that the robot survives (test_loss_netns):
#   control_loss_survived_balancing   balances and absorbs a 40 N push: 10, 20, 30 %, up to the
#                                     first level it does not survive
#   control_loss_survived             climbs the paper's stairs from the scene's plan (about 3.5
#                                     minutes in real time a run): 20 %, and 10 % only when 20 %
#                                     fails (the bench's time budget)
# Prints BENCH lines.
set -uo pipefail
survives() {  # TEST LEVEL
  MC_LOSS_PERCENT=$2 bash "$(dirname "$0")/../integration/netns_loss.sh" "LossNetns.$1" >/dev/null 2>&1
}
balancing=0
for loss in 10 20 30; do
  survives BalancesAndAbsorbsAPushOverALossyLink "$loss" || break
  balancing=$loss
done
echo "BENCH control_loss_survived_balancing $balancing %"
climb=0
for loss in 20 10; do
  if survives ClimbsThePaperStairsOverALossyLink "$loss"; then
    climb=$loss
    break
  fi
done
echo "BENCH control_loss_survived $climb %"
