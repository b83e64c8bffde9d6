#!/usr/bin/env bash
# ftwire-arm driving a "real" arm through standard ROS 2 messages only (ctest ros2_pose_arm):
# ftwire-arm with `driver: {type: pose_stamped}` (Fast DDS) sends the second gripper's target as
# geometry_msgs/PoseStamped and reads both grippers' measured poses as geometry_msgs/PoseStamped;
# cyclone_pose_arm (Cyclone DDS only) is the robot's ROS 2 stack: it rate-limits the target and
# drives ftwire-sim's arm, whose wire and sensor close the loop (ftwire-sensing → rt/wire/ft).
# The tool frames differ from the wire frames (a 50 mm, 90° offset on the second gripper,
# 30 mm on the base), configured on both sides.
#   1. `ftwire goto` reaches a goal wrench: SUCCEEDED; the stand-in received PoseStamped targets
#      at about republish_hz (no gap > 0.25 s), moved the arm, and every GripperCommand the
#      simulator got came from the stand-in.
#   2. The stand-in is killed (SIGKILL) mid-task: the task ends FAILED with the driver's
#      "no measured pose" reason within pose_timeout + 1 s, ftwire-arm stays up.
#   3. The stand-in's pose stream dies mid-task (SIGUSR1: it still takes targets): same; a new
#      task then fails at its first move, and no new target reaches the stand-in (none computed
#      from stale poses, the hold included).
#   4. ftwire-arm, ftwire-sim, ftwire-sensing exit 0 on SIGTERM.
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
POSE_TIMEOUT=0.3
REPUBLISH_HZ=20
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
    pose_timeout: ${POSE_TIMEOUT}
    republish_hz: ${REPUBLISH_HZ}
YAML

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
declare -A svc_pid
for s in sim sensing arm; do
  timeout -s TERM 100 "$bin/ftwire-$s" --config "$out/ftwire.yaml" --domain "$domain" >"$out/$s.log" 2>&1 &
  svc_pid[$s]=$!
  pids+=($!)
done
# The robot's ROS 2 stack (Cyclone). `exec`: $! is the stand-in itself (not a subshell or a
# `timeout` wrapper), so a signal sent to it reaches it; --duration bounds it instead.
robot() {  # robot LOG [options]: starts the stand-in, sets robot_pid
  local log="$1"
  shift
  (exec "$bin/cyclone_pose_arm" --domain "$domain" --target-topic rt/robot/right/target_pose \
    --base-topic rt/robot/left/pose --second-topic rt/robot/right/pose --max-linear 0.1 --max-angular 0.5 \
    --base-wire-in-tool "$BASE_OFF" --second-wire-in-tool "$SECOND_OFF" --duration 100 "$@") >"$log" 2>&1 &
  robot_pid=$!
  pids+=($robot_pid)
}
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a <= b) }'; }
# Seconds between the arm log's "task … (goal)" and "ended after" lines of the n-th task.
task_seconds() {
  awk -v n="$1" '
    function t(s) { split(substr(s, 2, 12), h, ":"); return h[1] * 3600 + h[2] * 60 + h[3] }
    / \(goal\): error / { if (++k == n) t0 = t($1) }
    / ended after / { if (++e == n) { printf "%.2f", t($1) - t0; exit } }' "$out/arm.log"
}

# From here on every outcome is checked explicitly (no errexit).
set +e
fail=0
total=0
check() {  # check NAME CONDITION-EXIT-CODE DETAIL
  total=$((total + 1))
  if [[ "$2" == 0 ]]; then echo "PASS $1: $3"; else echo "FAIL $1: $3"; fail=$((fail + 1)); fi
}

# 1. A goal wrench near the start (the compose deployment's first goto), reached in closed loop.
robot "$out/robot.log"
sleep 1  # discovery between the two vendors
t0=$(now)
timeout 30 "$bin/ftwire" goto --wrench=-0.017,-0.279,2.309,-15.396,-0.246,-0.112 --domain "$domain" \
  >"$out/goto1.log" 2>&1
rc=$?
goto_s=$(elapsed "$t0" "$(now)")
tail -n 2 "$out/goto1.log"
check "goto through the pose driver" $rc "ftwire goto exit $rc in $goto_s s, task $(task_seconds 1) s in ftwire-arm ($(tail -n 1 "$out/goto1.log"))"
grep -q "pose_stamped driver" "$out/arm.log"; check "ftwire-arm on the pose driver" $? "log names the driver"
kill -TERM "$robot_pid"; wait "$robot_pid"
rc=$?
summary="$(grep '^cyclone_pose_arm: ' "$out/robot.log" | tail -n 1)"
echo "${summary:-robot.log: no summary line}"
fields=$(sed -n 's/^cyclone_pose_arm: \([0-9]*\) targets received, \([0-9]*\) GripperCommands sent, \([0-9]*\) pose pairs published, \([0-9]*\) targets in a wrong frame; targets over \([0-9.]*\) s at \([0-9.]*\) Hz, largest gap \([0-9.]*\) s; second gripper moved \([0-9.]*\) mm; GripperCommands seen: \([0-9]*\) own, \([0-9]*\) foreign; [0-9]* new targets while muted$/\1 \2 \3 \4 \5 \6 \7 \8 \9/p' <<<"$summary")
foreign=$(sed -n 's/.* own, \([0-9]*\) foreign;.*/\1/p' <<<"$summary")
[[ $rc -eq 0 && -n "$fields" && -n "$foreign" ]]
check "stand-in summary" $? "exit $rc on SIGTERM, summary parsed"
read -r n_targets n_commands n_poses n_wrong span rate gap moved own <<<"${fields:-0 0 0 1 0 0 9 0 0}"
foreign=${foreign:-1}
[[ "$n_targets" -gt 10 && "$n_wrong" -eq 0 ]] && le "$(awk -v r="$REPUBLISH_HZ" 'BEGIN { print 0.7 * r }')" "$rate" \
  && le "$rate" "$(awk -v r="$REPUBLISH_HZ" 'BEGIN { print 3 * r }')" && le "$gap" 0.25
check "PoseStamped targets at the Cyclone stand-in" $? "$n_targets in frame world over $span s: $rate Hz (republish_hz $REPUBLISH_HZ), largest gap $gap s, $n_wrong in a wrong frame"
[[ "$n_commands" -gt 0 && "$n_poses" -gt 0 && "$own" -gt 0 && "$foreign" -eq 0 ]] && le 5 "$moved"
check "loop closed through the Cyclone stand-in" $? "$n_commands GripperCommands to the simulator (seen: $own own, $foreign foreign), second gripper moved $moved mm, $n_poses measured pose pairs out"

# 2. The stand-in dies (SIGKILL) during a task: FAILED with the driver's reason, promptly.
stop_test() {  # stop_test NAME GOTO-LOG WRENCH SIGNAL: one task, SIGNAL (KILL, USR1) to the stand-in mid-task
  local name="$1" log="$2" wrench="$3" sig="$4" t_kill t_end rc
  sleep 1
  timeout 15 "$bin/ftwire" goto --wrench="$wrench" --domain "$domain" >"$log" 2>&1 &
  local goto_pid=$!
  for _ in $(seq 300); do  # mid-task: once ftwire-arm reports its third step
    grep -qE '^running +step +3 ' "$log" && break
    kill -0 "$goto_pid" 2>/dev/null || break
    sleep 0.05
  done
  grep -qE '^running +step +3 ' "$log" && kill -0 "$goto_pid" 2>/dev/null
  check "$name: task running at SIG$sig" $? "$(grep -cE '^running' "$log") RUNNING reports"
  t_kill=$(now)
  kill -"$sig" "$robot_pid"
  [[ "$sig" == KILL ]] && wait "$robot_pid" 2>/dev/null
  wait "$goto_pid"
  rc=$?
  t_end=$(now)
  tail -n 2 "$log"
  local why
  why=$(grep -o 'failed: .*' "$log" | tail -n 1)
  [[ $rc -ne 0 ]] && grep -q "failed: driver: the arm refused: no measured pose" "$log"
  check "$name: task FAILED for the driver" $? "ftwire goto exit $rc: ${why:-no failure reported}"
  local lat
  lat=$(elapsed "$t_kill" "$t_end")
  le "$lat" "$(awk -v p="$POSE_TIMEOUT" 'BEGIN { print p + 1.0 }')"
  check "$name: stop latency" $? "$lat s from SIG$sig to the final status at the client (pose_timeout $POSE_TIMEOUT s + 1 s allowed)"
  kill -0 "${svc_pid[arm]}" 2>/dev/null
  check "$name: ftwire-arm still up" $? "pid ${svc_pid[arm]}"
}
robot "$out/robot-kill.log"
stop_test "stand-in killed" "$out/goto2.log" -0.077,-0.013,2.218,-13.991,0.334,-0.733 KILL

# 3. The stand-in's pose stream dies mid-task (it still takes targets): same reason. Towards the
#    first goal again (the arm is near the second one now).
robot "$out/robot-mute.log"
stop_test "pose stream muted" "$out/goto3.log" -0.017,-0.279,2.309,-15.396,-0.246,-0.112 USR1
# A new task while the pose stream is still dead: fails at its first move, nothing new sent.
t0=$(now)
timeout 15 "$bin/ftwire" goto --wrench=-0.077,-0.013,2.218,-13.991,0.334,-0.733 --domain "$domain" \
  >"$out/goto4.log" 2>&1
rc=$?
goto_s=$(elapsed "$t0" "$(now)")
why=$(grep -o 'failed: .*' "$out/goto4.log" | tail -n 1)
[[ $rc -ne 0 ]] && grep -q "failed: driver: the arm refused: no measured pose" "$out/goto4.log"
check "task on a dead pose stream: FAILED for the driver" $? "ftwire goto exit $rc in $goto_s s: ${why:-no failure reported}"
kill -TERM "$robot_pid"; wait "$robot_pid"
rc=$?
summary="$(grep '^cyclone_pose_arm: ' "$out/robot-mute.log" | tail -n 1)"
muted=$(sed -n 's/^cyclone_pose_arm: \([0-9]*\) targets received.*/\1/p' <<<"$summary")
new_targets=$(sed -n 's/.*; \([0-9]*\) new targets while muted$/\1/p' <<<"$summary")
[[ $rc -eq 0 && "${muted:-0}" -gt 0 && "${new_targets:-1}" -eq 0 ]]
check "no target from stale poses" $? "stand-in exit $rc on SIGTERM, ${muted:-?} targets received, ${new_targets:-?} new ones later than 0.5 s after its pose stream died (ftwire-arm holds nothing, computes nothing from stale poses)"

# 4. Clean shutdown.
for s in sim sensing arm; do kill -TERM "${svc_pid[$s]}"; done
for s in sim sensing arm; do
  wait "${svc_pid[$s]}"
  rc=$?
  check "ftwire-$s exits on SIGTERM" $rc "exit $rc"
done
pids=()
echo "$((total - fail)) passed, $fail failed"
[[ $fail -eq 0 ]]
