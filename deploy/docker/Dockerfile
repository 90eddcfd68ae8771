# SilentSwarm: one image for every service; the command picks it.
#   docker build -f deploy/docker/Dockerfile -t silentswarm .          (from the repository root)
#   docker run --rm silentswarm swarmctl simulate /opt/silentswarm/share/silentswarm/scenarios/cumcm-q1-3.textproto
#   docker run silentswarm swarm-drone-sim --scenario /scenario.textproto --id 3
#   docker run silentswarm fast-discovery-server -i 0 -p 11811
# deploy/compose.yaml runs a whole mission. Plain Dockerfile syntax: Docker and podman/buildah alike.
# The build stage and the runtime base are independent until the final COPY, so BuildKit (or
# `podman build --jobs 2`) installs the runtime packages while the build stage compiles.
# `--target prebuilt` skips the compile: it takes an install tree from the build context instead
# (opt/silentswarm plus deploy/docker/runtime-packages.txt; tests/containers/podman_mission_test.sh
# stages one from the host's release build, which is the same Debian).

# --- build: the same packages as ./run.sh, the services-only preset, installed to /opt/silentswarm
FROM debian:bookworm AS build
WORKDIR /src
COPY run.sh ./
RUN ./run.sh setup --build-only
COPY . .
RUN cmake --preset deploy -G Ninja -DSWARM_WERROR=OFF \
 && cmake --build --preset deploy \
 && cmake --install build-deploy --prefix /opt/silentswarm --strip \
 && deploy/docker/runtime-packages.sh deploy/docker/runtime-packages.txt /opt/silentswarm/bin/*

# --- base: the binaries' shared libraries (as Debian packages), the discovery server, the user
FROM debian:bookworm AS base
COPY deploy/docker/runtime-packages.txt /tmp/
# fastdds-tools brings fast-discovery-server (and the `fastdds` CLI, hence python3).
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(grep -v '^#' /tmp/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --system --uid 10001 --user-group --create-home --home-dir /home/swarm swarm \
 && install -d -o swarm -g swarm /state
# /state: where the services keep their state files (--state-file); a volume mounted there (compose's
# mission-state) starts as this directory, owned by the service user.
# Containers talk UDP to each other (no shared memory across containers); the compose file switches
# to the discovery-client profile. Services beat SWARM_HEALTH_FILE; `swarmctl health` checks it.
ENV PATH=/opt/silentswarm/bin:$PATH \
    FASTRTPS_DEFAULT_PROFILES_FILE=/opt/silentswarm/share/silentswarm/fastdds/network.xml \
    SWARM_HEALTH_FILE=/tmp/swarm.health
USER swarm
WORKDIR /home/swarm
HEALTHCHECK --interval=5s --timeout=3s --start-period=5s --retries=3 CMD ["swarmctl", "health"]
CMD ["swarmctl", "--help"]

# --- prebuilt: an install tree from the context (no compile)
FROM base AS prebuilt
COPY opt/silentswarm /opt/silentswarm

# --- runtime (the default target): the binaries compiled above
FROM base AS runtime
COPY --from=build /opt/silentswarm /opt/silentswarm
