#!/usr/bin/env bash
# ftwire-arm driving a "real" arm through standard ROS 2 messages only (ctest ros2_pose_arm):
# ftwire-arm with `driver: {type: pose_stamped}` (Fast DDS) sends the second gripper's target as
# geometry_msgs/PoseStamped and reads both grippers' measured poses as geometry_msgs/PoseStamped;
# cyclone_pose_arm (Cyclone DDS only) is the robot's ROS 2 stack: it rate-limits the target and
# drives ftwire-sim's arm, whose wire and sensor close the loop (ftwire-sensing → rt/wire/ft).
# The tool frames differ from the wire frames (a 50 mm, 90° offset on the second gripper,
# 30 mm on the base), configured on both sides.
#   1. `ftwire goto` reaches a goal wrench: SUCCEEDED, every GripperCommand came from Cyclone.
#   2. The robot's pose stream dies mid-task (--mute-after-targets): the task ends FAILED with
#      the driver's "no measured pose" reason, within pose_timeout + a step.
#
# usage: pose_arm.sh --bin DIR --source-dir DIR --domain N --out DIR
set -euo pipefail
bin="" src="" domain="" out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --source-dir) src="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "pose_arm: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -n "$bin" && -n "$src" && -n "$domain" && -n "$out" ]] || { echo "pose_arm: missing option" >&2; exit 2; }
rm -rf "$out" && mkdir -p "$out"
export FASTRTPS_DEFAULT_PROFILES_FILE="$src/deploy/dds/profiles-localhost.xml"
export CYCLONEDDS_URI='<CycloneDDS><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>31</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>'

BASE_OFF="0,0,0.03,1,0,0,0"
SECOND_OFF="0,0,0.05,0.7071067811865476,0.7071067811865476,0,0"
# The compose deployment's world (deploy/config/ftwire.yaml), ftwire-arm on the pose driver with
# the true wire as its model (no identification in this test).
sed -e "/^ftwire-arm:/d" -e "s#/var/lib/ftwire/identify-state.json#$out/identify-state.json#" \
    "$src/deploy/config/ftwire.yaml" > "$out/ftwire.yaml"
cat >> "$out/ftwire.yaml" <<YAML
ftwire-arm:
  samples: 10
  tolerance: 0.05
  model: loaded
  line_density_kg_m: 0.045592
  wire_c: [0.214, 0.278, 0.278]
  wire_length: 0.82
  driver:
    type: pose_stamped
    target_topic: rt/robot/right/target_pose
    base_pose_topic: rt/robot/left/pose
    second_pose_topic: rt/robot/right/pose
    base_wire_in_tool: [${BASE_OFF}]
    second_wire_in_tool: [${SECOND_OFF}]
    position_tolerance: 0.002
    orientation_tolerance: 0.02
    command_timeout: 5
    pose_timeout: 0.3
YAML

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
for s in sim sensing arm; do
  timeout -s TERM 170 "$bin/ftwire-$s" --config "$out/ftwire.yaml" --domain "$domain" >"$out/$s.log" 2>&1 &
  pids+=($!)
done
robot() {  # the robot's ROS 2 stack (Cyclone); extra options appended
  timeout -s TERM 170 "$bin/cyclone_pose_arm" --domain "$domain" --target-topic rt/robot/right/target_pose \
    --base-topic rt/robot/left/pose --second-topic rt/robot/right/pose --max-linear 0.1 --max-angular 0.5 \
    --base-wire-in-tool "$BASE_OFF" --second-wire-in-tool "$SECOND_OFF" "$@"
}
robot >"$out/robot.log" 2>&1 &
robot_pid=$!
pids+=($robot_pid)

# From here on every outcome is checked explicitly (no errexit).
set +e
fail=0
check() {  # check NAME CONDITION-EXIT-CODE DETAIL
  if [[ "$2" == 0 ]]; then echo "PASS $1: $3"; else echo "FAIL $1: $3"; fail=$((fail + 1)); fi
}

# 1. A goal wrench near the start (the compose deployment's first goto), reached in closed loop.
timeout 120 "$bin/ftwire" goto --wrench=-0.017,-0.279,2.309,-15.396,-0.246,-0.112 --domain "$domain" \
  >"$out/goto1.log" 2>&1
rc=$?
tail -n 3 "$out/goto1.log"
check "goto through the pose driver" $rc "ftwire goto exit $rc ($(tail -n 1 "$out/goto1.log"))"
grep -q "pose_stamped driver" "$out/arm.log"; check "ftwire-arm on the pose driver" $? "log names the driver"
kill -TERM "$robot_pid"; wait "$robot_pid"
summary="$(tail -n 1 "$out/robot.log")"
echo "$summary"
targets=$(sed -n 's/.*: \([0-9]*\) targets received, \([0-9]*\) GripperCommands sent, \([0-9]*\) pose pairs.*, \([0-9]*\) targets in a wrong frame/\1 \2 \3 \4/p' <<<"$summary")
read -r n_targets n_commands n_poses n_wrong <<<"${targets:-0 0 0 1}"
[[ "$n_targets" -gt 0 && "$n_commands" -gt 0 && "$n_poses" -gt 0 && "$n_wrong" -eq 0 ]]
check "robot side (Cyclone)" $? "$n_targets PoseStamped targets in frame world, $n_commands GripperCommands to the simulator, $n_poses measured pose pairs"
# Nothing else drove the simulator: ftwire-arm publishes no GripperCommand with this driver.
! grep -q "GripperCommand [0-9]* was not published" "$out/arm.log"
check "no GripperCommand from ftwire-arm" $? "arm log clean"

# 2. The robot's pose stream dies during a task: FAILED, reason "no measured pose".
robot --mute-after-targets 3 >"$out/robot-mute.log" 2>&1 &
robot_pid=$!
pids+=($robot_pid)
sleep 1
timeout 60 "$bin/ftwire" goto --wrench=-0.077,-0.013,2.218,-13.991,0.334,-0.733 --domain "$domain" \
  >"$out/goto2.log" 2>&1
rc=$?
tail -n 2 "$out/goto2.log"
[[ $rc -ne 0 ]] && grep -q "no measured pose" "$out/goto2.log"
check "dead pose stream stops the task" $? "ftwire goto exit $rc: $(grep -o 'failed.*' "$out/goto2.log" | tail -n 1)"

for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
pids=()
echo "$((6 - fail)) passed, $fail failed"
[[ $fail -eq 0 ]]
