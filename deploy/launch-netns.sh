#!/usr/bin/env bash
# Remote planning rehearsed on one machine: two network namespaces joined by a veth pair,
# "robot" (10.77.0.2: the `ftwire plan` client, and the Fast DDS discovery server, as in the
# docker-compose deployment) and "workstation" (10.77.0.1: ftwire-plan), DDS over UDP only
# (deploy/dds/profiles-udp-only.xml: no shared memory, so nothing can cross outside the veth
# link). Everything is removed on exit (also on Ctrl-C or error).
#
# usage: sudo deploy/launch-netns.sh [--bin-dir DIR] [--scene FILE] [--domain N]
#                                    [--discovery-server] [--out plan.json] [--test]
#                                    [-- extra `ftwire plan` arguments]
#   --bin-dir DIR        where ftwire-plan and ftwire are (default: build/release/bin)
#   --scene FILE         scene with a problem: section (default deploy/scenes/narrow_passage.yaml)
#   --domain N           DDS domain id (default 42)
#   --discovery-server   discovery through fast-discovery-server on 10.77.0.2:11811 (robot side,
#                        profile deploy/dds/discovery-server-udp-only.xml) instead of multicast;
#                        the multicast routes are removed, so nothing else can discover
#   --test               run twice (multicast discovery, then the discovery server) and check:
#                        a plan file with waypoints and shapes; `ftwire status` on the robot side
#                        sees ftwire-plan; ftwire-plan maps no Fast DDS shared-memory segment
#                        (the profile applies); before that, a network partition (link down
#                        during a request, then up: partition_test). Exit 77 (skip) without
#                        root or `ip netns`
# Exit: 0 success, 1 failure, 77 skipped (not root / no ip netns).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin_dir="$here/../build/release/bin"
scene="$here/scenes/narrow_passage.yaml"
domain=42
use_ds=0
test_mode=0
out=""
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin-dir) bin_dir="$2"; shift 2 ;;
    --scene) scene="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --discovery-server) use_ds=1; shift ;;
    --out) out="$2"; shift 2 ;;
    --test) test_mode=1; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "launch-netns.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

skip() { echo "launch-netns.sh: skipped: $*"; exit 77; }
[[ "$(id -u)" == 0 ]] || skip "needs root (network namespaces)"
command -v ip >/dev/null || skip "iproute2 'ip' not found"
ip netns list >/dev/null 2>&1 || skip "'ip netns' not available"
for b in ftwire-plan ftwire; do
  [[ -x "$bin_dir/$b" ]] || { echo "launch-netns.sh: $bin_dir/$b not found (--bin-dir)" >&2; exit 1; }
done
profiles="$here/dds/profiles-udp-only.xml"
ds_profile="$here/dds/discovery-server-udp-only.xml"
for f in "$profiles" "$ds_profile" "$scene"; do
  [[ -f "$f" ]] || { echo "launch-netns.sh: $f not found" >&2; exit 1; }
done

tag="$$"
ns_ws="ftw-ws-$tag"   # workstation: ftwire-plan
ns_rb="ftw-rb-$tag"   # robot: the client, the discovery server
veth_ws="fw${tag}w"
veth_rb="fw${tag}r"
ip_ws=10.77.0.1
ip_rb=10.77.0.2
ds_port=11811
work="$(mktemp -d /tmp/ftwire-netns.XXXXXX)"
pids=()

cleanup() {
  set +e
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null
  done
  ip netns del "$ns_ws" 2>/dev/null
  ip netns del "$ns_rb" 2>/dev/null  # deleting a namespace deletes its end of the veth pair
  [[ "$test_mode" == 1 ]] && rm -rf "$work"
}
trap cleanup EXIT INT TERM

ip netns add "$ns_ws"
ip netns add "$ns_rb"
ip link add "$veth_ws" type veth peer name "$veth_rb"
ip link set "$veth_ws" netns "$ns_ws"
ip link set "$veth_rb" netns "$ns_rb"
for side in "ws $veth_ws $ip_ws" "rb $veth_rb $ip_rb"; do
  read -r s dev addr <<<"$side"
  ns="ftw-$s-$tag"
  ip -n "$ns" link set lo up
  ip -n "$ns" addr add "$addr/24" dev "$dev"
  ip -n "$ns" link set "$dev" up multicast on
done
echo "namespaces: $ns_ws ($ip_ws, ftwire-plan) <-> $ns_rb ($ip_rb, client), UDP only, domain $domain"

# SPDP multicast discovery over the veth link: on for multicast runs, off with the discovery
# server (then only the server can introduce the two sides).
multicast() {
  local ns
  for ns in "$ns_ws" "$ns_rb"; do
    if [[ "$1" == on ]]; then
      ip -n "$ns" route replace 224.0.0.0/4 dev "$( [[ $ns == "$ns_ws" ]] && echo "$veth_ws" || echo "$veth_rb")"
    else
      ip -n "$ns" route del 224.0.0.0/4 2>/dev/null || true
    fi
  done
}

# Fast DDS shared-memory segments (/dev/shm/fastrtps_*) that process $1 maps or holds open.
shm_segments() {
  { grep -o '/dev/shm/fastrtps_[^ ]*' "/proc/$1/maps" 2>/dev/null || true
    ls -l "/proc/$1/fd" 2>/dev/null | grep -o '/dev/shm/fastrtps_[^ ]*' || true; } | sort -u
}

# One run: ftwire-plan in the workstation namespace, the client in the robot namespace.
# $1: 1 = through the discovery server; $2: plan file. With $3 = check, also the --test checks.
run_once() {
  local ds="$1" plan_out="$2" check="${3:-}"
  local cfg="$work/plan-$ds.yaml" dds_args=()
  {
    echo "dds:"
    echo "  domain_id: $domain"
    [[ "$ds" == 1 ]] && echo "  discovery_server: \"$ip_rb:$ds_port\""
    echo "ftwire-plan:"
    echo "  max_concurrent: 1"
  } >"$cfg"
  if [[ "$ds" == 1 ]]; then
    command -v fast-discovery-server >/dev/null || { echo "fast-discovery-server not found" >&2; return 1; }
    multicast off
    ip netns exec "$ns_rb" fast-discovery-server -i 0 -l "$ip_rb" -p "$ds_port" -x "$ds_profile" \
      >"$work/ds.log" 2>&1 &
    pids+=("$!")
    dds_args=(--discovery-server "$ip_rb:$ds_port")
    sleep 1
  else
    multicast on
  fi
  ip netns exec "$ns_ws" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
    "$bin_dir/ftwire-plan" --config "$cfg" >"$work/plan-service-$ds.log" 2>&1 &
  local svc=$!
  pids+=("$svc")
  local args=(plan --scene "$scene" --out "$plan_out" --domain "$domain" --discover 30 "${dds_args[@]}")
  local rc=0
  ip netns exec "$ns_rb" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
    "$bin_dir/ftwire" "${args[@]}" "${extra[@]}" || rc=$?
  if [[ "$check" == check && "$rc" == 0 ]]; then
    # The robot side's view: ftwire status lists the remote planner.
    ip netns exec "$ns_rb" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
      "$bin_dir/ftwire" status --domain "$domain" --wait 6 "${dds_args[@]}" >"$work/status-$ds.txt" 2>&1 || true
    cat "$work/status-$ds.txt"
    if ! grep -q '^ftwire-plan .* \(ok\|degraded\) ' "$work/status-$ds.txt"; then
      echo "FAIL: ftwire status on the robot side does not list ftwire-plan"; rc=1
    fi
    local segs
    segs="$(shm_segments "$svc")"
    if [[ -n "$segs" ]]; then
      echo "FAIL: ftwire-plan uses shared memory (the UDP-only profile did not apply): $segs"; rc=1
    fi
  fi
  kill -TERM "$svc" 2>/dev/null || true
  local src=0
  wait "$svc" || src=$?
  echo "ftwire-plan (workstation) exited $src; log: $work/plan-service-$ds.log"
  [[ "$rc" == 0 && "$src" == 0 ]]
}

# A network partition between the planner and the robot side (multicast discovery): the veth
# link goes down while a plan request is under way, then comes back. Checks: the request ends
# with the client's clear "no answer" status within its --timeout (exit 1, not a hang); the
# robot side's own DDS (ftwire-probe, seen by `ftwire status` in the robot namespace) is
# unaffected; after the link is up again the same ftwire-plan, never restarted, plans again.
partition_test() {
  local cfg="$work/plan-partition.yaml" rc=0
  # refine_time: the optimising planner keeps refining for 8 s, so the request is under way when
  # the link goes down.
  printf 'dds:\n  domain_id: %s\nftwire-plan:\n  max_concurrent: 1\n  refine_time: 8\n' "$domain" >"$cfg"
  multicast on
  ip netns exec "$ns_ws" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
    "$bin_dir/ftwire-plan" --config "$cfg" >"$work/plan-service-partition.log" 2>&1 &
  local svc=$!
  pids+=("$svc")
  ip netns exec "$ns_rb" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
    "$bin_dir/ftwire-probe" --domain "$domain" >"$work/probe.log" 2>&1 &
  local probe=$!
  pids+=("$probe")
  local plan=(plan --scene "$scene" --domain "$domain" --discover 30)
  # The request: up to 10 s of planning (8 s of refinement), the client waiting 6 s for the
  # answer; the link goes down once the request is on its way.
  ip netns exec "$ns_rb" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
    "$bin_dir/ftwire" "${plan[@]}" --out "$work/plan-cut.json" --time-limit 10 --timeout 6 \
    >"$work/client-cut.log" 2>&1 &
  local client=$!
  # The request is on its way once ftwire-plan has logged it.
  for _ in $(seq 300); do grep -q "ftwire-plan: request " "$work/plan-service-partition.log" 2>/dev/null && break; sleep 0.1; done
  sleep 0.5
  ip -n "$ns_rb" link set "$veth_rb" down
  local t0=$SECONDS crc=0
  wait "$client" || crc=$?
  local waited=$((SECONDS - t0))
  cat "$work/client-cut.log"
  if [[ "$crc" == 1 ]] && grep -q "no answer from ftwire-plan within" "$work/client-cut.log" && ((waited <= 15)); then
    echo "PASS: partition: the cut request ended with 'no answer' (exit 1) $waited s after the cut"
  else
    echo "FAIL: partition: the cut request exited $crc after $waited s without the 'no answer' status"; rc=1
  fi
  ip netns exec "$ns_rb" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
    "$bin_dir/ftwire" status --domain "$domain" --wait 4 >"$work/status-cut.txt" 2>&1 || true
  cat "$work/status-cut.txt"
  if grep -q '^ftwire-probe .* \(ok\|degraded\) ' "$work/status-cut.txt"; then
    echo "PASS: partition: the robot side's own DDS still works (ftwire-probe seen on the robot side)"
  else
    echo "FAIL: partition: the robot side's own DDS stopped"; rc=1
  fi
  ip -n "$ns_rb" link set "$veth_rb" up
  multicast on  # the link's routes went with it
  if ip netns exec "$ns_rb" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
       "$bin_dir/ftwire" "${plan[@]}" --out "$work/plan-healed.json" >"$work/client-healed.log" 2>&1 &&
     grep -q '"waypoints"' "$work/plan-healed.json" && kill -0 "$svc" 2>/dev/null; then
    echo "PASS: partition: link up, the same ftwire-plan (pid $svc, not restarted) plans again"
  else
    cat "$work/client-healed.log"
    echo "FAIL: partition: no plan after the link came back"; rc=1
  fi
  kill -TERM "$svc" "$probe" 2>/dev/null || true
  local src=0
  wait "$svc" || src=$?
  wait "$probe" 2>/dev/null || true
  if [[ "$src" != 0 ]]; then
    echo "FAIL: partition: ftwire-plan exited $src"; cat "$work/plan-service-partition.log"; rc=1
  fi
  return "$rc"
}

if [[ "$test_mode" == 1 ]]; then
  status=0
  partition_test || status=1
  for ds in 0 1; do
    f="$work/plan-$ds.json"
    what="$([[ $ds == 1 ]] && echo "discovery server $ip_rb:$ds_port, no multicast" || echo "multicast discovery")"
    if run_once "$ds" "$f" check && grep -q '"waypoints"' "$f" && grep -q '"shape"' "$f"; then
      echo "PASS: plan across namespaces ($what)"
    else
      echo "FAIL: plan across namespaces ($what)"; status=1
      cat "$work/plan-service-$ds.log" >&2 || true
      [[ "$ds" == 1 ]] && { cat "$work/ds.log" >&2 || true; }
    fi
  done
  exit "$status"
fi
run_once "$use_ds" "${out:-$PWD/plan.json}"
