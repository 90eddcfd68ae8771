# Sourced by the netns tests: "hosts" as network namespaces on a bridge the test creates, multicast
# dropped inside them (discovery through a Fast DDS discovery server only), and their removal.
#   make_hosts PREFIX SUBNET NAME...   namespace PREFIXNAME gets SUBNET.2, .3, ... in order
#   remove_hosts                       kills what runs in them, deletes them and the bridge, and the
#                                      Fast DDS shared memory that appeared since make_hosts
#   hosts_preflight SUBNET             exits 77 (skipped) without root, 1 without iptables or the
#                                      discovery server, or when SUBNET is in use here
# Needs root; make_hosts returns 77 when namespaces cannot be made here.

HOSTS=() HOSTS_PREFIX= HOSTS_NET= HOSTS_SHM_BEFORE=

hosts_preflight() {
  [[ $(id -u) -eq 0 ]] || { echo "skipped: network namespaces need root"; exit 77; }
  command -v iptables >/dev/null && command -v fast-discovery-server >/dev/null || { echo "iptables or fast-discovery-server missing"; exit 1; }
  ip route | grep -q "^$1\." && { echo "subnet $1.0/24 in use on this machine"; exit 1; }
  return 0
}

fastdds_shm() { ls /dev/shm 2>/dev/null | grep -E 'fastrtps_|fast_datasharing_' | sort; }

make_hosts() {
  HOSTS_PREFIX=$1 HOSTS_NET=$2
  shift 2
  HOSTS=("$@")
  HOSTS_SHM_BEFORE=$(fastdds_shm)
  # Root without CAP_NET_ADMIN (some container sandboxes) cannot make namespaces: skipped, said so.
  if ! ip netns add ${HOSTS_PREFIX}probe 2>/dev/null; then echo "skipped: cannot create network namespaces here"; return 77; fi
  ip netns del ${HOSTS_PREFIX}probe
  ip link add ${HOSTS_PREFIX}br type bridge && ip link set ${HOSTS_PREFIX}br up || return 1
  local k=2 n
  for n in "${HOSTS[@]}"; do
    ip netns add ${HOSTS_PREFIX}$n || return 1
    ip link add ${HOSTS_PREFIX}${n}0 type veth peer name ${HOSTS_PREFIX}${n}1
    ip link set ${HOSTS_PREFIX}${n}1 master ${HOSTS_PREFIX}br && ip link set ${HOSTS_PREFIX}${n}1 up
    ip link set ${HOSTS_PREFIX}${n}0 netns ${HOSTS_PREFIX}$n
    ip -n ${HOSTS_PREFIX}$n addr add $HOSTS_NET.$k/24 dev ${HOSTS_PREFIX}${n}0
    ip -n ${HOSTS_PREFIX}$n link set ${HOSTS_PREFIX}${n}0 up && ip -n ${HOSTS_PREFIX}$n link set lo up
    ip -n ${HOSTS_PREFIX}$n route add default dev ${HOSTS_PREFIX}${n}0
    ip netns exec ${HOSTS_PREFIX}$n iptables -A OUTPUT -d 224.0.0.0/4 -j DROP   # no multicast: the server or nothing
    k=$((k + 1))
  done
}

remove_hosts() {
  local n
  for n in "${HOSTS[@]}"; do ip netns pids ${HOSTS_PREFIX}$n 2>/dev/null | xargs -r kill -TERM 2>/dev/null; done
  sleep 0.5
  for n in "${HOSTS[@]}"; do
    ip netns pids ${HOSTS_PREFIX}$n 2>/dev/null | xargs -r kill -KILL 2>/dev/null
    ip netns del ${HOSTS_PREFIX}$n 2>/dev/null
  done
  ip link del ${HOSTS_PREFIX}br 2>/dev/null
  # The discovery server has no SIGTERM handler and dies without deleting its shared memory.
  comm -13 <(echo "$HOSTS_SHM_BEFORE") <(fastdds_shm) | while read -r seg; do [[ -n $seg ]] && rm -f "/dev/shm/$seg"; done
  return 0
}

# One "host" with only `lo` (the tests of what crosses one interface): lo_host NAME makes namespace
# NAME with lo up, exits 77 (skipped) when namespaces cannot be made here, and removes it (with
# whatever runs in it) when the test's shell exits.
lo_host() {
  LO_HOST=$1
  trap remove_lo_host EXIT
  trap 'exit 1' INT TERM
  if ! ip netns add "$LO_HOST" 2>/dev/null; then echo "skipped: cannot create network namespaces here"; exit 77; fi
  ip -n "$LO_HOST" link set lo up || exit 1
}

remove_lo_host() {
  ip netns pids "$LO_HOST" 2>/dev/null | xargs -r kill -TERM 2>/dev/null
  sleep 0.5
  ip netns pids "$LO_HOST" 2>/dev/null | xargs -r kill -KILL 2>/dev/null
  ip netns del "$LO_HOST" 2>/dev/null
  return 0
}
