#!/usr/bin/env bash
# ftwire as a ROS 2 node sees it from a second DDS vendor (ctest ros2_interop_cyclone):
# ftwire-sim, -sensing, -shape, -identify and -arm as real processes on one domain (Fast DDS),
# `ftwire identify --excite` so the parameters are latched, then cyclone_ros2_peer (Cyclone DDS
# only) joins late, checks every rt/ topic and drives the arm with a TaskRequest.
#
# usage: cyclone_interop.sh --bin DIR --source-dir DIR --domain N --transport localhost|default --out DIR
#   localhost: ftwire on deploy/dds/profiles-localhost.xml (UDP on 127.0.0.1 only) and Cyclone
#              on the loopback interface with unicast discovery (CYCLONEDDS_URI), as next to ROS 2
#              nodes with ROS_LOCALHOST_ONLY=1;
#   default:   both vendors' default transports (Fast DDS: shared memory + UDP multicast discovery).
set -euo pipefail
bin="" src="" domain="" transport="localhost" out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --source-dir) src="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --transport) transport="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "cyclone_interop: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -n "$bin" && -n "$src" && -n "$domain" && -n "$out" ]] || { echo "cyclone_interop: missing option" >&2; exit 2; }
rm -rf "$out" && mkdir -p "$out"

case "$transport" in
  localhost)
    export FASTRTPS_DEFAULT_PROFILES_FILE="$src/deploy/dds/profiles-localhost.xml"
    # Loopback only, unicast discovery to the well-known ports of participant indices 0..31 on
    # 127.0.0.1 (what the Fast DDS localhost profile listens on and sends to).
    export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>31</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'
    ;;
  default)
    unset FASTRTPS_DEFAULT_PROFILES_FILE CYCLONEDDS_URI || true
    ;;
  *) echo "cyclone_interop: --transport must be localhost or default" >&2; exit 2 ;;
esac

# The compose deployment's configuration (deploy/config/ftwire.yaml: Nitinol 3 mm × 0.82 m with
# gravity, calibrated simulated sensor), with the identification state in $out.
sed -e "s#/var/lib/ftwire/identify-state.json#$out/identify-state.json#" \
    "$src/deploy/config/ftwire.yaml" > "$out/ftwire.yaml"

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
for s in sim sensing shape identify arm; do
  # Bounded lifetime: the services end by themselves even if this script is killed.
  timeout -s TERM 170 "$bin/ftwire-$s" --config "$out/ftwire.yaml" --domain "$domain" >"$out/$s.log" 2>&1 &
  pids+=($!)
done

echo "identify --excite (parameters latched before the peer joins)"
if ! timeout 120 "$bin/ftwire" identify --excite --domain "$domain" --nominal-c 0.3 0.3 0.3 \
      --nominal-length 0.86 >"$out/identify-excite.log" 2>&1; then
  echo "FAIL ftwire identify --excite:"; tail -n 20 "$out/identify-excite.log"; exit 1
fi
tail -n 2 "$out/identify-excite.log"

set +e
timeout 150 "$bin/cyclone_ros2_peer" --domain "$domain" \
  --services ftwire-sim,ftwire-sensing,ftwire-shape,ftwire-identify,ftwire-arm \
  --goal -0.017,-0.279,2.309,-15.396,-0.246,-0.112 \
  --length 0.82 --points 41 --truth-c 0.214,0.278,0.278 \
  --rate rt/wire/ft_raw=100 --rate rt/wire/ft=100 --rate rt/wire/markers=100 \
  --rate rt/wire/arm_state=50 --rate rt/wire/sim/truth=50 --rate rt/wire/shape_marker=30 \
  --timeout 90 | tee "$out/peer.log"
rc=${PIPESTATUS[0]}
set -e
# Every service stops cleanly on SIGTERM (exit 0).
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
stop_rc=0
for i in "${!pids[@]}"; do
  if ! wait "${pids[$i]}"; then echo "FAIL a service did not exit 0 on SIGTERM (see $out/*.log)"; stop_rc=1; fi
done
pids=()
[[ $rc -eq 0 && $stop_rc -eq 0 ]] || exit 1
