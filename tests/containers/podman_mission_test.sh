#!/usr/bin/env bash
# Containers for real: rootful podman builds the image from deploy/docker/Dockerfile, then
#  1. the discovery server, swarm-positioning, swarm-formation and the ten drones of cumcm-q1-3 run
#     each in its own container on a podman network made for this test (internal: no way out), all
#     discovery-server clients over UDP; a scorer container (`swarmctl run --attach`) must report
#     the same rounds and final error as `swarmctl simulate` on the host; the services' health checks
#     must pass while they run;
#  2. deploy/compose.yaml is brought up with podman-compose and must converge (4.: and
#     deploy/compose.secure.yaml, with DDS Security and a PKI of make-pki.sh's);
#  3. and again on a mission that keeps adjusting (latency-10 cut to 16 rounds, 600 ms rounds):
#     positioning, drone-4 and the formation are killed (SIGKILL) mid-mission; the compose restart
#     policies bring each back, the formation from its state file on the mission-state volume, and
#     the mission reaches its 16th round with every estimate again.
# Everything made here (containers, networks, the image) is removed on exit, also on failure.
# Prints the image size, the build time and the mission time in containers and on the host.
# The image: by default the Dockerfile's `prebuilt` target, with the install tree of the build this
# test belongs to (the same Debian as the image; compiling it all again in the image would add
# minutes to every run); with --from-source the default target, compiled in the image as a user
# builds it (about 10 minutes on 2 cores: the ctest `podman_image_from_source`, label `long`).
# Needs root; exits 77 (ctest: skipped) otherwise.
#   podman_mission_test.sh BIN_DIR SOURCE_DIR [--from-source]
set -uo pipefail
BIN=$1 SRC=$2 FROM_SOURCE=${3:-}
[[ $(id -u) -eq 0 ]] || { echo "skipped: rootful podman needs root"; exit 77; }

T=swt$$
WORK=$(mktemp -d /tmp/swarm-podman-XXXX)
IMAGE=localhost/silentswarm-test:$T
NET=${T}net
DOMAIN=$(( 10 + $$ % 200 ))
SCENARIO=$SRC/scenarios/cumcm-q1-3.textproto
CLIENT=/opt/silentswarm/share/silentswarm/fastdds/discovery-client.xml

fail() { echo "FAIL: $*"; exit 1; }
now() { echo "$EPOCHREALTIME"; }
since() { awk -v a="$1" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }'; }
say() { echo "[podman test] $*"; }

cleanup() {
  podman ps -aq --filter "label=swarm-test=$T" | xargs -r podman rm -f -t 0 >/dev/null 2>&1
  if [[ -n "${COMPOSE_UP:-}" ]]; then
    for p in "$T" "${T}r"; do
      (cd "$SRC" && podman-compose -p "$p" -f deploy/compose.yaml down -v -t 2 >/dev/null 2>&1)
      podman ps -aq --filter "label=io.podman.compose.project=$p" | xargs -r podman rm -f -t 0 >/dev/null 2>&1
      podman volume rm -f "${p}_mission-state" >/dev/null 2>&1
    done
    (cd "$SRC" && SWARM_PKI="$WORK/pki" podman-compose -p "${T}s" -f deploy/compose.secure.yaml down -v -t 2 >/dev/null 2>&1)
    podman ps -aq --filter "label=io.podman.compose.project=${T}s" | xargs -r podman rm -f -t 0 >/dev/null 2>&1
    podman volume rm -f "${T}s_mission-state" >/dev/null 2>&1
  fi
  podman network rm -f "$NET" "${T}_swarm" "${T}r_swarm" "${T}s_swarm" >/dev/null 2>&1
  podman rmi -f "$IMAGE" >/dev/null 2>&1
  rm -rf "$WORK"
  return 0
}
trap cleanup EXIT
trap 'exit 1' INT TERM   # so that a stopped test still cleans up

"$SRC/tests/containers/podman_setup.sh" "$WORK/conf" || fail "podman setup"
export CONTAINERS_CONF=$WORK/conf/containers.conf
# Root inside some sandboxes cannot start containers at all: skipped, said so.
if ! podman run --rm docker.io/library/debian:bookworm true > "$WORK/probe.log" 2>&1; then
  echo "skipped: podman cannot run a container here: $(tail -1 "$WORK/probe.log")"
  exit 77
fi

# --- the image (no layer cache kept: nothing left behind)
t0=$(now)
if [[ $FROM_SOURCE == --from-source ]]; then
  say "building $IMAGE from deploy/docker/Dockerfile, compiled in the image"
  context=$SRC target=()
else
  say "building $IMAGE from deploy/docker/Dockerfile --target prebuilt, with $(dirname "$BIN")'s install"
  context=$WORK/context target=(--target prebuilt)
  cmake --install "$(dirname "$BIN")" --prefix "$context/opt/silentswarm" --strip > "$WORK/install.log" 2>&1 \
    || { tail -20 "$WORK/install.log"; fail "cmake --install"; }
  mkdir -p "$context/deploy/docker" && cp "$SRC/deploy/docker/runtime-packages.txt" "$context/deploy/docker/"
  # What the build stage checks in the image, checked here: the runtime packages cover every library.
  "$SRC/deploy/docker/runtime-packages.sh" "$SRC/deploy/docker/runtime-packages.txt" "$context"/opt/silentswarm/bin/* \
    || fail "deploy/docker/runtime-packages.txt misses a library of the binaries"
fi
podman build --format docker --layers=false --jobs 2 "${target[@]}" -f "$SRC/deploy/docker/Dockerfile" -t "$IMAGE" "$context" \
  > "$WORK/build.log" 2>&1 || { tail -40 "$WORK/build.log"; fail "image build"; }
build_s=$(since "$t0")
size=$(podman image inspect "$IMAGE" --format '{{.Size}}')
say "image built in ${build_s} s, $(( size / 1000000 )) MB"
[[ $(podman run --rm "$IMAGE" id -u) != 0 ]] || fail "the image runs as root"

# --- 1. one container per participant on the test's own network
podman network create --internal "$NET" >/dev/null || fail "network create"
run() {   # run NAME [podman options] -- COMMAND...
  local name=$1; shift
  local opts=()
  while [[ $1 != -- ]]; do opts+=("$1"); shift; done; shift
  podman run -d --init --name "${T}-$name" --label "swarm-test=$T" --network "$NET" \
    -e SWARM_DOMAIN_ID=$DOMAIN -e FASTRTPS_DEFAULT_PROFILES_FILE=$CLIENT \
    -v "$SCENARIO:/mission/scenario.textproto:ro" "${opts[@]}" "$IMAGE" "$@" >/dev/null 2>>"$WORK/podman-run.log" \
    || { tail -5 "$WORK/podman-run.log"; fail "podman run $name"; }
}
S=/mission/scenario.textproto
run ds --network-alias discovery-server -- fast-discovery-server -i 0 -p 11811
for k in $(seq 1 50); do
  podman exec "${T}-ds" grep -qi ':2E23 ' /proc/net/udp && break
  sleep 0.1
done
t0=$(now)
run score -- swarmctl run $S --attach --json --timeout 120
run positioning -- swarm-positioning --scenario $S
run formation -- swarm-formation --scenario $S
for id in $(seq 0 9); do run drone-$id -- swarm-drone-sim --scenario $S --id $id; done

rc=$(timeout 150 podman wait "${T}-score") || fail "the scorer did not finish within 150 s"
container_s=$(since "$t0")
podman logs "${T}-score" > "$WORK/score.jsonl" 2> "$WORK/score.err"
if [[ $rc != 0 ]]; then
  for c in formation positioning drone-0; do echo "--- $c"; podman logs "${T}-$c" 2>&1 | tail -5; done
  cat "$WORK/score.err"
  fail "the scorer exited $rc"
fi
for c in positioning drone-3; do
  podman healthcheck run "${T}-$c" >/dev/null 2>&1 || fail "health check of $c while it runs"
done
[[ $(podman wait "${T}-formation") == 0 ]] || fail "swarm-formation did not exit 0"

# Same rounds, emitters and errors as the offline simulation (noise-free: equal to 1e-9 m).
"$BIN/swarmctl" simulate "$SCENARIO" --json > "$WORK/simulate.jsonl" || fail "swarmctl simulate"
rounds() { grep '"round"' "$1" | sed -E 's/.*"round":([0-9]+).*"emitters":\[([0-9,]*)\].*"max_slot_error_m":([-0-9.e+]+).*/\1 [\2] \3/'; }
rounds "$WORK/simulate.jsonl" > "$WORK/sim.rows"
rounds "$WORK/score.jsonl" > "$WORK/dds.rows"
[[ -s $WORK/sim.rows ]] || fail "no rounds from swarmctl simulate"
paste -d' ' "$WORK/sim.rows" "$WORK/dds.rows" | awk '
  NF != 6 || $1 != $4 || $2 != $5 { bad = 1; print "round mismatch: " $0 }
  { d = $3 - $6; if (d < 0) d = -d; if (d > 1e-9) { bad = 1; print "error mismatch: " $0 } }
  END { exit bad }' || { cat "$WORK/score.jsonl"; fail "containers differ from swarmctl simulate"; }
[[ $(wc -l < "$WORK/sim.rows") == $(wc -l < "$WORK/dds.rows") ]] || fail "round count differs"
grep -q '"converged":true' "$WORK/score.jsonl" || fail "not converged in containers"
final=$(tail -1 "$WORK/dds.rows")
say "containers: $(wc -l < "$WORK/dds.rows") rounds (incl. round 0), final round/emitters/max error: $final, same as simulate"

# The host, same scenario, loopback: the time to compare with.
t0=$(now)
"$BIN/swarmctl" run "$SCENARIO" --json --log-dir "$WORK/host-logs" > "$WORK/host.jsonl" || fail "swarmctl run on the host"
host_s=$(since "$t0")
podman ps -aq --filter "label=swarm-test=$T" | xargs -r podman rm -f -t 2 >/dev/null 2>&1
say "mission time: containers ${container_s} s (scorer start to converged), host swarmctl run ${host_s} s"

# --- 2. deploy/compose.yaml with podman-compose
say "podman-compose up"
export SWARM_IMAGE=$IMAGE SWARM_DOMAIN_ID=$DOMAIN
COMPOSE_UP=1
t0=$(now)
(cd "$SRC" && podman-compose -p "$T" -f deploy/compose.yaml up -d > "$WORK/compose.log" 2>&1) || { tail -20 "$WORK/compose.log"; fail "compose up"; }
formation=$(podman ps -aq --filter "label=io.podman.compose.project=$T" --filter "label=com.docker.compose.service=formation")
[[ -n $formation ]] || fail "compose started no formation container"
rc=$(timeout 120 podman wait "$formation") || fail "compose: the formation did not finish within 120 s"
compose_s=$(since "$t0")
podman logs "$formation" > "$WORK/compose-formation.log" 2>&1
[[ $rc == 0 ]] || { tail -20 "$WORK/compose-formation.log"; fail "compose: swarm-formation exited $rc"; }
grep -q "event=converged" "$WORK/compose-formation.log" || fail "compose: no converged event"
# compose starts the formation after every drone is up: the same rounds as simulate.
compose_rounds=$(grep -c 'event=round ' "$WORK/compose-formation.log")
sim_rounds=$(tail -1 "$WORK/sim.rows" | cut -d' ' -f1)
[[ $compose_rounds == "$sim_rounds" ]] || fail "compose: $compose_rounds rounds, simulate needs $sim_rounds"
say "compose: $compose_rounds rounds, converged; up to converged ${compose_s} s"
(cd "$SRC" && podman-compose -p "$T" -f deploy/compose.yaml down -v -t 2 >/dev/null 2>&1)

# --- 3. compose's restart policies: services killed mid-mission come back and the mission goes on
P=${T}r
sed 's/max_rounds: 200/max_rounds: 16/' "$SRC/bench/scenarios/latency-10.textproto" > "$WORK/latency-16.textproto"
chmod 644 "$WORK/latency-16.textproto"
export SWARM_SCENARIO=$WORK/latency-16.textproto SWARM_ROUND_PERIOD_MS=600
(cd "$SRC" && podman-compose -p "$P" -f deploy/compose.yaml up -d > "$WORK/compose-restart.log" 2>&1) || { tail -20 "$WORK/compose-restart.log"; fail "compose up (restarts)"; }
container() { podman ps -aq --filter "label=io.podman.compose.project=$P" --filter "label=com.docker.compose.service=$1"; }
formation=$(container formation)
[[ -n $formation ]] || fail "restarts: no formation container"
round_reached() {   # round_reached N SECONDS: the formation (any of its lives) logged round N
  for _ in $(seq $(( $2 * 5 ))); do podman logs "$formation" 2>&1 | grep -q "event=round round=$1 " && return 0; sleep 0.2; done
  return 1
}
restarts() { podman inspect -f '{{.RestartCount}}' "$1"; }
# A crash, as the engine sees one: the service process (the child of the container's init) killed
# from the host. (`podman kill` would count as stopped by the user: no restart.)
crash() {
  local pid
  pid=$(podman inspect -f '{{.State.Pid}}' "$1")
  [[ $pid =~ ^[0-9]+$ ]] && ((pid > 1)) || { echo "crash: $1 is not running (pid '$pid')"; return 1; }
  pkill -KILL -P "$pid"
}
round_reached 3 60 || { podman logs "$formation" 2>&1 | tail -5; fail "restarts: round 3 never came"; }
crash "$(container positioning)" || fail "restarts: could not kill positioning"
crash "$(container drone-4)" || fail "restarts: could not kill drone-4"
say "restarts: positioning and drone-4 killed after round 3"
round_reached 7 60 || { podman logs "$formation" 2>&1 | tail -5; fail "restarts: round 7 never came after the kills"; }
crash "$formation" || fail "restarts: could not kill the formation"
say "restarts: the formation killed after round 7"
# Its last life ends the mission (16 rounds, never converging: "failed" at round 16).
for _ in $(seq 600); do podman logs "$formation" 2>&1 | grep -q "event=failed round=16 " && break; sleep 0.2; done
podman logs "$formation" > "$WORK/compose-restart-formation.log" 2>&1
grep -q "event=resumed source=state_file" "$WORK/compose-restart-formation.log" ||
  { tail -5 "$WORK/compose-restart-formation.log"; podman ps -a --filter "label=io.podman.compose.project=$P"; fail "restarts: the formation did not resume from its state file"; }
grep -q "event=round round=16 " "$WORK/compose-restart-formation.log" ||
  { keep=/tmp/swarm-podman-$T; mkdir -p "$keep"; cp "$WORK"/*.log "$keep"/;
    for s in positioning drone-4; do podman logs "$(container $s)" > "$keep/$s.log" 2>&1; done
    tail -5 "$WORK/compose-restart-formation.log"; fail "restarts: round 16 never came (logs kept in $keep)"; }
[[ $(grep "event=round round=1[456] " "$WORK/compose-restart-formation.log" | grep -c "estimates=10/10") == 3 ]] ||
  { grep "event=round \|drone_lost\|drone_back\|event=resumed" "$WORK/compose-restart-formation.log" | tail -12
    echo "--- drone-4"; podman logs "$(container drone-4)" 2>&1 | grep -v "level=debug" | tail -8
    fail "restarts: the last rounds lack estimates"; }
for s in positioning drone-4 formation; do
  n=$(restarts "$(container $s)")
  ((n >= 1)) || fail "restarts: $s was not restarted (RestartCount $n)"
  say "restarts: $s restarted $n time(s)"
done
say "restarts: the mission reached round 16 with every estimate after positioning, drone-4 and the formation were killed"

# --- 4. deploy/compose.secure.yaml: the mission with DDS Security (simple discovery on the compose's
# network: Fast DDS 2.9 has no discovery server with security), a PKI of make-pki.sh's
say "podman-compose up (secure)"
(cd "$SRC" && podman-compose -p "$P" -f deploy/compose.yaml down -v -t 2 >/dev/null 2>&1)   # part 3's mission, ended
unset SWARM_SCENARIO SWARM_ROUND_PERIOD_MS   # the default scenario, as in part 2
S=${T}s
"$SRC/deploy/security/make-pki.sh" --dir "$WORK/pki" --drones 10 > "$WORK/pki.log" 2>&1 || { tail -5 "$WORK/pki.log"; fail "make-pki.sh"; }
chown -R 10001 "$WORK/pki"   # the image's user reads its key
t0=$(now)
(cd "$SRC" && SWARM_PKI="$WORK/pki" podman-compose -p "$S" -f deploy/compose.secure.yaml up -d > "$WORK/compose-secure.log" 2>&1) ||
  { tail -20 "$WORK/compose-secure.log"; fail "secure compose up"; }
formation=$(podman ps -aq --filter "label=io.podman.compose.project=$S" --filter "label=com.docker.compose.service=formation")
[[ -n $formation ]] || fail "secure compose started no formation container"
rc=$(timeout 150 podman wait "$formation") || fail "secure compose: the formation did not finish within 150 s"
secure_s=$(since "$t0")
podman logs "$formation" > "$WORK/compose-secure-formation.log" 2>&1
[[ $rc == 0 ]] || { tail -20 "$WORK/compose-secure-formation.log"; fail "secure compose: swarm-formation exited $rc"; }
secure_rounds=$(grep -c 'event=round ' "$WORK/compose-secure-formation.log")
# (On a mismatch, what the formation heard and when says which drone or link was late.)
[[ $secure_rounds == "$sim_rounds" ]] ||
  { grep -E "event=(drone_joined|drone_added|positioning_joined|muster|round |round_late|drone_lost|authentication)|muster_timeout" \
      "$WORK/compose-secure-formation.log" | head -40
    keep=/tmp/swarm-podman-$T; mkdir -p "$keep"; cp "$WORK"/*.log "$keep"/
    for c in $(podman ps -aq --filter "label=io.podman.compose.project=$S"); do
      podman logs "$c" > "$keep/secure-$(podman inspect -f '{{index .Config.Labels "com.docker.compose.service"}}' "$c").log" 2>&1
    done
    fail "secure compose: $secure_rounds rounds, simulate needs $sim_rounds (logs kept in $keep)"; }
! grep -q "authentication_failed" "$WORK/compose-secure-formation.log" || fail "secure compose: a handshake failed"
say "secure compose: $secure_rounds rounds, converged; up to converged ${secure_s} s"
(cd "$SRC" && SWARM_PKI="$WORK/pki" podman-compose -p "$S" -f deploy/compose.secure.yaml down -v -t 2 >/dev/null 2>&1)
echo "PASS"
