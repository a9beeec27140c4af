#!/usr/bin/env bash
# Usage: robots_test.sh SOURCE_DIR BIN_DIR
# Several robots on one DDS domain, zero cross-talk: three robots (arm0, arm1, arm2: physics, sensing and cmd each,
# each with its own tension schedule) run in lockstep together on one domain; each robot's states and recorded
# poses must equal, byte for byte, those of the same robot run alone on another domain. Then: nothing left
# running, nothing left in /dev/shm.
set -u
src=$1 bin=$2
dir=$(mktemp -d /tmp/softloop-robots-XXXXXX)
pids=()
trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; rm -rf "$dir"' EXIT
fail() { echo "robots: FAIL: $*" >&2; for f in "$dir"/*.log; do echo "== $f" >&2; tail -n 8 "$f" >&2; done; exit 1; }
shared=$((1 + $$ % 232)) alone=$((1 + ($$ + 116) % 232))
model=$src/deploy/configs/octopus-1section.pbtxt
shm_before=$(ls /dev/shm | sort)
printf 't,T0,T1,T2\n0,0,0,0\n0.2,1.5,0,0\n0.8,0,0,0\n' >"$dir/arm0.csv"
printf 't,T0,T1,T2\n0,0,0,0\n0.3,0,2,0\n0.9,0,0.5,0\n' >"$dir/arm1.csv"
printf 't,T0,T1,T2\n0,0,0,0\n0.1,0,0,3\n0.5,1,1,1\n' >"$dir/arm2.csv"

start_robot() {  # $1 = robot, $2 = domain, $3 = run name
  local r=$1 d=$2 n=$3
  "$bin/softloop-physics" --model "$model" --domain "$d" --robot-id "$r" --participants sensing,cmd --duration 1.5 \
    --timeout 30 --out "$dir/$n.$r.states.csv" >"$dir/$n.$r.physics.log" 2>&1 &
  pids+=($!)
  "$bin/softloop-sensing" --domain "$d" --robot-id "$r" --timeout 30 --noise-sigma 0.0005 --seed 5 \
    >"$dir/$n.$r.sensing.log" 2>&1 &
  pids+=($!)
  "$bin/softloop-cmd" --domain "$d" --robot-id "$r" --timeout 30 --inputs "$dir/$r.csv" --record "$dir/$n.$r.poses.csv" \
    >"$dir/$n.$r.cmd.log" 2>&1 &
  pids+=($!)
}
wait_all() { for p in "${pids[@]}"; do wait "$p" || fail "process $p exited $?"; done; pids=(); }

for r in arm0 arm1 arm2; do start_robot $r $shared together; done
wait_all
for r in arm0 arm1 arm2; do start_robot $r $alone alone; wait_all; done
for r in arm0 arm1 arm2; do
  for f in states poses; do
    [ -s "$dir/alone.$r.$f.csv" ] || fail "$r alone wrote no $f"
    cmp -s "$dir/together.$r.$f.csv" "$dir/alone.$r.$f.csv" || fail "$r: $f differ between the shared domain and alone"
  done
done
# the robots did differ: otherwise equality would not show anything
cmp -s "$dir/alone.arm0.states.csv" "$dir/alone.arm1.states.csv" && fail "arm0 and arm1 ran the same schedule"
[ "$(ls /dev/shm | sort)" = "$shm_before" ] || fail "/dev/shm changed"
echo "robots: 3 robots on domain $shared: each robot's $(wc -l <"$dir/alone.arm0.states.csv") states and poses identical to its run alone"
