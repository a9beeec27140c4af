#!/usr/bin/env bash
# usage: replay_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
read -r d1 d2 d3 < <("$bin/softloop-run" --reserve-domain-for $$ --reserve-count 3)  # free, reserved while we run
tmp=$(mktemp -d)
. "$(cd "$(dirname "$0")" && pwd)/../cleanup.sh"
shm_snapshot "$tmp/shm-before"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 0.3
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
model=$src/deploy/configs/octopus-1section.pbtxt
physics_args=(--model "$model" --step 0.01 --state-rate 100 --duration 2 --log-level warn)
printf 't,T0,T1,T2\n0,0.5,0,0\n0.3,1.5,0.2,0\n0.75,0,1.0,1.0\n1.2,0.3,0.3,2.5\n' > "$tmp/tensions.csv"

# 1. the original run, recorded
"$bin/softloop-record" --domain "$d1" --out "$tmp/run.db" --topics RobotState,TendonCommand > "$tmp/record.json" 2> "$tmp/record.log" & rec=$!; pids+=($rec)
"$bin/softloop-physics" --domain "$d1" "${physics_args[@]}" --participants cmd > "$tmp/physics1.log" 2>&1 & ph=$!; pids+=($ph)
# both topics subscribed before cmd starts: TendonCommand from the physics' reader, before cmd's writer exists
for i in $(seq 200); do grep -q "recording softloop/RobotState" "$tmp/record.log" && break; sleep 0.05; done
for i in $(seq 200); do grep -q "recording softloop/TendonCommand" "$tmp/record.log" && break; sleep 0.05; done
grep -q "recording softloop/TendonCommand" "$tmp/record.log" || { echo "FAIL: TendonCommand not subscribed from the physics' reader"; cat "$tmp/record.log"; exit 1; }
# cmd lives about as long as discovery takes under load: --linger keeps its writer until the recorder has matched it
"$bin/softloop-cmd" --domain "$d1" --inputs "$tmp/tensions.csv" --log-level warn --linger 3 > "$tmp/cmd.log" 2>&1
wait "$ph"
sleep 2
kill -INT "$rec"; wait "$rec"
cat "$tmp/record.log"
tail -1 "$tmp/record.json"
python3 - "$tmp/record.json" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().splitlines()[-1])
assert s["messages"]["softloop/RobotState"] == "200", s
assert s["messages"]["softloop/TendonCommand"] == "4", s
assert s["gaps"] == "0", s
PY

# 2. replay into a fresh physics, recorded too: every state identical, in replay's check and on the wire
"$bin/softloop-record" --domain "$d2" --out "$tmp/replayed.db" --topics RobotState > "$tmp/record2.json" 2> "$tmp/record2.log" & rec=$!; pids+=($rec)
"$bin/softloop-physics" --domain "$d2" "${physics_args[@]}" --participants replay > "$tmp/physics2.log" 2>&1 & ph=$!; pids+=($ph)
for i in $(seq 200); do grep -q "recording softloop/RobotState" "$tmp/record2.log" && break; sleep 0.05; done
"$bin/softloop-replay" "$tmp/run.db" --domain "$d2" --log-level warn > "$tmp/replay.json" 2> "$tmp/replay.log" || { cat "$tmp/replay.log" "$tmp/replay.json"; exit 1; }
wait "$ph"
sleep 2
kill -INT "$rec"; wait "$rec"
cat "$tmp/replay.json"
python3 - "$tmp/run.db" "$tmp/replayed.db" <<'PY'
import sqlite3, sys
def states(f):
    con = sqlite3.connect(f)
    return [r[0] for r in con.execute(
        "SELECT m.data FROM messages m JOIN topics t ON t.id = m.topic_id WHERE t.name = 'softloop/RobotState' ORDER BY m.sim_time")]
a, b = states(sys.argv[1]), states(sys.argv[2])
assert len(a) == 200 and len(b) == 200, (len(a), len(b))
same = sum(x == y for x, y in zip(a, b))
print("wire bytes of the 200 RobotStates identical in both recordings: %d" % same)
assert same == 200
PY
grep -q '"commands_published":4,"commands_recorded":4,"states_recorded":200,"states_identical":200,"states_different":0,"states_not_recorded":0,"reproduced":true' "$tmp/replay.json"

# 3. the same commands on a stiffer arm: the states differ, and replay says so (exit 1)
"$bin/softloop-physics" --domain "$d3" --model "$src/deploy/configs/octopus-1section-stiff.pbtxt" --step 0.01 --state-rate 100 \
  --duration 2 --log-level warn --participants replay > "$tmp/physics3.log" 2>&1 & ph=$!; pids+=($ph)
rc=0; "$bin/softloop-replay" "$tmp/run.db" --domain "$d3" --log-level error > "$tmp/replay3.json" 2>&1 || rc=$?
wait "$ph" || true
cat "$tmp/replay3.json"
[ "$rc" -eq 1 ] && grep -q '"reproduced":false' "$tmp/replay3.json"
printf '%s replay-test\n' "${pids[@]}" > "$tmp/pids"
left=$(cleanup_problems "$tmp/pids" "$tmp/shm-before")
[ -z "$left" ] || { echo "FAIL: $left"; exit 1; }
echo "ok: 200 RobotStates reproduced bit for bit; another plant detected; nothing left running or in /dev/shm"
