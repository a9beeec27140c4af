#!/usr/bin/env bash
# Usage: security_test.sh SOURCE_DIR BIN_DIR
# DDS Security, each claim of the README checked against a secured softloop-physics on a private domain:
#  1. an unauthenticated participant publishes TendonCommands for 3 s: the physics receives none, and neither it
#     nor an unauthenticated softloop-topic receives a RobotState;
#  2. an authenticated participant without the permission to publish TendonCommand is refused its writer;
#  3. the controller's identity (the positive control): its commands reach the physics, softloop-topic with the
#     observer identity reads RobotStates;
#  4. a secured lockstep run (physics, sensing, cmd) gives the same states and poses, byte for byte, as an open one.
# Then: nothing left running, nothing left in /dev/shm.
set -u
src=$1 bin=$2
dir=$(mktemp -d /tmp/softloop-security-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  rm -rf "$dir"
}
trap cleanup EXIT
fail() { echo "security: FAIL: $*" >&2; for f in "$dir"/*.log; do echo "== $f" >&2; tail -n 15 "$f" >&2; done; exit 1; }
domain=$((1 + $$ % 232))
model=$src/deploy/configs/octopus-1section.pbtxt
shm_before=$(ls /dev/shm | sort)
"$src/deploy/security/make-security.sh" "$dir/sec" >"$dir/make.log" 2>&1 || fail "make-security.sh"
sec=$dir/sec
report() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['counters'][sys.argv[2]])" "$@"; }
# a field of the JSON last line of a log (Protobuf's JSON omits zeros and quotes 64-bit integers): 0 if absent
last_json() {
  tail -n 1 "$1" | /usr/bin/python3 -c "
import json, sys
try: print(int(json.loads(sys.stdin.read()).get(sys.argv[1], 0)))
except ValueError: print(0)" "$2"
}

# A secured physics paced to real time for $2 s, with nobody to wait for; $1 = a name for its files.
start_physics() {
  "$bin/softloop-physics" --model "$model" --domain "$domain" --security "$sec/physics" --real-time 1 --duration "$2" \
    --report "$dir/$1.physics.json" >"$dir/$1.physics.log" 2>&1 &
  pids+=($!)
  physics_pid=$!
}

# 1. unauthenticated
start_physics open-intruder 5
"$bin/security_intruder" --domain "$domain" --duration 3 >"$dir/intruder.log" 2>&1 &
pids+=($!); intruder=$!
"$bin/softloop-topic" echo softloop/RobotState --domain "$domain" --count 1 --duration 3 >"$dir/topic-open.log" 2>&1
topic_rc=$?
wait "$intruder" || fail "the unauthenticated intruder exited $?"
wait "$physics_pid" || fail "physics exited $?"
[ "$(report "$dir/open-intruder.physics.json" commands_received)" = 0 ] ||
  fail "an unauthenticated participant's TendonCommands reached the physics"
[ "$(last_json "$dir/intruder.log" published)" -gt 100 ] || fail "the intruder published fewer than 100 commands"
[ "$(last_json "$dir/intruder.log" robot_states)" = 0 ] || fail "an unauthenticated participant read RobotStates"
[ $topic_rc -ne 0 ] && [ "$(last_json "$dir/topic-open.log" samples)" = 0 ] ||
  fail "an unauthenticated softloop-topic read a RobotState (exit $topic_rc)"
echo "security: unauthenticated: $(last_json "$dir/intruder.log" published) commands sent, 0 received by the physics, 0 RobotStates read"

# 2. authenticated without the permission to publish TendonCommand (the observer identity of softloop-topic)
"$bin/security_intruder" --domain "$domain" --security "$sec/topic" --duration 1 >"$dir/refused.log" 2>&1
rc=$?
[ $rc -eq 3 ] || fail "the observer identity's TendonCommand writer was not refused (exit $rc)"
grep -q "cannot create a DataWriter for softloop/TendonCommand (refused by the DDS Security permissions" "$dir/refused.log" ||
  fail "the refusal does not name the topic and the permissions"
echo "security: the observer identity's TendonCommand writer is refused"

# 3. the controller's identity: commands reach the physics, the observer reads states
start_physics controller 10
"$bin/security_intruder" --domain "$domain" --security "$sec/controller" --wait-for-state 6 --duration 2 \
  >"$dir/controller.log" 2>&1 &
pids+=($!); intruder=$!
"$bin/softloop-topic" echo softloop/RobotState --domain "$domain" --security "$sec/topic" --count 1 --duration 8 \
  >"$dir/topic-secured.log" 2>&1 || fail "softloop-topic with the observer identity failed (exit $?)"
[ "$(last_json "$dir/topic-secured.log" samples)" = 1 ] || fail "softloop-topic with the observer identity read no RobotState"
wait "$intruder" || fail "the controller-identity publisher exited $?"
wait "$physics_pid" || fail "physics exited $?"
received=$(report "$dir/controller.physics.json" commands_received)
[ "$received" -gt 50 ] || fail "only $received commands of the controller's identity reached the physics"
[ "$(last_json "$dir/controller.log" robot_states)" -gt 50 ] || fail "the controller's identity read too few RobotStates"
echo "security: controller identity: $received commands received by the physics, RobotStates read"

# 4. a lockstep run, secured and open: identical states and poses
printf 't,T0,T1,T2\n0,0,0,0\n0.2,1,0,0\n0.6,0,2,0.5\n1.2,0,0,0\n' >"$dir/inputs.csv"
lockstep() {  # $1 = run name, $2 = "" or the security folder
  local s_physics=() s_sensing=() s_cmd=()
  if [ -n "$2" ]; then s_physics=(--security "$2/physics"); s_sensing=(--security "$2/sensing"); s_cmd=(--security "$2/cmd"); fi
  local t0=$(date +%s%N)
  "$bin/softloop-physics" --model "$model" --domain "$domain" "${s_physics[@]}" --participants sensing,cmd --timeout 30 \
    --duration 2 --out "$dir/$1.states.csv" >"$dir/$1.physics.log" 2>&1 &
  local p1=$!
  "$bin/softloop-sensing" --domain "$domain" "${s_sensing[@]}" --timeout 30 --rate 100 --noise-sigma 0.001 --seed 3 \
    >"$dir/$1.sensing.log" 2>&1 &
  local p2=$!
  "$bin/softloop-cmd" --domain "$domain" "${s_cmd[@]}" --timeout 30 --inputs "$dir/inputs.csv" --record "$dir/$1.poses.csv" \
    >"$dir/$1.cmd.log" 2>&1 &
  local p3=$!
  pids+=($p1 $p2 $p3)
  wait $p1 || fail "$1: physics exited $?"
  wait $p2 || fail "$1: sensing exited $?"
  wait $p3 || fail "$1: cmd exited $?"
  echo $((($(date +%s%N) - t0) / 1000000))
}
wall_open=$(lockstep open "")
wall_secured=$(lockstep secured "$sec")
cmp -s "$dir/open.states.csv" "$dir/secured.states.csv" || fail "secured and open runs differ in robot states"
cmp -s "$dir/open.poses.csv" "$dir/secured.poses.csv" || fail "secured and open runs differ in poses"
[ "$(wc -l <"$dir/secured.poses.csv")" -gt 150 ] || fail "the secured run recorded too few poses"
echo "security: lockstep 2 s, secured = open byte for byte ($(wc -l <"$dir/secured.states.csv") states); wall open ${wall_open} ms, secured ${wall_secured} ms"

# 5. softloop-run --security: every process gets its identity; a folder without them is refused before anything runs
"$bin/softloop-run" --scenario "$src/deploy/scenarios/short.pbtxt" --print-commands --security "$sec" >"$dir/commands.txt" 2>&1 ||
  fail "softloop-run --print-commands --security exited $?"
while read -r phase process command; do
  want=$process; [ "$process" = recorder ] && want=record
  [[ $command == *"--security $sec/$want"* ]] || fail "$phase $process runs without --security $sec/$want"
done <"$dir/commands.txt"
mkdir "$dir/no-identities"
"$bin/softloop-run" --scenario "$src/deploy/scenarios/short.pbtxt" --results-dir "$dir/never" --security "$dir/no-identities" \
  >"$dir/run-refused.log" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "no-identities/physics: not a folder" "$dir/run-refused.log" && [ ! -e "$dir/never" ] ||
  fail "softloop-run with a folder without identities: exit $rc, $(cat "$dir/run-refused.log")"
echo "security: softloop-run passes each process its identity and refuses a folder without them"

for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && fail "process $p left running"; done
[ "$(ls /dev/shm | sort)" = "$shm_before" ] || fail "/dev/shm changed: $(comm -13 <(echo "$shm_before") <(ls /dev/shm | sort))"
echo "security: ok"
