#!/usr/bin/env bash
# DDS Security on the wire: the same mission, plain and then secure, in a network
# namespace of this test's own that has only `lo`, captured there with tcpdump. Every participant
# uses the loopback profile (UDP, no shared memory, so every sample crosses the captured interface).
# The sentinel is the measurements' payload: the scenario's sensor sigma, 0.123456789°, which every
# BearingMeasurement carries as a double (sigma_rad). Plain, the capture holds it; secure, it must not.
# A third run, secure with shared memory (loopback-shm.xml: discovery over UDP, data over SHM), must
# fly the same rounds with no user-data datagram on the wire: its samples took shared memory. (RTPS
# ports: 7400 + 250·domain + 10 + 2·participant for discovery, + 11 + 2·participant for user data.)
set -uo pipefail
BIN=$1 SRC=$2
[[ $(id -u) -eq 0 ]] || { echo "skipped: network namespaces need root"; exit 77; }
command -v tcpdump >/dev/null || { echo "tcpdump missing (./run.sh setup installs it)"; exit 1; }

NS=swwire$$
LOGS=$(mktemp -d /tmp/swarm-wire-XXXX)
DOMAIN=$(( 10 + $$ % 200 ))
source "$(dirname "$0")/hosts.sh"
lo_host $NS

SC=$LOGS/mission.textproto
sed 's/bearing_sigma_deg: 0 }/bearing_sigma_deg: 0.123456789 }/' "$SRC/scenarios/cumcm-q1-3.textproto" > "$SC"
grep -q "bearing_sigma_deg: 0.123456789" "$SC" || { echo "could not set the sentinel sigma in the scenario"; exit 1; }
# The sentinel's 6 high bytes (little endian): the low ones may differ by an ulp from the service's.
found() { perl -0777 -ne 'BEGIN { $s = substr(pack("d<", 0.123456789 * atan2(1, 1) / 45), 2) } print((index($_, $s) >= 0) ? 1 : 0)' "$1"; }

run_captured() {   # run_captured NAME PROFILE [swarmctl run options...]: the mission under tcpdump
  local name=$1 profile=$2
  shift 2
  ip netns exec $NS tcpdump -i lo -U -s 0 -w "$LOGS/$name.pcap" udp 2> "$LOGS/$name.tcpdump" &
  local dump=$!
  for _ in $(seq 50); do grep -q "listening on" "$LOGS/$name.tcpdump" && break; sleep 0.1; done
  timeout 120 ip netns exec $NS env FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/fastdds/$profile" \
    "$BIN/swarmctl" run "$SC" --json --domain $DOMAIN --timeout 60 --log-dir "$LOGS/$name" "$@" > "$LOGS/$name.json" 2> "$LOGS/$name.err"
  local rc=$?
  sleep 0.5
  kill -INT $dump
  wait $dump
  local rounds
  rounds=$(grep -c '"round"' "$LOGS/$name.json")
  printf '%-7s exit %d, %d rounds, capture %d bytes, sentinel found: %s\n' "$name" $rc "$rounds" "$(stat -c %s "$LOGS/$name.pcap")" "$(found "$LOGS/$name.pcap")"
  ((rc == 0 || rc == 1)) && ((rounds >= 1)) || { echo "$name: the mission did not run (exit $rc); logs in $LOGS"; tail -5 "$LOGS/$name.err"; return 1; }
}

# Datagrams to a user-data unicast port in capture $1.
user_datagrams() {
  tcpdump -nn -r "$1" 2>/dev/null |
    awk -v base=$(( 7400 + 250 * DOMAIN + 10 )) '{ split($5, a, "."); port = a[5]; sub(":", "", port); d = port - base;
                                                   if (d >= 0 && d < 240 && d % 2 == 1) n++ } END { print n + 0 }'
}

failed=0
run_captured plain loopback.xml || failed=1
run_captured secure loopback.xml --secure || failed=1
run_captured secure-shm loopback-shm.xml --secure || failed=1
for name in plain secure secure-shm; do printf '%-10s user-data datagrams on the wire: %d\n' $name "$(user_datagrams "$LOGS/$name.pcap")"; done
(( $(user_datagrams "$LOGS/secure.pcap") > 0 )) || { echo "secure: no user-data datagram counted over UDP (the shared-memory check would prove nothing)"; failed=1; }
(( $(user_datagrams "$LOGS/secure-shm.pcap") == 0 )) || { echo "secure-shm: samples crossed UDP instead of shared memory"; failed=1; }
[[ $(grep -c '"round"' "$LOGS/secure-shm.json") == $(grep -c '"round"' "$LOGS/plain.json") ]] ||
  { echo "secure-shm: flew $(grep -c '"round"' "$LOGS/secure-shm.json") rounds, the plain run $(grep -c '"round"' "$LOGS/plain.json")"; failed=1; }
[[ $(found "$LOGS/secure-shm.pcap") == 0 ]] || { echo "secure-shm: a measurement's payload crossed the wire in clear"; failed=1; }
[[ $(found "$LOGS/plain.pcap") == 1 ]] || { echo "plain: the sentinel is not in the capture (the check would prove nothing)"; failed=1; }
[[ $(found "$LOGS/secure.pcap") == 0 ]] || { echo "secure: a measurement's payload crossed the wire in clear"; failed=1; }
(( $(stat -c %s "$LOGS/secure.pcap") > 100000 )) || { echo "secure: the capture is nearly empty"; failed=1; }
((failed)) && { echo "logs in $LOGS"; exit 1; }
rm -rf "$LOGS"
echo "secure runs: no plaintext measurement on the wire; with shared memory no sample on it at all"
