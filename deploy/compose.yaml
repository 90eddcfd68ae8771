# SilentSwarm mission with compose: a Fast DDS discovery server, swarm-positioning,
# swarm-formation and the ten drones of scenarios/cumcm-q1-3.textproto, one container each.
#   docker build -f deploy/docker/Dockerfile -t silentswarm .
#   docker compose -f deploy/compose.yaml up          (or: podman-compose -f deploy/compose.yaml up)
# swarm-formation starts last and exits 0 once the formation converged (1 failed); `down` ends the rest.
#
# One user-defined network; every participant is a client of the discovery server (the
# discovery-client profile names it `discovery-server`, resolved by the network's DNS) and talks
# UDP only: no multicast, no shared memory across containers. The scenario is mounted read-only.
# Each service beats its health file; `swarmctl health` is its health check.
#
# Restarts (docs/operations.md "Faults"): a service that dies (exits non-zero: a crash, SIGKILL, an OOM kill) is
# restarted by the engine and rejoins the running mission. swarm-formation and the drones keep a
# state file on the `mission-state` volume (round, beliefs, emissions, membership; rounds taken
# part in, commands flown) and continue from it; positioning rebuilds its window from the topics'
# history. The formation is restarted at most 3 times: its exit 1 is also "mission failed", and a
# failed mission restarted from its state ends again at once. `down -v` discards the mission's
# state: a plain `down` followed by `up` resumes the old mission (drones would wait for rounds
# after the ones they remember).
#
# Settings (environment or .env): SWARM_IMAGE (default silentswarm:latest), SWARM_DOMAIN_ID
# (default 0), SWARM_SCENARIO (default ../scenarios/cumcm-q1-3.textproto; another scenario needs
# its own drone-N services), SWARM_ROUND_PERIOD_MS (default 0: rounds as fast as they complete).

x-participant: &participant
  image: ${SWARM_IMAGE:-silentswarm:latest}
  environment:
    SWARM_DOMAIN_ID: ${SWARM_DOMAIN_ID:-0}
    FASTRTPS_DEFAULT_PROFILES_FILE: /opt/silentswarm/share/silentswarm/fastdds/discovery-client.xml
  volumes:
    - ${SWARM_SCENARIO:-../scenarios/cumcm-q1-3.textproto}:/mission/scenario.textproto:ro
    - mission-state:/state
  networks: [swarm]
  depends_on:
    discovery-server:
      condition: service_healthy
  healthcheck:
    test: ["CMD", "swarmctl", "health", "--max-age", "5"]
    interval: 5s
    timeout: 3s
    retries: 3
    start_period: 10s
  init: true   # PID 1 that forwards SIGTERM and reaps
  restart: on-failure

services:
  discovery-server:
    image: ${SWARM_IMAGE:-silentswarm:latest}
    command: ["fast-discovery-server", "-i", "0", "-p", "11811"]
    networks: [swarm]
    init: true   # the server has no SIGTERM handler; as PID 1 it would ignore `down`
    # Listening on UDP 11811 (0x2E23) in the container's own network namespace.
    healthcheck:
      test: ["CMD-SHELL", "grep -qi ':2E23 ' /proc/net/udp"]
      interval: 2s
      timeout: 2s
      retries: 10
    restart: unless-stopped

  positioning:
    <<: *participant
    command: ["swarm-positioning", "--scenario", "/mission/scenario.textproto"]

  # Last: the first round then finds every drone of the scenario (late drones would still join).
  formation:
    <<: *participant
    command: ["swarm-formation", "--scenario", "/mission/scenario.textproto", "--state-file", "/state/formation.json",
              "--round-period-ms", "${SWARM_ROUND_PERIOD_MS:-0}"]
    restart: on-failure:3
    depends_on:
      discovery-server:
        condition: service_healthy
      positioning:
        condition: service_healthy
      drone-0:
        condition: service_healthy
      drone-1:
        condition: service_healthy
      drone-2:
        condition: service_healthy
      drone-3:
        condition: service_healthy
      drone-4:
        condition: service_healthy
      drone-5:
        condition: service_healthy
      drone-6:
        condition: service_healthy
      drone-7:
        condition: service_healthy
      drone-8:
        condition: service_healthy
      drone-9:
        condition: service_healthy

  drone-0:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "0", "--state-file", "/state/drone-0.json"]
  drone-1:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "1", "--state-file", "/state/drone-1.json"]
  drone-2:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "2", "--state-file", "/state/drone-2.json"]
  drone-3:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "3", "--state-file", "/state/drone-3.json"]
  drone-4:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "4", "--state-file", "/state/drone-4.json"]
  drone-5:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "5", "--state-file", "/state/drone-5.json"]
  drone-6:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "6", "--state-file", "/state/drone-6.json"]
  drone-7:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "7", "--state-file", "/state/drone-7.json"]
  drone-8:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "8", "--state-file", "/state/drone-8.json"]
  drone-9:
    <<: *participant
    command: ["swarm-drone-sim", "--scenario", "/mission/scenario.textproto", "--id", "9", "--state-file", "/state/drone-9.json"]

networks:
  swarm: {}

volumes:
  mission-state: {}
