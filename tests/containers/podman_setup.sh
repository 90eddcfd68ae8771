#!/usr/bin/env bash
# Prepares rootful podman on Debian 12 for the container tests (docs/operations.md, "Containers"):
#  - the packages (podman with runc: crun rejects this kernel's hybrid cgroups),
#  - a containers.conf with runc, netavark and rlimits within the VM's hard limits (podman's
#    defaults exceed them), written to $1/containers.conf; callers export CONTAINERS_CONF to use it,
#  - the base image debian:bookworm, built locally with debootstrap because no image registry is
#    reachable here, tagged so that `FROM debian:bookworm` resolves without pulling.
# Every step is skipped when its result is already present.
#   podman_setup.sh CONF_DIR
set -euo pipefail
CONF_DIR=$1
PACKAGES=(podman runc netavark aardvark-dns catatonit iptables debootstrap podman-compose)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "podman_setup: installing ${missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

mkdir -p "$CONF_DIR"
cat > "$CONF_DIR/containers.conf" <<CONF
[containers]
default_ulimits = ["nofile=$(ulimit -Hn):$(ulimit -Hn)", "nproc=32768:32768"]
[engine]
runtime = "runc"
[network]
network_backend = "netavark"
CONF
export CONTAINERS_CONF=$CONF_DIR/containers.conf

if ! podman image exists docker.io/library/debian:bookworm; then
  if ! podman image exists localhost/debian:bookworm; then
    echo "podman_setup: building the debian:bookworm base image with debootstrap"
    rootfs=$(mktemp -d /tmp/swarm-rootfs-XXXX)
    trap 'rm -rf "$rootfs"' EXIT
    mirror=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources)
    debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >/dev/null
    cp /etc/apt/sources.list.d/debian.sources "$rootfs/etc/apt/sources.list.d/"
    rm -f "$rootfs/etc/apt/sources.list"
    rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*   # as a registry image ships
    tar -C "$rootfs" -c . | podman import --change 'CMD ["/bin/bash"]' - localhost/debian:bookworm >/dev/null
  fi
  podman tag localhost/debian:bookworm docker.io/library/debian:bookworm
fi
echo "podman_setup: ready ($(podman --version), runtime runc)"
