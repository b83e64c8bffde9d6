#!/usr/bin/env bash
# Stages the build context of docker/Dockerfile.prebuilt from an already built CMake build tree
# (no compile): `cmake --install BUILD_DIR --strip` (services, CLI, Fast DDS profiles, scenes)
# into CONTEXT/stage/opt/ftwire, this host's fast-discovery-server, the Debian packages their
# shared libraries come from (docker/runtime-setup.sh packages), the healthcheck, deploy/config
# and the Dockerfile itself. CONTEXT (empty, or staged here before: it is emptied first) must
# lie outside the source tree, whose .dockerignore does not apply to it.
#
# usage: docker/stage-prebuilt.sh BUILD_DIR CONTEXT [--cmake CMAKE]
#   then: docker build -f CONTEXT/Dockerfile.prebuilt -t ftwire:ci CONTEXT
# The image's base is debian:12, so the binaries must be built on Debian 12 against Debian's
# packages (checked); elsewhere build docker/Dockerfile.
# Exit: 0 staged, 1 failure (one line says why), 2 usage.
set -euo pipefail

die() { echo "stage-prebuilt.sh: $*" >&2; exit 1; }
usage() { echo "stage-prebuilt.sh: usage: stage-prebuilt.sh BUILD_DIR CONTEXT [--cmake CMAKE]" >&2; exit 2; }

cmake_cmd="cmake" args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --cmake) [[ $# -ge 2 ]] || usage; cmake_cmd="$2"; shift 2 ;;
    -h | --help) sed -n '2,13p' "$0"; exit 0 ;;
    -*) echo "stage-prebuilt.sh: unknown option '$1'" >&2; exit 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
[[ ${#args[@]} == 2 ]] || usage
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(cd "$here/.." && pwd)"
build="${args[0]}" ctx="${args[1]}"
[[ -f "$build/CMakeCache.txt" && -f "$build/cmake_install.cmake" ]] || die "'$build' is not a configured CMake build tree"
build="$(cd "$build" && pwd)"
# shellcheck disable=SC1091
os="$(. /etc/os-release 2>/dev/null && echo "${ID:-?} ${VERSION_ID:-?}")" || os="unknown"
[[ "$os" == "debian 12" ]] || die "binaries built on '$os', the image is Debian 12: build docker/Dockerfile instead"
ds="$(command -v fast-discovery-server)" || die "fast-discovery-server not found (package fastdds-tools)"

ctx="$(realpath -m "$ctx")"
case "$ctx/" in "$src"/*) die "context '$ctx' is inside the source tree $src (choose a directory outside it)" ;; esac
# Emptied first: only a directory that is empty or staged here before.
if [[ -d "$ctx" && -n "$(ls -A "$ctx")" && ! -f "$ctx/.ftwire-stage" ]]; then
  die "context '$ctx' is not empty and was not staged by stage-prebuilt.sh"
fi
rm -rf "$ctx"
mkdir -p "$ctx"
: >"$ctx/.ftwire-stage"
"$cmake_cmd" --install "$build" --prefix "$ctx/stage/opt/ftwire" --strip >"$ctx/install.log" 2>&1 ||
  die "cmake --install $build failed: $(tail -n 1 "$ctx/install.log")"
for b in ftwire ftwire-sim ftwire-sensing ftwire-shape ftwire-identify ftwire-plan ftwire-arm; do
  [[ -x "$ctx/stage/opt/ftwire/bin/$b" ]] || die "$b not installed from $build (is it built?)"
done
install -D -m 0755 "$ds" "$ctx/stage/usr/local/bin/fast-discovery-server"
bash "$here/runtime-setup.sh" packages "$ctx/stage/opt/ftwire" "$ctx/runtime-packages.txt" "$ds" >"$ctx/packages.log" ||
  die "runtime packages of $build's binaries (above)"
install -D -m 0644 "$ctx/runtime-packages.txt" "$ctx/stage/opt/ftwire/share/ftwire/runtime-packages.txt"
cp "$here/runtime-setup.sh" "$here/healthcheck.sh" "$here/Dockerfile.prebuilt" "$ctx/"
cp -r "$src/deploy/config" "$ctx/config"
rm -f "$ctx/install.log" "$ctx/packages.log"
echo "stage-prebuilt.sh: staged $build in $ctx ($(du -sh "$ctx" | cut -f1), $(wc -l <"$ctx/runtime-packages.txt") runtime packages)"
