#!/usr/bin/env bash
# Past one host: three drone "hosts" of a hundred drones each and a fourth for the ground
# (discovery server, positioning, formation), network namespaces on a bridge this test creates,
# multicast dropped, discovery through the Fast DDS discovery server only, UDP only. The 300-drone
# circle must converge as `swarmctl simulate` does (2 rounds), every round with all 300 estimates,
# nobody lost. Everything made here is removed on exit. Needs root; exits 77 (skipped) otherwise.
#   three_hosts_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
BIN=$1 SRC=$2
source "$(dirname "$0")/hosts.sh"
T=sh$$                                  # interface names stay under 15 characters
NET=10.214.$(( $$ % 250 ))
hosts_preflight $NET
LOGS=$(mktemp -d /tmp/swarm-three-hosts-XXXX)
SCENARIO=$SRC/scenarios/circle-300.textproto

trap remove_hosts EXIT
trap 'exit 1' INT TERM
make_hosts $T $NET a b c ground; rc=$?; ((rc == 0)) || exit $rc   # a .2, b .3, c .4, ground .5
export FASTRTPS_DEFAULT_PROFILES_FILE=$SRC/deploy/fastdds/network.xml ROS_DISCOVERY_SERVER=$NET.5:11811 SWARM_DOMAIN_ID=$(( 10 + $$ % 200 ))

ip netns exec ${T}ground fast-discovery-server -i 0 -l $NET.5 -p 11811 > "$LOGS/ds.log" 2>&1 &
sleep 0.3
ip netns exec ${T}ground "$BIN/swarm-positioning" --scenario "$SCENARIO" 2> "$LOGS/positioning.log" &
ip netns exec ${T}ground "$BIN/swarm-formation" --scenario "$SCENARIO" --start-timeout-ms 60000 2> "$LOGS/formation.log" &
f=$!
first=0
for host in a b c; do
  ip netns exec ${T}$host "$BIN/swarm-drone-sim" --scenario "$SCENARIO" --ids $first-$((first + 99)) 2> "$LOGS/drones-$host.log" &
  first=$((first + 100))
done
for _ in $(seq 1200); do kill -0 $f 2>/dev/null || break; sleep 0.1; done
if kill -0 $f 2>/dev/null; then echo "swarm-formation still running after 120 s (logs in $LOGS)"; exit 1; fi
wait $f; rc=$?
grep -h "event=round \|event=converged\|drone_lost\|event=failed" "$LOGS/formation.log" | sed 's/^[^ ]* //'
((rc == 0)) || { echo "swarm-formation exited with $rc (logs in $LOGS)"; exit 1; }
grep -q "drone_lost" "$LOGS/formation.log" && { echo "a drone was marked lost (logs in $LOGS)"; exit 1; }
grep -q "event=converged" "$LOGS/formation.log" || { echo "no convergence (logs in $LOGS)"; exit 1; }
rounds=$(grep -c "event=round " "$LOGS/formation.log")
whole=$(grep "event=round " "$LOGS/formation.log" | grep -c "estimates=300/300")
((rounds == 2 && whole == 2)) || { echo "expected 2 rounds of 300 estimates like simulate, got $rounds rounds ($whole whole; logs in $LOGS)"; exit 1; }
joined=$(grep -c "event=drone_joined" "$LOGS/formation.log")
((joined == 300)) || { echo "$joined drones joined, not 300 (logs in $LOGS)"; exit 1; }
echo "three hosts of 100 drones through the discovery server: converged in $rounds rounds"
rm -rf "$LOGS"
