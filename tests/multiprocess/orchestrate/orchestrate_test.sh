#!/usr/bin/env bash
# Usage: orchestrate_test.sh SOFTLOOP_RUN CASE
# softloop-run over fake services (fake_service.sh): CASE = success | models | crash | segv | stubborn | interrupt |
# parent_killed | bad_scenario. Every case checks, by the PIDs softloop-run wrote (--pid-file), that none of its
# processes (nor their children) is left running, and that nothing new is left in /dev/shm.
set -u
run=$1 case=$2
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d "/tmp/softloop-orchestrate-$case-XXXXXX")
fail() { echo "orchestrate.$case: FAIL: $*" >&2; echo "--- output"; cat "$dir/out" "$dir/err" 2>/dev/null; exit 1; }
cleanup() { rm -rf "$dir"; }
trap cleanup EXIT

. "$here/../cleanup.sh"
shm_snapshot "$dir/shm-before"
pids=$dir/pids
run() { "$run" --pid-file "$pids" "$@"; }

controller=serve
case $case in crash | segv | stubborn) controller=$case ;; esac
echo "" >"$dir/arm.pbtxt"
fake=$here/fake_service.sh
cat >"$dir/s.pbtxt" <<EOT
name: "fake" robot_model: "arm.pbtxt" seed: 1 results_dir: "$dir/results" stop_grace_s: 1
defaults {
  physics { launch { program: "$fake" extra_args: ["--fake-behave", "physics"] } }
  sensing { launch { program: "$fake" } }
  trainer { babble_duration_s: 2 launch { program: "$fake" extra_args: ["--fake-behave", "trainer"] } }
  planner { paths: 1 segment_s: 0.1 dwell_s: 0.1 min_segment_m: 0 launch { program: "$fake" } }
  controller { launch { program: "$fake" extra_args: ["--fake-behave", "$controller"] } }
}
phases { name: "training" kind: TRAIN }
phases { name: "closed_loop" kind: TRACK }
EOT

case $case in
  success)
    run --scenario "$dir/s.pbtxt" --no-plots >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 0 ] || fail "exit $rc"
    last=$(tail -n 1 "$dir/out")
    [ "$last" = "$dir/results/summary.json" ] || fail "last line '$last' is not the summary path"
    /usr/bin/python3 - "$last" 2>"$dir/err" <<'EOP' || fail "summary.json content"
import json, math, sys
s = json.load(open(sys.argv[1]))
assert s["ok"] is True, s
assert s["phases"] == ["training", "closed_loop"], s["phases"]
c = s["closed_loop"]
assert abs(c["rms_error_m"] - math.sqrt((0.003**2 + 0.004**2) / 2)) < 1e-10, c
assert abs(c["max_error_m"] - 0.004) < 1e-12 and abs(c["final_error_m"] - 0.004) < 1e-12, c
assert c["processes"]["planner"]["report"]["counters"]["steps"] == "7", c["processes"]["planner"]
assert c["processes"]["controller"]["stopped_by_run"] is True
assert s["training"]["models"].endswith("training/models")
assert s["wall_seconds"] > 0 and "real_time_factor" in c
# the physics' loop latency, its histogram in 1-2-5 bins up to 100 ms and one above
l = c["latency_us"]
assert l["samples"] == "5" and l["p50"] == 150 and l["max"] == 180, l
h = l["histogram"]
assert [b.get("upper_us") for b in h] == [10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000, 100000, None], h
assert [int(b.get("count", 0)) for b in h] == [2, 0, 0, 0, 3] + [0] * 9, h
EOP
    grep -q -- "--model $dir/results/training/models/inverse.pb" <(run --scenario "$dir/s.pbtxt" --print-commands) \
      || fail "the controller does not get the trained model"
    ;;
  models)
    # --models: the TRAIN phase is skipped, the TRACK phase runs on the given models
    run --scenario "$dir/s.pbtxt" --no-plots >"$dir/out" 2>"$dir/err" || fail "first run exit $?"
    mv "$dir/results/training/models" "$dir/trained"
    rm -rf "$dir/results"
    run --scenario "$dir/s.pbtxt" --no-plots --models "$dir/trained" >"$dir/out" 2>"$dir/err" || fail "exit $?"
    grep -q "training: skipped, models from $dir/trained" "$dir/out" || fail "no skip line"
    [ ! -e "$dir/results/training" ] || fail "the TRAIN phase ran"
    /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['ok'] and s['phases'] == ['closed_loop'] \
      and s['skipped_phases'] == ['training'] and s['models_dir'] == sys.argv[2], s" "$dir/results/summary.json" "$dir/trained" \
      || fail "summary.json"
    grep -q -- "--model $dir/trained/inverse.pb" <(run --scenario "$dir/s.pbtxt" --models "$dir/trained" --print-commands) \
      || fail "the controller does not get the given model"
    rm "$dir/trained/inverse2.pb"
    run --scenario "$dir/s.pbtxt" --no-plots --models "$dir/trained" >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 2 ] && grep -q "models_dir = \"$dir/trained\": has no inverse2.pb" "$dir/err" || fail "incomplete folder: exit $rc"
    ;;
  crash)
    run --scenario "$dir/s.pbtxt" --no-plots >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 1 ] || fail "exit $rc, expected 1"
    grep -q "phase closed_loop: process controller (pid [0-9]*) exited with code 3" "$dir/err" || fail "error does not name the controller"
    grep -q "fake: giving up" "$dir/err" || fail "error does not show the log tail"
    /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['ok'] is False and 'controller' in s['error']" \
      "$dir/results/summary.json" || fail "summary does not record the failure"
    ;;
  interrupt)
    "$run" --pid-file "$pids" --scenario "$dir/s.pbtxt" --no-plots >"$dir/out" 2>"$dir/err" &
    pid=$!
    # wait until the tracking phase's processes are up, then Ctrl-C
    for _ in $(seq 100); do [ -f "$dir/results/closed_loop/controller.log" ] && break; sleep 0.05; done
    sleep 0.1
    [ -n "$(pids_alive "$pids")" ] || fail "no processes were started"
    kill -INT $pid
    wait $pid; rc=$?
    [ $rc -eq 130 ] || fail "exit $rc after SIGINT, expected 130"
    grep -q "interrupted" "$dir/err" || fail "no 'interrupted' message"
    ;;
  segv)
    run --scenario "$dir/s.pbtxt" --no-plots >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 1 ] || fail "exit $rc, expected 1"
    grep -q "phase closed_loop: process controller (pid [0-9]*) killed by signal 11" "$dir/err" || fail "error does not name the signal"
    ;;
  stubborn)
    # the controller ignores SIGTERM: after the 1 s grace it is killed, and the run says so
    run --scenario "$dir/s.pbtxt" --no-plots >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 1 ] || fail "exit $rc, expected 1"
    grep -q "phase closed_loop: process controller ignored SIGTERM and was killed" "$dir/err" || fail "error does not name the stubborn process"
    ;;
  parent_killed)
    # softloop-run dies of SIGKILL (no chance to clean up): PR_SET_PDEATHSIG stops every process it started
    "$run" --pid-file "$pids" --scenario "$dir/s.pbtxt" --no-plots >"$dir/out" 2>"$dir/err" &
    pid=$!
    for _ in $(seq 100); do [ -f "$dir/results/closed_loop/controller.log" ] && break; sleep 0.05; done
    sleep 0.1
    alive=$(pids_alive "$pids")
    echo "$alive" | grep -q "closed_loop controller" || fail "the controller is not running: $alive"
    kill -KILL $pid
    wait $pid 2>/dev/null
    ;;
  bad_scenario)
    sed -i 's/seed: 1/seed: 1 time { macro_step_s: -1 }/' "$dir/s.pbtxt"
    run --scenario "$dir/s.pbtxt" >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 2 ] || fail "exit $rc, expected 2"
    grep -q "s.pbtxt: time.macro_step_s = -1" "$dir/err" || fail "error does not name file, field and value"
    ;;
esac
left=$(cleanup_problems "$pids" "$dir/shm-before")
[ -z "$left" ] || fail "$left"
echo "orchestrate.$case: ok"
