#!/usr/bin/env bash
# Installs the Debian 12 packages plan3d builds and runs with, if any is missing.
# Sourced by tools/demo and tools/test. Needs root (or sudo) only when something is missing.
PLAN3D_APT_PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libtbb-dev libembree-dev liboctomap-dev libompl-dev libassimp-dev
  nlohmann-json3-dev libcli11-dev libspdlog-dev libnanoflann-dev coinor-libcbc-dev libpng-dev
  cyclonedds-dev cyclonedds-tools catch2 iproute2
  openssl libgdal-dev gdal-bin libgeographiclib-dev
)
# Only for tools/fuzz (installed on demand there): clang with its libFuzzer + sanitizer runtimes.
PLAN3D_FUZZ_APT_PACKAGES=(clang-14 libclang-rt-14-dev)
# Only for tools/test: COLMAP, whose commands docs/FIELD.md names (cli.field_colmap_commands).
PLAN3D_TEST_APT_PACKAGES=(colmap)

# plan3d_install_deps [PACKAGES...]: installs what is missing (default: PLAN3D_APT_PACKAGES).
plan3d_install_deps() {
  local missing=()
  local p
  local wanted=("$@")
  [ ${#wanted[@]} -gt 0 ] || wanted=("${PLAN3D_APT_PACKAGES[@]}")
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "plan3d: installing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "plan3d: need root (or sudo) to install: ${missing[*]}" >&2; return 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq || { echo "plan3d: apt-get update failed" >&2; return 1; }
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null ||
    { echo "plan3d: apt-get install failed for: ${missing[*]}" >&2; return 1; }
}

# plan3d_configure BUILD_DIR [cmake args...]: configures a Release build once (Ninja, ccache).
plan3d_configure() {
  local dir=$1
  shift
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S "$PLAN3D_ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null ||
      { echo "plan3d: cmake configure failed" >&2; return 1; }
  elif [ $# -gt 0 ]; then
    cmake -S "$PLAN3D_ROOT" -B "$dir" "$@" >/dev/null || return 1
  fi
}
