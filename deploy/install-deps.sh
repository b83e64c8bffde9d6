#!/usr/bin/env bash
# Installs every Debian 12 package ftwire needs to build, test and run.
# Single source of the package list: used by the README, .ci/run and docker/Dockerfile.
# Idempotent and quiet when everything is already installed.
#
# usage: deploy/install-deps.sh [GROUP ...]     (no group: all of them, what CI and the README use)
#        deploy/install-deps.sh --list [GROUP ...]   print the packages, install nothing
# groups:
#   build   compiler, CMake, Fast DDS, fastddsgen, the libraries the services link
#           (what docker/Dockerfile's build stage installs; also fast-discovery-server; openssl
#           for deploy/security/make-pki.sh)
#   torch   LibTorch (FTWIRE_WITH_TORCH=ON: common/learning, the learned models and backend)
#   lint    clang-format, clang-tidy, clang (clang++ -E keys the clang-tidy cache)
#   test    GoogleTest, Google Benchmark; Node.js and npm (the build fetches the live view's three.js
#           and the view tests' Foxglove client from the npm registry; an npm that came with another
#           nodejs package counts as installed); Cyclone DDS and its idlc (the second DDS vendor of
#           the ROS 2 interop tests, tests/integration/ros2_interop); clang and its compiler-rt
#           (libFuzzer, ASan, UBSan) for the fuzz_smoke test (tests/fuzz/run.sh)
#   e2e     network namespaces for deploy/launch-netns.sh, Docker engine, docker-compose (v1) and
#           debootstrap for the e2e_compose test (docker/base-image.sh); chromium (headless, the
#           live-view page test)
set -euo pipefail

declare -A GROUPS_PKGS=(
  [build]="cmake ninja-build g++ pkg-config
           libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
           libeigen3-dev libsundials-dev libompl-dev libfcl-dev libccd-dev
           libboost-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-program-options-dev
           libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev libzstd-dev
           openssl"
  [torch]="libtorch-dev"
  [lint]="clang-format clang-tidy clang"
  [test]="libgtest-dev libgmock-dev libbenchmark-dev nodejs npm cyclonedds-dev cyclonedds-tools
          clang libclang-rt-14-dev"
  [e2e]="iproute2 procps docker.io docker-compose debootstrap chromium"
)
ALL_GROUPS=(build torch lint test e2e)

list=0
groups=()
for arg in "$@"; do
  case "$arg" in
    --list) list=1 ;;
    -h | --help) sed -n '2,18p' "$0"; exit 0 ;;
    *)
      [[ -n "${GROUPS_PKGS[$arg]+x}" ]] || {
        echo "install-deps: unknown group '$arg' (groups: ${ALL_GROUPS[*]})" >&2
        exit 2
      }
      groups+=("$arg")
      ;;
  esac
done
[[ ${#groups[@]} -gt 0 ]] || groups=("${ALL_GROUPS[@]}")

PACKAGES=()
for g in "${groups[@]}"; do
  for p in ${GROUPS_PKGS[$g]}; do PACKAGES+=("$p"); done  # word splitting on purpose
done
if [[ "$list" == 1 ]]; then
  printf '%s\n' "${PACKAGES[@]}"
  exit 0
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if [[ "$p" == npm ]] && command -v npm >/dev/null 2>&1; then continue; fi
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
log="$(mktemp /tmp/install-deps.XXXXXX.log)"
if ! { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  tail -n 20 "$log" >&2
  echo "install-deps: apt-get failed (last lines above, full log $log)" >&2
  exit 1
fi
rm -f "$log"
echo "install-deps: done"
