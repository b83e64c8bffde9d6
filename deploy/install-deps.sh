#!/usr/bin/env bash
# Installs every Debian 12 package ftwire needs to build, test and run.
# Single source of the package list: used by the README, .ci/run and docker/Dockerfile.
# Idempotent and quiet when everything is already installed.
set -euo pipefail

PACKAGES=(
  # toolchain
  cmake ninja-build g++ pkg-config clang-format clang-tidy
  # middleware
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # numerics, solvers, planning, collision
  libeigen3-dev libsundials-dev libompl-dev libfcl-dev libccd-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-program-options-dev
  # learned models
  libtorch-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # service plumbing
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  # e2e tooling (network namespaces for the multi-host launcher)
  iproute2 procps
)

missing=()
for p in "${PACKAGES[@]}"; do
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
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
