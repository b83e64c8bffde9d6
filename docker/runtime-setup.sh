#!/usr/bin/env bash
# The runtime setup of the ftwire image, shared by docker/Dockerfile (runtime stage, from the
# build stage's binaries) and docker/Dockerfile.prebuilt (from binaries built outside the image,
# staged by docker/stage-prebuilt.sh), so that the two images cannot drift:
#
#   runtime-setup.sh packages PREFIX OUT [DISCOVERY_SERVER]
#                                          where the binaries were built (the build stage, or a
#                                          Debian 12 host): the Debian packages that own every
#                                          shared library PREFIX/bin/* and fast-discovery-server
#                                          (DISCOVERY_SERVER, default the one on PATH) load
#                                          (ldd + dpkg-query), one per line, into OUT
#   runtime-setup.sh system LIST           in the runtime image, before the binaries: installs
#                                          the packages of LIST, the non-root user ftwire (uid
#                                          10001) and its state directory /var/lib/ftwire
#   runtime-setup.sh finish                in the runtime image, after the binaries are in
#                                          /opt/ftwire, /usr/local/bin/fast-discovery-server and
#                                          the healthcheck in /opt/ftwire/bin/ftwire-healthcheck:
#                                          /etc/ftwire/{dds,scenes} links, permissions, and a
#                                          check that every shared library resolves
# Exit: 0 done, 1 failure (one line says why), 2 usage.
set -euo pipefail

die() { echo "runtime-setup.sh: $*" >&2; exit 1; }
usage() { echo "runtime-setup.sh: usage: runtime-setup.sh packages PREFIX OUT [DISCOVERY_SERVER] | system LIST | finish" >&2; exit 2; }

discovery_server() {  # the discovery server binary of this system
  local p
  for p in /usr/local/bin/fast-discovery-server /usr/bin/fast-discovery-server; do
    [[ -x "$p" ]] && { echo "$p"; return 0; }
  done
  command -v fast-discovery-server || die "fast-discovery-server not found (package fastdds-tools)"
}

cmd_packages() {
  local prefix="$1" out="$2" ds="${3:-}" bins=() libs lib real owner found p
  [[ -d "$prefix/bin" ]] || die "no $prefix/bin"
  command -v dpkg-query >/dev/null || die "dpkg-query not found: the package list needs a Debian system"
  [[ -n "$ds" ]] || ds="$(discovery_server)"
  [[ -x "$ds" ]] || die "discovery server '$ds' not found"
  bins=("$prefix"/bin/* "$ds")
  local ldd_out
  ldd_out="$(ldd "${bins[@]}" 2>&1)" || die "ldd failed: $(tr '\n' ' ' <<<"$ldd_out" | cut -c1-300)"
  # "not found": a library this system does not have; no package list from here.
  if grep -q 'not found' <<<"$ldd_out"; then
    die "unresolved shared libraries: $(awk '/not found/ { print $1 }' <<<"$ldd_out" | sort -u | tr '\n' ' ')"
  fi
  libs="$(awk '$2 == "=>" && $3 ~ /^\// { print $3 }' <<<"$ldd_out" | sort -u)"
  [[ -n "$libs" ]] || die "ldd lists no shared libraries for $prefix/bin/*"
  local pkgs=""
  while read -r lib; do
    real="$(readlink -f "$lib")"
    found=""
    # dpkg knows a library under /lib or /usr/lib (merged /usr): try both.
    # (one dpkg-query for the candidates: each call reads the whole file database)
    owner="$(dpkg-query -S "$lib" "$real" "/usr$lib" "${lib#/usr}" "${real#/usr}" 2>/dev/null | head -n 1)" || true
    [[ -n "$owner" ]] && found="${owner%%:*}"
    [[ -n "$found" ]] || die "no Debian package owns $lib (the image installs its libraries from Debian packages)"
    pkgs+="$found"$'\n'
  done <<<"$libs"
  mkdir -p "$(dirname "$out")"
  printf '%s' "$pkgs" | sort -u >"$out"
  echo "runtime-setup.sh: $(wc -l <"$out") runtime packages: $(tr '\n' ' ' <"$out")"
}

cmd_system() {
  local list="$1"
  [[ -s "$list" ]] || die "package list '$list' missing or empty"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || die "apt-get update failed"
  xargs -a "$list" apt-get install -y -qq --no-install-recommends >/dev/null ||
    die "apt-get install of the runtime packages failed ($(tr '\n' ' ' <"$list"))"
  rm -rf /var/lib/apt/lists/*
  # Non-root user; identify's state lives in /var/lib/ftwire (a named volume in compose, which
  # takes this directory's owner when it is first created).
  groupadd --system --gid 10001 ftwire
  useradd --system --uid 10001 --gid ftwire --home-dir /var/lib/ftwire --shell /usr/sbin/nologin ftwire
  mkdir -p /var/lib/ftwire /etc/ftwire
  chown ftwire:ftwire /var/lib/ftwire
}

cmd_finish() {
  local b missing
  for b in ftwire ftwire-sim ftwire-sensing ftwire-shape ftwire-identify ftwire-plan ftwire-arm ftwire-healthcheck; do
    [[ -f "/opt/ftwire/bin/$b" ]] || die "/opt/ftwire/bin/$b missing"
  done
  [[ -x /usr/local/bin/fast-discovery-server ]] || die "/usr/local/bin/fast-discovery-server missing"
  [[ -d /opt/ftwire/share/ftwire/dds && -d /opt/ftwire/share/ftwire/scenes ]] ||
    die "/opt/ftwire/share/ftwire/{dds,scenes} missing"
  [[ -f /etc/ftwire/config/ftwire.yaml ]] || die "/etc/ftwire/config/ftwire.yaml missing"
  # Profiles and scenes are installed under /opt/ftwire/share/ftwire; /etc/ftwire/{dds,scenes}
  # are the short names the configs and the compose file use.
  ln -sfn /opt/ftwire/share/ftwire/dds /etc/ftwire/dds
  ln -sfn /opt/ftwire/share/ftwire/scenes /etc/ftwire/scenes
  # Only the healthcheck (a chmod of the binaries would copy them into a new layer).
  chmod 0755 /opt/ftwire/bin/ftwire-healthcheck
  for b in /opt/ftwire/bin/*; do [[ -x "$b" ]] || die "$b is not executable"; done
  local bins=() ldd_out
  for b in /opt/ftwire/bin/* /usr/local/bin/fast-discovery-server; do
    [[ "$b" == */ftwire-healthcheck ]] || bins+=("$b")
  done
  ldd_out="$(ldd "${bins[@]}" 2>&1)" || die "ldd failed: $(tr '\n' ' ' <<<"$ldd_out" | cut -c1-300)"
  missing="$(awk '/not found/ { print $1 }' <<<"$ldd_out" | sort -u | tr '\n' ' ')"
  [[ -z "$missing" ]] || die "shared libraries missing in the image: $missing"
}

[[ $# -ge 1 ]] || usage
case "$1" in
  packages) [[ $# == 3 || $# == 4 ]] || usage; cmd_packages "$2" "$3" "${4:-}" ;;
  system) [[ $# == 2 ]] || usage; cmd_system "$2" ;;
  finish) [[ $# == 1 ]] || usage; cmd_finish ;;
  *) usage ;;
esac
