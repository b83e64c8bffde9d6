#!/bin/sh
# ftwire-healthcheck SERVICE: the container's health test (deploy/docker-compose.yml). Exit 0
# when SERVICE (ftwire-sim, ftwire-plan, …), running in this container, publishes health "ok"
# (or "degraded": serving, with an error reported since it started, e.g. a stale sensor sample)
# on the DDS domain: `ftwire status --json` listens FTWIRE_HEALTH_WAIT seconds (default 2) on
# domain $FTWIRE_DOMAIN through $FTWIRE_DISCOVERY_SERVER (when set), with the transports of
# $FASTRTPS_DEFAULT_PROFILES_FILE, and must see SERVICE with this host name and this
# container's pid of SERVICE in state ok or degraded. A process that runs but does not publish
# health (middleware broken, discovery lost), or reports starting, error or stopping, is
# unhealthy.
# ftwire-healthcheck --discovery-server PORT: exit 0 when a UDP socket is bound to PORT.
set -eu
die() { echo "ftwire-healthcheck: $*"; exit 1; }
[ $# -ge 1 ] || die "usage: ftwire-healthcheck SERVICE | --discovery-server PORT"
if [ "$1" = "--discovery-server" ]; then
  port="$(printf '%04X' "${2:?port}")"
  grep -q "^ *[0-9]*: [0-9A-F]*:$port " /proc/net/udp /proc/net/udp6 2>/dev/null ||
    die "nothing listens on UDP port $2"
  echo "discovery server listening on UDP port $2"
  exit 0
fi
svc="$1"
pid=""
for d in /proc/[0-9]*; do
  if [ "$(cat "$d/comm" 2>/dev/null)" = "$svc" ]; then pid="${d#/proc/}"; break; fi
done
[ -n "$pid" ] || die "$svc is not running in this container"
host="$(cat /proc/sys/kernel/hostname)"
set -- status --json --wait "${FTWIRE_HEALTH_WAIT:-2}" --domain "${FTWIRE_DOMAIN:-0}"
if [ -n "${FTWIRE_DISCOVERY_SERVER:-}" ]; then set -- "$@" --discovery-server "$FTWIRE_DISCOVERY_SERVER"; fi
out="$(ftwire "$@" 2>&1)" || true
state="$(printf '%s\n' "$out" | grep -o "\"service\":\"$svc\",\"host\":\"$host\",\"pid\":$pid,\"state\":\"[a-z?]*\"" |
  sed 's/.*"state":"\([^"]*\)"/\1/' | head -n 1)" || true
case "$state" in
  ok | degraded)
    echo "$svc (pid $pid) $state on DDS domain ${FTWIRE_DOMAIN:-0}"
    exit 0
    ;;
esac
die "$svc (pid $pid) ${state:-not seen} on DDS domain ${FTWIRE_DOMAIN:-0}: $(printf '%s' "$out" | tr '\n' ' ' | cut -c1-300)"
