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
# Settings (environment or .env): SWARM_IMAGE (default silentswarm:latest), SWARM_DOMAIN_ID
# (default 0), SWARM_SCENARIO (default ../scenarios/cumcm-q1-3.textproto; another scenario needs
# its own drone-N services).

x-participant: &participant
  image: ${SWARM_IMAGE:-silentswarm:latest}
  environment:
    SWARM_DOMAIN_ID: ${SWARM_DOMAIN_ID:-0}
    FASTRTPS_DEFAULT_PROFILES_FILE: /opt/silentswarm/share/silentswarm/fastdds/discovery-client.xml
  volumes:
    - ${SWARM_SCENARIO:-../scenarios/cumcm-q1-3.textproto}:/mission/scenario.textproto:ro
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
  restart: "no"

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
    command: ["swarm-formation", "--scenario", "/mission/scenario.textproto"]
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
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "0"]
  drone-1:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "1"]
  drone-2:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "2"]
  drone-3:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "3"]
  drone-4:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "4"]
  drone-5:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "5"]
  drone-6:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "6"]
  drone-7:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "7"]
  drone-8:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "8"]
  drone-9:
    <<: *participant
    command: ["swarm-drone", "--scenario", "/mission/scenario.textproto", "--id", "9"]

networks:
  swarm: {}
