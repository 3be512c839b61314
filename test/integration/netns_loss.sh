# Two network namespaces joined by a veth pair, 10 % of the packets dropped at random in each
# direction (nftables numgen: this kernel has no netem): bullet_sim and model_publisher in one,
# whole_body_ctrl, contact_planner and the test client in the other. Runs test_loss_netns there.
# Usage: netns_loss.sh GTEST_FILTER   (as root; the namespaces are removed afterwards)
source "$(dirname "$0")/lib.sh"
: "${MC_TEST_LOSS_NETNS:?}"
[ "$(id -u)" = 0 ] || fail "needs root to create network namespaces"
command -v nft >/dev/null || fail "needs nft (Debian package nftables)"
a=mc_sim_$$ b=mc_ctrl_$$ loss=${MC_LOSS_PERCENT:-10}
down() { ip netns del "$a" 2>/dev/null || true; ip netns del "$b" 2>/dev/null || true; cleanup; }
trap down EXIT
ip netns add "$a"
ip netns add "$b"
ip link add "va$$" type veth peer name "vb$$"
ip link set "va$$" netns "$a"
ip link set "vb$$" netns "$b"
ip -n "$a" addr add 169.254.76.1/24 dev "va$$"
ip -n "$b" addr add 169.254.76.2/24 dev "vb$$"
for ns in "$a:va$$" "$b:vb$$"; do
  n=${ns%%:*} dev=${ns##*:}
  ip -n "$n" link set lo up
  # a 9000-byte MTU: a state (about 2 kB) is one packet, so a loss of p is a loss of p of the
  # states (with 1500 bytes it is two IP fragments, and losing either loses it: 2 p)
  ip -n "$n" link set "$dev" mtu 9000 up multicast on
  ip -n "$n" route add 224.0.0.0/4 dev "$dev"
  # drop at random what arrives through the veth, as a lossy wire does (a drop on the way out
  # would fail the sender's sendto with EPERM; copies looped back inside a namespace are kept)
  ip netns exec "$n" nft add table inet loss
  ip netns exec "$n" nft add chain inet loss in '{ type filter hook prerouting priority 0; }'
  ip netns exec "$n" nft add rule inet loss in iifname "$dev" numgen random mod 100 '<' "$loss" drop
done
MC_SIM_NETNS=$a ip netns exec "$b" "$MC_TEST_LOSS_NETNS" --gtest_filter="$1"
