#!/usr/bin/env bash
# Usage: loop_test.sh SOFTLOOP_RUN SCENARIO
# Runs the shortened pipeline (deploy/scenarios/short.pbtxt) and checks: every phase ok; its numbers against
# tests/results/expected.json (group loop: each tracking error within its tolerance of the deterministic run,
# closed loop below open loop with and without the tip payload, and the learned forward2 better than forward1
# in free run on the paper's step input); nothing left behind, by the PIDs softloop-run started and in /dev/shm.
set -u
run=$1 scenario=$2
here=$(cd "$(dirname "$0")" && pwd)
bin=$(dirname "$run")
. "$here/../cleanup.sh"
dir=$(mktemp -d /tmp/softloop-loop-XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail() { echo "loop: FAIL: $*" >&2; tail -n 30 "$dir/out" >&2; exit 1; }
shm_snapshot "$dir/shm-before"
"$run" --scenario "$scenario" --results-dir "$dir/results" --pid-file "$dir/pids" >"$dir/out" 2>&1; rc=$?
[ $rc -eq 0 ] || fail "softloop-run exited $rc"
summary=$(tail -n 1 "$dir/out")
[ -f "$summary" ] || fail "last line '$summary' is not a file"
/usr/bin/python3 - "$summary" <<'EOP' || fail "summary checks"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["ok"], s.get("error")
assert s["domain"] != 0, "a private run on domain 0"
for phase in ("training", "closed_loop", "open_loop", "payload_closed_loop", "payload_open_loop"):
    p = s[phase]
    assert not p["leftover_processes"] and not p["leftover_shm"], (phase, p["leftover_processes"], p["leftover_shm"])
    for name, proc in p["processes"].items():
        assert proc["exit_code"] == 0 and proc["signal"] == 0, (phase, name, proc["status"])
n = s["closed_loop"]["samples"]
assert n >= 600, f"only {n} tracking samples"
# every phase recorded whole: each state and command its CSVs hold (the recorder is stopped once the others are gone)
import os, sqlite3
def rows(path):
    return sum(1 for _ in open(path)) - 1
for phase in s["phases"]:
    p = s[phase]
    con = sqlite3.connect(p["recording"])
    count = dict(con.execute("SELECT t.name, COUNT(*) FROM messages m JOIN topics t ON t.id = m.topic_id GROUP BY t.name"))
    folder = os.path.dirname(p["recording"])
    assert count.get("softloop/RobotState") == rows(os.path.join(folder, "robot_state.csv")), (phase, count)
    if os.path.exists(os.path.join(folder, "commands.csv")):
        assert count.get("softloop/TendonCommand") == rows(os.path.join(folder, "commands.csv")), (phase, count)
    # lockstep rules 5-7 over DDS: in a tracking phase (a state at every 10 ms step) only the planner acks, and only
    # in the steps in which it publishes no Setpoint (it publishes at most one per step); the recorder may miss
    # a StepAck (4 kept per writer), never add one
    if s[phase].get("kind") == "track" and count.get("softloop/Setpoint"):
        acks, states, setpoints = (count.get("softloop/" + t, 0) for t in ("StepAck", "RobotState", "Setpoint"))
        assert 1 <= acks <= states - setpoints, (phase, "StepAcks", acks, "states", states, "Setpoints", setpoints)
EOP
# forward1 / forward2 of this training in free run on the paper's 1 N step (6 s, from rest under 1 N, as in the
# learning study): a second of physics and two evaluations.
L=$bin/softloop-learn models=$dir/results/training/models M=$(dirname "$scenario")/../configs/octopus-1section.pbtxt
"$L" babble --model "$M" --signal step --duration 6 --settle 5 --base 1 --tendon 0 --step-time 2 --amplitude 1 \
  --out "$dir/results/step.pb" >"$dir/babble.out" 2>&1 || fail "softloop-learn babble: $(tail -n 3 "$dir/babble.out")"
for kind in forward1 forward2; do
  "$L" eval --model "$models/$kind.pb" --data "$dir/results/step.pb" >"$dir/results/eval-step-$kind.json" 2>"$dir/eval.err" \
    || fail "softloop-learn eval $kind: $(cat "$dir/eval.err")"
done
/usr/bin/python3 "$here/../../results/results.py" compare loop "$dir/results" || fail "results against tests/results/expected.json"
left=$(cleanup_problems "$dir/pids" "$dir/shm-before")
[ -z "$left" ] || fail "$left"
[ "$(wc -l <"$dir/pids")" -ge 20 ] || fail "softloop-run listed only $(wc -l <"$dir/pids") processes"
echo "loop: ok"
