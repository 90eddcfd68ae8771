#!/usr/bin/env bash
# Several hosts on one machine: three network namespaces on a bridge this test creates (drones /
# positioning + discovery server / formation), multicast dropped inside them, discovery through a
# Fast DDS discovery server only, UDP only. The Q1(3) mission must converge; then again with the
# discovery server killed mid-mission and restarted. Everything made here is removed on exit.
# Needs root (ip netns); exits 77 (ctest: skipped) otherwise.
#   multihost_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
BIN=$1 SRC=$2
source "$(dirname "$0")/hosts.sh"
T=sx$$                                  # interface names stay under 15 characters
NET=10.213.$(( $$ % 250 ))
hosts_preflight $NET
LOGS=$(mktemp -d /tmp/swarm-multihost-XXXX)
SCENARIO=$SRC/scenarios/cumcm-q1-3.textproto

trap remove_hosts EXIT
trap 'exit 1' INT TERM   # so that a stopped test still cleans up
make_hosts $T $NET a b c; rc=$?; ((rc == 0)) || exit $rc
export FASTRTPS_DEFAULT_PROFILES_FILE=$SRC/deploy/fastdds/network.xml ROS_DISCOVERY_SERVER=$NET.3:11811 SWARM_DOMAIN_ID=$(( 10 + $$ % 200 ))

start_server() { ip netns exec ${T}b fast-discovery-server -i 0 -l $NET.3 -p 11811 > "$LOGS/ds-$1.log" 2>&1 & DS=$!; }

# mission NAME PERIOD_MS KILL_SERVER: 0 when the formation converged
mission() {
  local name=$1 period=$2 kill_server=$3 f rc
  start_server "$name-1"
  sleep 0.3
  ip netns exec ${T}b "$BIN/swarm-positioning" --scenario "$SCENARIO" 2> "$LOGS/$name-positioning.log" &
  ip netns exec ${T}c "$BIN/swarm-formation" --scenario "$SCENARIO" --round-period-ms "$period" 2> "$LOGS/$name-formation.log" &
  f=$!
  for i in 0 1 2 3 4 5 6 7 8 9; do
    ip netns exec ${T}a "$BIN/swarm-drone-sim" --scenario "$SCENARIO" --id $i 2> "$LOGS/$name-drone$i.log" &
  done
  if ((kill_server)); then
    for _ in $(seq 300); do grep -q "event=round round=1 " "$LOGS/$name-formation.log" && break; sleep 0.1; done
    grep -q "event=round round=1 " "$LOGS/$name-formation.log" || { echo "$name: round 1 never came"; return 1; }
    kill -TERM $DS; wait $DS 2>/dev/null
    echo "$name: discovery server stopped after round 1"
    sleep 3   # longer than the drones' 1.5 s lease; round 2 runs while the server is down
    start_server "$name-2"
    echo "$name: discovery server restarted"
  fi
  for _ in $(seq 600); do kill -0 $f 2>/dev/null || break; sleep 0.1; done
  wait $f; rc=$?
  for n in a b c; do ip netns pids ${T}$n | xargs -r kill -TERM 2>/dev/null; done
  sleep 1
  grep -h "event=round \|event=converged\|drone_lost\|event=failed" "$LOGS/$name-formation.log" | sed 's/^[^ ]* //'
  if ((rc != 0)); then echo "$name: swarm-formation exited with $rc (logs in $LOGS)"; return 1; fi
  if grep -q "drone_lost" "$LOGS/$name-formation.log"; then echo "$name: a drone was marked lost"; return 1; fi
  grep -q "event=converged" "$LOGS/$name-formation.log" || { echo "$name: no convergence"; return 1; }
  echo "$name: converged"
}

mission plain 0 0 || exit 1
mission server-restart 1500 1 || exit 1
rm -rf "$LOGS"
