#!/usr/bin/env bash
# Builds the Debian 12 base image (default tag debian:12, the Dockerfile's BASE) from Debian's own
# packages when it is not present locally: for machines that reach a Debian apt mirror but no
# image registry. debootstrap --variant=minbase bookworm from the mirror this machine's apt is
# configured with (read from /etc/apt/sources.list{,.d/*}; override with FTWIRE_APT_MIRROR),
# then `docker import`. No mirror URL lives in the repository; the image's own apt sources are
# the mirror it was built from.
#
# usage: sudo docker/base-image.sh [IMAGE]     (default: debian:12)
#        --force   rebuild even when IMAGE exists
# Exit: 0 image present or built, 1 failure (one line says why).
set -euo pipefail

image="debian:12"
force=0
for arg in "$@"; do
  case "$arg" in
    --force) force=1 ;;
    -h | --help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) echo "base-image.sh: unknown option '$arg'" >&2; exit 2 ;;
    *) image="$arg" ;;
  esac
done
die() { echo "base-image.sh: $*" >&2; exit 1; }

command -v docker >/dev/null || die "docker not found (bash deploy/install-deps.sh installs docker.io)"
docker info >/dev/null 2>&1 || die "no Docker engine answers (start dockerd)"
if [[ "$force" == 0 ]] && docker image inspect "$image" >/dev/null 2>&1; then
  echo "base-image.sh: $image present"
  exit 0
fi
[[ "$(id -u)" == 0 ]] || die "debootstrap needs root"
command -v debootstrap >/dev/null || die "debootstrap not found (bash deploy/install-deps.sh installs it)"

# First URI of an enabled `deb` source for `suite`, one-line (.list) or deb822 (.sources) format.
apt_uri() {
  local suite="$1" f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [[ -r "$f" ]] || continue
    awk -v s="$suite" '$1 == "deb" {
        i = 2; if ($i ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
        if ($(i + 1) == s) { print $i; exit } }' "$f"
  done
  for f in /etc/apt/sources.list.d/*.sources; do
    [[ -r "$f" ]] || continue
    awk -v s="$suite" 'BEGIN { RS = ""; FS = "\n" } {
        types = ""; uris = ""; suites = ""; enabled = "yes"
        for (k = 1; k <= NF; k++) {
          if ($k ~ /^#/) continue
          split($k, kv, ":"); key = tolower(kv[1]); val = substr($k, length(kv[1]) + 2)
          gsub(/^[ \t]+|[ \t]+$/, "", val)
          if (key == "types") types = val; else if (key == "uris") uris = val
          else if (key == "suites") suites = val; else if (key == "enabled") enabled = tolower(val)
        }
        if (enabled == "no" || (" " types " ") !~ / deb /) next
        if ((" " suites " ") ~ (" " s " ")) { split(uris, u, " "); print u[1]; exit } }' "$f"
  done
}

mirror="${FTWIRE_APT_MIRROR:-$(apt_uri bookworm | head -n1)}"
[[ -n "$mirror" ]] || die "no Debian bookworm mirror in /etc/apt/sources.list* (set FTWIRE_APT_MIRROR)"
security="$(apt_uri bookworm-security | head -n1)"

work="$(mktemp -d /tmp/ftwire-base.XXXXXX)"
trap 'rm -rf "$work"' EXIT
root="$work/root"
echo "base-image.sh: debootstrap --variant=minbase bookworm from $mirror (about 1.5 min)"
if ! debootstrap --variant=minbase bookworm "$root" "$mirror" >"$work/debootstrap.log" 2>&1; then
  tail -n 5 "$work/debootstrap.log" >&2
  die "debootstrap failed (log above)"
fi

# apt sources of the image: the same mirror, with updates and (when configured) security.
{
  echo "deb $mirror bookworm main"
  echo "deb $mirror bookworm-updates main"
  [[ -n "$security" ]] && echo "deb $security bookworm-security main"
} >"$root/etc/apt/sources.list"
# What Debian's official images set: no recommends, no caches, no documentation.
cat >"$root/etc/apt/apt.conf.d/90ftwire-docker" <<'EOF'
APT::Install-Recommends "false";
APT::Install-Suggests "false";
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Binary::apt::APT::Keep-Downloaded-Packages "false";
EOF
cat >"$root/etc/dpkg/dpkg.cfg.d/90ftwire-docker" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
EOF
rm -rf "$root"/var/lib/apt/lists/* "$root"/var/cache/apt/*.bin "$root"/var/cache/apt/archives/*.deb \
  "$root"/var/log/*.log "$root"/usr/share/doc/* "$root"/usr/share/man/* "$root"/usr/share/locale/*
# Some maintainer scripts need the folders even without the pages (openjdk's postinst links
# /usr/share/man/man1/java.1.gz with update-alternatives and fails without man1).
mkdir -p "$root"/usr/share/man/man{1..8}
: >"$root/etc/hostname"
: >"$root/etc/resolv.conf"

tar --numeric-owner -C "$root" -c . |
  docker import --change 'ENV LANG=C.UTF-8' --change 'CMD ["bash"]' \
    --message "debootstrap --variant=minbase bookworm (ftwire docker/base-image.sh)" - "$image" >/dev/null ||
  die "docker import failed"
echo "base-image.sh: built $image ($(docker image inspect -f '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1 / 1e6}'))"
