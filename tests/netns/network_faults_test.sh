#!/usr/bin/env bash
# Network faults, in a network namespace of this test's own that has only `lo`. Every
# participant uses the loopback profile (UDP on 127.0.0.1, no shared memory: shared memory would
# bypass the interface the loss is injected on). The kernel here may lack netem: loss is iptables'
# statistic match, and a cut link is an owner match on the cut drone's uid.
#   1. Random loss of every packet into lo, 0 %, 20 %, 40 %: `swarmctl run` of the Q1(3) mission
#      converges at 0 % and 20 %; at 40 % it converges or ends with a report (exit 1 and a summary
#      line, or the scorer's "not scored" when no status reached it), and never hangs (180 s). Rounds and wall time per level are printed
#      (docs/operations.md "Faults").
#   2. Drone 3 cut off for three rounds (everything its process sends dropped), in a mission that is
#      still adjusting (latency-10: noise, a tolerance it never reaches, cut to 16 rounds): the
#      formation marks it lost, then back when the link returns, and locates and commands it again
#      (its last rounds have every estimate and nobody lost).
# Needs root; exits 77 (ctest: skipped) otherwise.
#   network_faults_test.sh BIN_DIR SOURCE_DIR [LEVELS]   (LEVELS default "0 20 40", percent)
set -uo pipefail
BIN=$1 SRC=$2 LEVELS=${3:-"0 20 40"}
[[ $(id -u) -eq 0 ]] || { echo "skipped: network namespaces need root"; exit 77; }
command -v iptables >/dev/null && command -v setpriv >/dev/null || { echo "iptables or setpriv missing"; exit 1; }

NS=swnf$$
LOGS=$(mktemp -d /tmp/swarm-netfaults-XXXX)
chmod 755 "$LOGS"
PROFILE=$SRC/deploy/fastdds/loopback.xml
DOMAIN=$(( 10 + $$ % 200 ))
CUT_UID=65534   # nobody: the cut drone runs as this uid, so that its packets can be matched

source "$(dirname "$0")/hosts.sh"
lo_host $NS
in_ns() { ip netns exec $NS env FASTRTPS_DEFAULT_PROFILES_FILE="$PROFILE" SWARM_DOMAIN_ID=$DOMAIN "$@"; }
loss() {   # loss PERCENT (0-99): replaces the namespace's loss rule; fails if it cannot be made
  ip netns exec $NS iptables -F INPUT || return 1
  (( $1 == 0 )) && return 0
  ip netns exec $NS iptables -A INPUT -i lo -m statistic --mode random --probability "$(printf '0.%02d' "$1")" -j DROP
}
dropped() { ip netns exec $NS iptables -vxnL INPUT | awk '$3 == "DROP" { n += $1 } END { print n + 0 }'; }
stop_all() {   # whatever a level left running in the namespace
  ip netns pids $NS 2>/dev/null | xargs -r kill -TERM 2>/dev/null
  sleep 0.5
  ip netns pids $NS 2>/dev/null | xargs -r kill -KILL 2>/dev/null
}
field() { grep -o "\"$2\":[^,}]*" <<< "$1" | head -1 | cut -d: -f2; }

failed=0
echo "loss  exit  converged  rounds  max_slot_error_m  wall_s  dropped"
for level in $LEVELS; do
  loss "$level" || { echo "loss $level %: the iptables rule could not be made"; failed=1; continue; }
  start=$(date +%s.%N)
  timeout 180 ip netns exec $NS "$BIN/swarmctl" run "$SRC/scenarios/cumcm-q1-3.textproto" --json --domain $DOMAIN \
    --log-dir "$LOGS/loss-$level" > "$LOGS/loss-$level.json" 2> "$LOGS/loss-$level.err"
  rc=$?
  drops=$(dropped)
  stop_all
  if ((level > 0 && drops == 0)); then echo "  loss $level %: the rule dropped nothing"; failed=1; fi
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  summary=$(grep '"summary"' "$LOGS/loss-$level.json" | tail -1)
  printf '%3d%%  %4d  %9s  %6s  %16s  %6.1f  %7d\n' "$level" $rc "$(field "$summary" converged)" "$(field "$summary" rounds)" \
    "$(field "$summary" max_slot_error_m)" "$wall" "$drops"
  if ((rc == 124)); then echo "  loss $level %: swarmctl run hung (killed after 180 s)"; failed=1; continue; fi
  if ((level <= 20)) && { ((rc != 0)) || [[ $(field "$summary" converged) != true ]]; }; then
    echo "  loss $level %: did not converge (exit $rc); logs in $LOGS"; tail -5 "$LOGS/loss-$level.err"; failed=1
  fi
  # Above 20 %: converged, or exit 1 with a report (a summary, or the scorer saying it saw no status).
  if ((level > 20)) && ((rc != 0)) && { ((rc != 1)) || { [[ -z $summary ]] && ! grep -q "not scored" "$LOGS/loss-$level.err"; }; }; then
    echo "  loss $level %: neither converged nor a report (exit $rc)"; tail -5 "$LOGS/loss-$level.err"; failed=1
  fi
done
loss 0

# 2. Drone 3 cut off. The services and the other drones as root, drone 3 as CUT_UID.
D=$LOGS/cut
mkdir -p "$D" && chmod 777 "$D"
SC=$D/latency-16.textproto
sed 's/max_rounds: 200/max_rounds: 16/' "$SRC/bench/scenarios/latency-10.textproto" > "$SC"
grep -q "max_rounds: 16" "$SC" || { echo "cut: latency-10's max_rounds not found"; exit 1; }
chmod 644 "$SC"
in_ns "$BIN/swarm-positioning" --scenario "$SC" > "$D/positioning.out" 2> "$D/positioning.log" &
in_ns "$BIN/swarm-formation" --scenario "$SC" --round-period-ms 500 > "$D/formation.out" 2> "$D/formation.log" &
formation=$!
for i in 0 1 2 4 5 6 7 8 9; do in_ns "$BIN/swarm-drone-sim" --scenario "$SC" --id $i > "$D/drone$i.out" 2> "$D/drone$i.log" & done
in_ns setpriv --reuid=$CUT_UID --regid=$CUT_UID --clear-groups "$BIN/swarm-drone-sim" --scenario "$SC" --id 3 > "$D/drone3.out" 2> "$D/drone3.log" &
wait_for() {   # wait_for PATTERN SECONDS
  for _ in $(seq $(( $2 * 10 ))); do grep -q "$1" "$D/formation.log" && return 0; sleep 0.1; done
  return 1
}
rounds() { grep -c "event=round round=" "$D/formation.log"; }
if ! wait_for "event=round round=2 " 30; then echo "cut: round 2 never came"; failed=1; else
  ip netns exec $NS iptables -A OUTPUT -m owner --uid-owner $CUT_UID -j DROP
  cut_at=$(rounds)
  echo "cut: drone 3's link down after round $cut_at"
  wait_for "event=drone_lost drone=3 " 20 || { echo "cut: drone 3 was never marked lost"; failed=1; }
  for _ in $(seq 300); do (( $(rounds) >= cut_at + 3 )) && break; sleep 0.1; done
  ip netns exec $NS iptables -F OUTPUT
  echo "cut: link back after round $(rounds)"
  wait_for "event=drone_back drone=3" 20 || { echo "cut: drone 3 never came back"; failed=1; }
  for _ in $(seq 900); do kill -0 $formation 2>/dev/null || break; sleep 0.1; done
  if kill -0 $formation 2>/dev/null; then echo "cut: swarm-formation still running after 90 s"; kill -KILL $formation; fi
  wait $formation; rc=$?
  grep -h "event=round \|event=converged\|drone_lost\|drone_back\|event=failed" "$D/formation.log" | sed 's/^[^ ]* //' | cut -c1-190
  last3=$(grep "event=round round=" "$D/formation.log" | tail -3)
  if ((rc != 1)); then
    echo "cut: swarm-formation exited $rc, not 1 (16 rounds, never converging); logs in $D"; failed=1
  elif [[ $(grep -c "estimates=10/10 .* lost=0 " <<< "$last3") -ne 3 ]]; then
    echo "cut: the last rounds do not have every estimate with nobody lost:"; echo "$last3"; failed=1
  else
    echo "cut: drone 3 lost, back, located and commanded again"
  fi
fi
((failed)) && { echo "logs in $LOGS"; exit 1; }
rm -rf "$LOGS"
