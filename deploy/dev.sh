#!/usr/bin/env bash
# tacit developer entry point: installs what is missing, configures, builds, and runs.
#   bash deploy/dev.sh setup   install missing Debian packages, configure and build into build/
#   bash deploy/dev.sh demo    setup, then the main job (see README "Quick start")
#   bash deploy/dev.sh test    setup, then the whole test suite (ctest)
# Environment: BUILD_DIR (default build), BUILD_TYPE (default Release, built with -O2 — GCC 12's
# -O3 raises false -Wrestrict warnings in libstdc++; RelWithDebInfo adds debug info at a higher
# compile time), JOBS (default: nproc), CI=true turns on -Werror.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$here/build}
jobs=${JOBS:-$(nproc)}
build_type=${BUILD_TYPE:-Release}

# Debian 12 packages the build, the tests and the tools need.
packages=(
  cmake ninja-build g++ pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libboost-dev libspdlog-dev catch2 libyaml-cpp-dev libcli11-dev libsystemd-dev
  nlohmann-json3-dev libsodium-dev
  iproute2 procps
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local cmd="apt-get install -y --no-install-recommends ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "tacit: missing Debian packages. Run as root:" >&2
    echo "  apt-get update && $cmd" >&2
    exit 1
  fi
  echo "tacit: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  $cmd
}

configure_and_build() {
  local werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  if [ ! -f "$build_dir/build.ninja" ]; then
    cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
      -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DTACIT_WERROR=$werror
  else
    cmake "$build_dir" -DTACIT_WERROR=$werror -DCMAKE_BUILD_TYPE="$build_type" >/dev/null
  fi
  cmake --build "$build_dir" -j "$jobs"
}

cmd=${1:-setup}
case "$cmd" in
  setup)
    install_missing
    configure_and_build
    ;;
  demo)
    install_missing
    configure_and_build
    shift || true
    exec "$build_dir/bin/tacit-exchange" --shaper "$here/deploy/shaper/spl.yaml" "$@"
    ;;
  test)
    install_missing
    configure_and_build
    cd "$build_dir"
    exec ctest --output-on-failure -j "$jobs" --timeout 300
    ;;
  *)
    echo "usage: bash deploy/dev.sh setup|demo|test" >&2
    exit 2
    ;;
esac
