#!/usr/bin/env bash
# DDS Security on the wire (issue 15): the same mission, plain and then secure, in a network
# namespace of this test's own that has only `lo`, captured there with tcpdump. Every participant
# uses the loopback profile (UDP, no shared memory, so every sample crosses the captured interface).
# The sentinel is the measurements' payload: the scenario's sensor sigma, 0.123456789°, which every
# BearingMeasurement carries as a double (sigma_rad). Plain, the capture holds it; secure, it must not.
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

run_captured() {   # run_captured NAME [swarmctl run options...]: the mission under tcpdump
  local name=$1
  shift
  ip netns exec $NS tcpdump -i lo -U -s 0 -w "$LOGS/$name.pcap" udp 2> "$LOGS/$name.tcpdump" &
  local dump=$!
  for _ in $(seq 50); do grep -q "listening on" "$LOGS/$name.tcpdump" && break; sleep 0.1; done
  timeout 120 ip netns exec $NS env FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/fastdds/loopback.xml" \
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

failed=0
run_captured plain || failed=1
run_captured secure --secure || failed=1
[[ $(found "$LOGS/plain.pcap") == 1 ]] || { echo "plain: the sentinel is not in the capture (the check would prove nothing)"; failed=1; }
[[ $(found "$LOGS/secure.pcap") == 0 ]] || { echo "secure: a measurement's payload crossed the wire in clear"; failed=1; }
(( $(stat -c %s "$LOGS/secure.pcap") > 100000 )) || { echo "secure: the capture is nearly empty"; failed=1; }
((failed)) && { echo "logs in $LOGS"; exit 1; }
rm -rf "$LOGS"
echo "secure run: no plaintext measurement on the wire"
