#!/usr/bin/env bash
# Usage: rt_priority.sh BIN_DIR SOURCE_DIR
# --rt-priority P: softloop-physics in real time runs its every thread (its own and Fast DDS's) under SCHED_FIFO at
# priority P; --rt-priority 100 is refused naming the flag. Exit 77 (skipped) where SCHED_FIFO is not permitted.
set -u
bin=$1 src=$2
dir=$(mktemp -d /tmp/softloop-rt-priority-XXXXXX)
domain=$(( $$ % 233 ))
pid=""
fail() { echo "rt_priority: FAIL: $*" >&2; [ -f "$dir/physics.log" ] && tail -20 "$dir/physics.log"; exit 1; }
trap '[ -n "$pid" ] && kill -9 $pid 2>/dev/null; rm -rf "$dir"' EXIT
chrt -f 1 true 2>/dev/null || { echo "rt_priority: skipped: SCHED_FIFO is not permitted here (needs root or CAP_SYS_NICE)"; exit 77; }
model=$src/deploy/configs/octopus-1section.pbtxt
shm_before=$(ls /dev/shm | sort)

"$bin/softloop-physics" --model "$model" --domain $domain --discovery-wait 0 --real-time 1 --duration 1.5 \
  --rt-priority 7 >"$dir/physics.log" 2>&1 &
pid=$!
sleep 0.8
kill -0 $pid 2>/dev/null || fail "softloop-physics --rt-priority 7 exited early"
threads=0 fifo=0
for stat in /proc/$pid/task/*/stat; do
  # after the command's closing parenthesis field 3 is index 0: rt_priority (field 40) is index 37, policy (41) 38
  read -r -a f <<<"$(sed 's/.*) //' "$stat")"
  threads=$((threads + 1))
  [ "${f[38]}" = 1 ] && [ "${f[37]}" = 7 ] && fifo=$((fifo + 1))
done
[ "$threads" -ge 3 ] || fail "only $threads threads (the DDS participant's should be there)"
[ "$fifo" = "$threads" ] || fail "$fifo of $threads threads under SCHED_FIFO at priority 7"
wait $pid || fail "softloop-physics exited $?"
pid=""

"$bin/softloop-physics" --model "$model" --domain $domain --rt-priority 100 --duration 0.1 >"$dir/bad.log" 2>&1 \
  && fail "--rt-priority 100 was accepted"
grep -q -- "--rt-priority" "$dir/bad.log" || fail "the refusal does not name the flag: $(cat "$dir/bad.log")"
sleep 0.1
[ "$(ls /dev/shm | sort)" = "$shm_before" ] || fail "left behind in /dev/shm"
echo "rt_priority: ok ($threads threads under SCHED_FIFO 7)"
