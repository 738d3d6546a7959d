#!/usr/bin/env bash
# Containers for the plan3d services, with podman (Debian's) and no registry:
#   deploy/container/run.sh image    base image (mmdebstrap) + plan3d image from build/bin/plan3d
#   deploy/container/run.sh up       the compose file's services (mapping, graph, planner, 2 scoring)
#   deploy/container/run.sh down
#   deploy/container/run.sh check    image, up, a plan request from the host, down: exit 0 if it planned
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
state=${PLAN3D_CONTAINER_STATE:-$PWD/build/containers}
mkdir -p "$state"
export CONTAINERS_CONF=$PWD/deploy/container/containers.conf
cat > "$state/storage.conf" <<CONF
[storage]
driver = "overlay"
graphroot = "$state/storage"
runroot = "$state/run"
CONF
export CONTAINERS_STORAGE_CONF=$state/storage.conf
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-0}

need() {
  local missing=()
  for p in podman buildah runc fuse-overlayfs slirp4netns uidmap mmdebstrap docker-compose; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
  fi
}

# The machine's own Debian sources (never a mirror named here): mmdebstrap pastes a file given
# as a mirror into the image's sources list, deb822 or one-line.
debian_sources() {
  local f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [ -s "$f" ] && grep -v '^\s*#' "$f" | grep -q 'bookworm' && grep -qi 'debian' "$f" && echo "$f"
  done
  return 0
}

image() {
  need
  [ -x build/bin/plan3d ] || { echo "build/bin/plan3d missing: run ./tools/demo or ./tools/test first" >&2; exit 1; }
  if ! podman image exists localhost/bookworm-base:latest; then
    mapfile -t sources < <(debian_sources)
    [ ${#sources[@]} -gt 0 ] || { echo "no Debian bookworm sources in /etc/apt" >&2; exit 1; }
    mmdebstrap --variant=minbase --include=ca-certificates bookworm "$state/base.tar" "${sources[@]}"
    podman import --change 'CMD ["/bin/bash"]' "$state/base.tar" localhost/bookworm-base:latest
  fi
  rm -rf "$state/context" && mkdir -p "$state/context"
  cp build/bin/plan3d "$state/context/" && cp -r deploy/cyclonedds deploy/sites "$state/context/"
  podman build --network host -f deploy/container/Containerfile -t localhost/plan3d:latest "$state/context"
}

service_pid=""
api() {
  podman system service --time=0 "unix://$state/podman.sock" &
  service_pid=$!
  for _ in $(seq 100); do [ -S "$state/podman.sock" ] && break; sleep 0.1; done
  export DOCKER_HOST=unix://$state/podman.sock
}
compose() { docker-compose -p plan3d -f deploy/container/compose.yaml "$@"; }

case "${1:-}" in
  image) image ;;
  up) need; api; compose up -d --scale scoring=2; kill "$service_pid" ;;
  down) need; api; compose down; kill "$service_pid" ;;
  check)
    image
    api
    trap 'compose down >/dev/null 2>&1 || true; kill "$service_pid" 2>/dev/null || true' EXIT
    compose up -d --scale scoring=2
    export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml
    build/bin/plan3d call plan --scene builtin:house --budget 150 --candidates 300 --views 10 \
      --width 120 --height 90 --focal 69 --wait-service 60 --out "$state/plan.json"
    build/bin/plan3d echo status --count 8 --timeout 20 | sort -u | head -20
    ;;
  *) sed -n 2,6p "$0"; exit 2 ;;
esac
