#!/usr/bin/env bash
# Multi-host planning on one machine: two network namespaces ("workstation" and "robot") joined
# by a veth pair, ftwire-plan in the workstation, `ftwire plan` (the client) in the robot, DDS
# over UDP only (deploy/dds/profiles-udp-only.xml: no shared memory, so nothing crosses outside
# the veth link). Optionally a Fast DDS discovery server in the workstation namespace, for
# networks without multicast. Everything is removed on exit (also on Ctrl-C or error).
#
# usage: sudo deploy/launch-netns.sh [--bin-dir DIR] [--scene FILE] [--domain N]
#                                    [--discovery-server] [--out plan.json] [--test]
#                                    [-- extra `ftwire plan` arguments]
#   --bin-dir DIR        where ftwire-plan and ftwire are (default: build/bin next to deploy/)
#   --scene FILE         scene with a problem: section (default deploy/scenes/narrow_passage.yaml)
#   --domain N           DDS domain id (default 126)
#   --discovery-server   run fast-discovery-server on 10.77.0.1:11811 and use it from both sides
#   --test               run twice (multicast discovery, then discovery server), check the plan
#                        files; exit 77 (skip) without root or `ip netns`
# Exit: 0 success, 1 failure, 77 skipped (not root / no ip netns).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin_dir="$here/../build/bin"
scene="$here/scenes/narrow_passage.yaml"
domain=126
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
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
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

tag="$$"
ns_ws="ftw-ws-$tag"   # workstation: ftwire-plan (+ discovery server)
ns_rb="ftw-rb-$tag"   # robot: the client
veth_ws="fw${tag}w"
veth_rb="fw${tag}r"
ip_ws=10.77.0.1
ip_rb=10.77.0.2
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
  ip -n "$ns" route add 224.0.0.0/4 dev "$dev"   # SPDP multicast discovery over the veth link
done
echo "namespaces: $ns_ws ($ip_ws, ftwire-plan) <-> $ns_rb ($ip_rb, client), UDP only, domain $domain"

# One run: service in the workstation namespace, client in the robot namespace.
run_once() {
  local ds="$1" plan_out="$2"
  local ds_spec="" cfg="$work/plan-$ds.yaml"
  {
    echo "dds:"
    echo "  domain_id: $domain"
    [[ "$ds" == 1 ]] && echo "  discovery_server: \"$ip_ws:11811\""
    echo "ftwire-plan:"
    echo "  max_concurrent: 1"
  } >"$cfg"
  if [[ "$ds" == 1 ]]; then
    command -v fast-discovery-server >/dev/null || { echo "fast-discovery-server not found" >&2; return 1; }
    ip netns exec "$ns_ws" fast-discovery-server -i 0 -l "$ip_ws" -p 11811 >"$work/ds.log" 2>&1 &
    pids+=("$!")
    ds_spec="$ip_ws:11811"
    sleep 1
  fi
  ip netns exec "$ns_ws" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
    "$bin_dir/ftwire-plan" --config "$cfg" >"$work/plan-service-$ds.log" 2>&1 &
  local svc=$!
  pids+=("$svc")
  local args=(plan --scene "$scene" --out "$plan_out" --domain "$domain" --discover 30)
  [[ -n "$ds_spec" ]] && args+=(--discovery-server "$ds_spec")
  local rc=0
  ip netns exec "$ns_rb" env FASTRTPS_DEFAULT_PROFILES_FILE="$profiles" \
    "$bin_dir/ftwire" "${args[@]}" "${extra[@]}" || rc=$?
  kill -TERM "$svc" 2>/dev/null || true
  local src=0
  wait "$svc" || src=$?
  echo "ftwire-plan (workstation) exited $src; log: $work/plan-service-$ds.log"
  [[ "$rc" == 0 && "$src" == 0 ]]
}

if [[ "$test_mode" == 1 ]]; then
  status=0
  for ds in 0 1; do
    f="$work/plan-$ds.json"
    if run_once "$ds" "$f" && grep -q '"waypoints"' "$f" && grep -q '"shape"' "$f"; then
      echo "PASS: plan across namespaces ($([[ $ds == 1 ]] && echo discovery server || echo multicast discovery))"
    else
      echo "FAIL: plan across namespaces (discovery server: $ds)"; status=1
      cat "$work/plan-service-$ds.log" >&2 || true
    fi
  done
  exit "$status"
fi
run_once "$use_ds" "${out:-$PWD/plan.json}"
