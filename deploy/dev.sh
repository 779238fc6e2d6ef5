#!/usr/bin/env bash
# tacit developer entry point: installs what is missing, configures, builds, and runs.
#   bash deploy/dev.sh deps    install missing Debian packages only (those of fuzz too)
#   bash deploy/dev.sh setup   install missing Debian packages, configure and build into build/
#   bash deploy/dev.sh demo    setup, then the main job (see README "Quick start")
#   bash deploy/dev.sh test    setup, then the whole test suite (ctest)
#   bash deploy/dev.sh asan    the test suite under ASan+UBSan (gcc) in build-asan/ (all but the
#                              whole-team real-time tests, label team: see sanitizer_suite)
#   bash deploy/dev.sh tsan    the whole test suite under TSan (gcc) in build-tsan/
#   bash deploy/dev.sh fuzz [SECONDS]  the libFuzzer targets (clang) in build-fuzz/, each for
#                              SECONDS (default 30) over its corpus; a finding fails the command
# (asan/tsan/fuzz: presets in CMakePresets.json; commands and results in docs/reliability.md)
# Environment: BUILD_DIR (default build), BUILD_TYPE (default Release, built with -O2 — GCC 12's
# -O3 raises false -Wrestrict warnings in libstdc++; RelWithDebInfo adds debug info at a higher
# compile time), JOBS (default: nproc), CI=true turns on -Werror and a unity build of every tree
# (build/, the sanitizer and fuzz trees: CMAKE_UNITY_BUILD, below).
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
  iproute2 procps openssl
)
# Only `fuzz` needs these (libFuzzer and the sanitizer runtimes of clang).
fuzz_packages=(clang libclang-rt-14-dev)

install_missing() {
  local missing=()
  for p in "${packages[@]}" "$@"; do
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

# CI builds each tree once from scratch: a unity build there compiles the sources of a target in
# batches of 8 per TU, so the heavy headers (Fast DDS, Boost.Geometry, spdlog, ...) are parsed
# once per batch instead of once per file (docs/reliability.md, "CI time"). Developers keep one
# TU per file: an edit recompiles one file, not its batch.
unity=OFF
[ "${CI:-}" = "true" ] && unity=ON

# The test sources (not the code under test, which stays at -O2) are compiled at -Og: 0.5-0.8x
# of their -O2 compile time (docs/reliability.md, "CI time").
configure_and_build() {
  local werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  if [ ! -f "$build_dir/build.ninja" ]; then
    cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
      -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DTACIT_WERROR=$werror -DCMAKE_UNITY_BUILD=$unity \
      -DTACIT_TEST_COMPILE_OPTIONS=-Og
  else
    cmake "$build_dir" -DTACIT_WERROR=$werror -DCMAKE_BUILD_TYPE="$build_type" \
      -DCMAKE_UNITY_BUILD=$unity -DTACIT_TEST_COMPILE_OPTIONS=-Og >/dev/null
  fi
  cmake --build "$build_dir" -j "$jobs"
}

# Configures (preset $1, binary dir $here/build-$1), builds everything, runs ctest with the
# preset's sanitizer options. -Werror comes from the preset (on, as in CI).
sanitizer_suite() {
  local preset=$1
  install_missing
  cd "$here"
  cmake --preset "$preset" -DCMAKE_UNITY_BUILD=$unity >/dev/null
  cmake --build "$here/build-$preset" -j "$jobs"
  # Under ASan the whole-team real-time tests (label `team`: tacit team-up, 4-5 daemons and the
  # live simulator with rejoin bounds of seconds) are left out: they run in the plain suite
  # (`test`), and their timing bounds are for -O2 daemons, not 2-3x slower instrumented ones
  # (one failed at load 6 in CI, docs/reliability.md "CI time"). tacitd itself still runs under
  # ASan as child processes (test_tacitd_process, _netns, DDS Security). TSan runs everything.
  local exclude=()
  [ "$preset" = asan ] && exclude=(-LE team)
  exec ctest --preset "$preset" -j "$jobs" "${exclude[@]}"
}

# Builds the fuzz targets and runs each for $1 seconds (default 30) over its seed corpus in the
# repository (tests/fuzz/corpus/<target>, read only) plus a corpus of its own in
# build-fuzz/fuzz/corpus/<target> (new inputs land there). A crash, leak, UB report, timeout or
# oracle failure stops the command with libFuzzer's exit code; the input is saved as
# build-fuzz/fuzz/artifacts/<target>-crash-<sha1>.
fuzz_all() {
  local seconds=${1:-30}
  install_missing "${fuzz_packages[@]}"
  cd "$here"
  cmake --preset fuzz -DCMAKE_UNITY_BUILD=$unity >/dev/null
  cmake --build "$here/build-fuzz" -j "$jobs" --target tacit_fuzzers
  local out=$here/build-fuzz/fuzz
  mkdir -p "$out/artifacts"
  for t in fuzz_decode_event fuzz_daemon_config fuzz_shaper_profile; do
    local dict=()
    [ -f "$here/tests/fuzz/$t.dict" ] && dict=(-dict="$here/tests/fuzz/$t.dict")
    mkdir -p "$out/corpus/$t"
    echo "tacit: fuzzing $t for ${seconds}s" >&2
    local log=$out/$t.log rc=0
    # Shorter malloc stacks and a 16 MB quarantine: 1.5x the executions per second and a sixth
    # of the memory on the YAML targets (docs/reliability.md "Commands").
    ASAN_OPTIONS=${ASAN_OPTIONS:-malloc_context_size=2:quarantine_size_mb=16} \
      "$out/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$out/artifacts/$t-" "${dict[@]}" "$out/corpus/$t" \
      "$here/tests/fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
    if [ "$rc" -ne 0 ]; then
      tail -n 60 "$log" >&2
      echo "tacit: $t failed (exit $rc), full log: $log" >&2
      exit 1
    fi
    grep -E '^#[0-9]+[[:space:]]+DONE|^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$log" >&2 || true
  done
}

cmd=${1:-setup}
case "$cmd" in
  deps)
    install_missing "${fuzz_packages[@]}"
    ;;
  setup)
    install_missing
    configure_and_build
    ;;
  demo)
    install_missing
    configure_and_build
    shift || true
    # A team of 5 tacitd over Cyclone DDS through the SPL shaper, fed by the live simulator, 60 s
    # (docs/cli.md "tacit team-up"); extra arguments override, e.g. --transport mixed.
    exec "$build_dir/bin/tacit" team-up --robots 5 --transport cyclonedds --duration 60 "$@"
    ;;
  test)
    install_missing
    configure_and_build
    cd "$build_dir"
    exec ctest --output-on-failure -j "$jobs" --timeout 300
    ;;
  asan | tsan)
    sanitizer_suite "$cmd"
    ;;
  fuzz)
    fuzz_all "${2:-30}"
    ;;
  *)
    echo "usage: bash deploy/dev.sh deps|setup|demo|test|asan|tsan|fuzz [SECONDS]" >&2
    exit 2
    ;;
esac
