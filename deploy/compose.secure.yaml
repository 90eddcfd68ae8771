# SilentSwarm mission with compose, secure (DDS Security: docs/operations.md "Security"): swarm-positioning,
# swarm-formation and the ten drones of scenarios/cumcm-q1-3.textproto, one container each, every
# participant authenticated with its own certificate, its permissions checked, its topics encrypted.
#   deploy/security/make-pki.sh --dir deploy/security/pki --drones 10      (once; keep pki/ private)
#   chown -R 10001 deploy/security/pki     (the image runs as user swarm, uid 10001; keys are mode 600)
#   docker build -f deploy/docker/Dockerfile -t silentswarm .
#   docker compose -f deploy/compose.secure.yaml up       (or: podman-compose -f deploy/compose.secure.yaml up)
#
# No discovery server: Fast DDS supports a discovery server together with DDS Security only from
# 2.10, and Debian's is 2.9.1. Participants discover each other by simple discovery (multicast on the
# compose's own network, deploy/fastdds/network.xml). The PKI is mounted read-only at /pki; each
# service picks its identity by role and id (drone-N, positioning, formation). Restarts and state as
# in compose.yaml. Settings: SWARM_IMAGE, SWARM_DOMAIN_ID, SWARM_SCENARIO, SWARM_ROUND_PERIOD_MS as
# there, SWARM_PKI (default ./security/pki). Run by the podman_mission test (part 4).

x-participant: &participant
  image: ${SWARM_IMAGE:-silentswarm:latest}
  environment:
    SWARM_DOMAIN_ID: ${SWARM_DOMAIN_ID:-0}
    FASTRTPS_DEFAULT_PROFILES_FILE: /opt/silentswarm/share/silentswarm/fastdds/network.xml
    SWARM_SECURITY_DIR: /pki
  volumes:
    - ${SWARM_SCENARIO:-../scenarios/cumcm-q1-3.textproto}:/mission/scenario.textproto:ro
    - ${SWARM_PKI:-./security/pki}:/pki:ro
    - mission-state:/state
  networks: [swarm]
  healthcheck:
    test: ["CMD", "swarmctl", "health", "--max-age", "5"]
    interval: 5s
    timeout: 3s
    retries: 3
    start_period: 10s
  init: true
  restart: on-failure

services:
  positioning:
    <<: *participant
    command: ["swarm-positioning", "--scenario", "/mission/scenario.textproto"]

  formation:
    <<: *participant
    command: ["swarm-formation", "--scenario", "/mission/scenario.textproto", "--state-file", "/state/formation.json",
              "--round-period-ms", "${SWARM_ROUND_PERIOD_MS:-0}"]
    restart: on-failure:3
    depends_on:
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
