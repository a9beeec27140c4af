#!/usr/bin/env bash
# Usage: experiment_test.sh SOFTLOOP_EXPERIMENT CASE
# softloop-experiment over softloop-run over fake services (tests/multiprocess/orchestrate/fake_service.sh): no DDS,
# seconds per case. CASE = cache | resume | failure | merge | parallel | refusal | interrupt | crossing.
set -u
exp=$1 case=$2
here=$(cd "$(dirname "$0")" && pwd)
fake=$here/../orchestrate/fake_service.sh
dir=$(mktemp -d "/tmp/softloop-experiment-$case-XXXXXX")
. "$here/../cleanup.sh"
shm_snapshot "$dir/shm-before"
fail() { echo "experiment.$case: FAIL: $*" >&2; echo "--- output"; cat "$dir"/out* "$dir"/err* 2>/dev/null | tail -40; exit 1; }
cleanup() { rm -rf "$dir"; }
trap cleanup EXIT
ours() { pgrep -f -- "$dir" | grep -v "^$$\$" || true; }
py=/usr/bin/python3
# json FILE EXPR: prints the Python expression over the parsed file (r)
json() { "$py" -c "import json,sys; r=json.load(open(sys.argv[1])); print($2)" "$1"; }

echo "" >"$dir/arm.pbtxt"
cat >"$dir/s.pbtxt" <<EOT
name: "fake" robot_model: "$here/../../../deploy/configs/octopus-1section.pbtxt" seed: 1 results_dir: "$dir/unused" stop_grace_s: 1
defaults {
  physics { launch { program: "$fake" extra_args: ["--fake-behave", "physics"] } }
  sensing { launch { program: "$fake" } }
  trainer { babble_duration_s: 2 launch { program: "$fake" extra_args: ["--fake-behave", "trainer"] } }
  planner { paths: 1 segment_s: 0.1 dwell_s: 0.1 min_segment_m: 0 launch { program: "$fake" } }
  controller { launch { program: "$fake" extra_args: ["--fake-behave", "serve"] } }
}
phases { name: "training" kind: TRAIN processes { sensing { noise_sigma_m: 0 latency_s: 0 } } }
phases { name: "closed_loop" kind: TRACK }
EOT
run() { "$exp" run --scenario "$dir/s.pbtxt" --no-plots "$@"; }

case $case in
  cache)
    # A latency sweep trains once; a second, larger latency x noise sweep sharing the cache trains nothing.
    run --vary defaults.controller.latency_s=0,0.02 --jobs 2 --results-dir "$dir/a" --cache-dir "$dir/cache" \
      >"$dir/out1" 2>"$dir/err1" || fail "first run exit $?"
    [ "$(json "$dir/a/experiment.json" "r['trainings_run'], r['points_done'], r['points_total']")" = "1 2 2" ] \
      || fail "first run: $(json "$dir/a/experiment.json" "r['trainings_run'], r['points_done']")"
    run --vary defaults.controller.latency_s=0,0.02,0.05 --vary defaults.sensing.noise_sigma_m=0,0.001 --jobs 2 \
      --results-dir "$dir/b" --cache-dir "$dir/cache" >"$dir/out2" 2>"$dir/err2" || fail "second run exit $?"
    [ "$(json "$dir/b/experiment.json" "r['trainings_run'], r['points_done'], r['trainings'][0]['status']")" = "0 6 cached" ] \
      || fail "second run trained: $(json "$dir/b/experiment.json" "r['trainings_run'], r['points_done']")"
    [ "$(ls "$dir/cache" | wc -l)" = 1 ] || fail "cache holds $(ls "$dir/cache")"
    [ "$(grep -c ',closed_loop,' "$dir/b/results.csv")" = 6 ] || fail "results.csv rows"
    head -1 "$dir/b/results.csv" | grep -q "^point,repeat,seed,defaults.controller.latency_s,defaults.sensing.noise_sigma_m,phase,kind,ok," \
      || fail "results.csv header: $(head -1 "$dir/b/results.csv")"
    grep -q "p0005-r0,0,1,0.05,0.001,closed_loop,track,1," "$dir/b/results.csv" || fail "results.csv row of the last point"
    grep -q "softloop-experiment run --scenario" "$dir/b/report.md" || fail "report.md has no command"
    tail -n 1 "$dir/out2" | grep -q "$dir/b/experiment.json" || fail "last line is not experiment.json"
    grep -q "^\[experiment\] points 6/6 done, 0 failed" "$dir/out2" || fail "no progress line"
    # the same command again: everything is done, nothing runs
    run --vary defaults.controller.latency_s=0,0.02 --results-dir "$dir/a" --cache-dir "$dir/cache" >"$dir/out3" 2>&1 \
      || fail "third run exit $?"
    [ "$(json "$dir/a/experiment.json" "[p['status'] for p in r['points']], r['trainings_run']")" = "['skipped', 'skipped'] 0" ] \
      || fail "rerun did not skip: $(json "$dir/a/experiment.json" "[p['status'] for p in r['points']]")"
    ;;
  resume)
    # Killed (SIGKILL) after two points; the same command then runs only the others.
    "$exp" run --scenario "$dir/s.pbtxt" --no-plots --vary defaults.controller.latency_s=0,0.01,0.02,0.03,0.04,0.05 \
      --jobs 1 --results-dir "$dir/r" >"$dir/out1" 2>"$dir/err1" &
    pid=$!
    for _ in $(seq 600); do
      n=$(ls "$dir"/r/points/*/run/summary.json 2>/dev/null | wc -l)
      [ "$n" -ge 2 ] && break
      sleep 0.05
    done
    [ "$n" -ge 2 ] || fail "two points never finished"
    kill -KILL $pid
    wait $pid 2>/dev/null
    for _ in $(seq 100); do [ -z "$(ours)" ] && break; sleep 0.1; done
    [ -z "$(ours)" ] || fail "processes left running after the kill: $(ours)"
    done_before=$(for f in "$dir"/r/points/*/run/summary.json; do
      json "$f" "r['ok']" | grep -q True && echo "$f"; done)
    [ -n "$done_before" ] || fail "no point finished before the kill"
    [ "$(echo "$done_before" | wc -l)" -lt 6 ] || fail "every point finished before the kill"
    stamps=$(stat -c %Y.%s $done_before | md5sum)
    run --vary defaults.controller.latency_s=0,0.01,0.02,0.03,0.04,0.05 --jobs 1 --results-dir "$dir/r" \
      >"$dir/out2" 2>"$dir/err2" || fail "resumed run exit $?"
    [ "$(stat -c %Y.%s $done_before | md5sum)" = "$stamps" ] || fail "finished points ran again"
    skipped=$(json "$dir/r/experiment.json" "sum(p['status'] == 'skipped' for p in r['points'])")
    [ "$skipped" = "$(echo "$done_before" | wc -l)" ] || fail "skipped $skipped, finished before: $done_before"
    [ "$(json "$dir/r/experiment.json" "r['points_done'], r['trainings_run']")" = "6 0" ] \
      || fail "after resume: $(json "$dir/r/experiment.json" "r['points_done'], r['trainings_run']")"
    ;;
  failure)
    # The second point's controller crashes: it is reported with its log; the others finish.
    run --vary defaults.controller.launch.extra_args.1=serve,crash --jobs 2 --results-dir "$dir/f" \
      >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 1 ] || fail "exit $rc, expected 1"
    [ "$(json "$dir/f/experiment.json" "r['points_done'], r['points_failed'], r['points'][1]['status']")" = "1 1 failed" ] \
      || fail "record: $(json "$dir/f/experiment.json" "r['points_done'], r['points_failed']")"
    json "$dir/f/experiment.json" "r['points'][1]['error']" | grep "process controller (pid [0-9]*) exited with code 3" >/dev/null \
      || fail "the error does not name the controller"
    grep -q "point p0001-r0 failed: phase closed_loop: process controller" "$dir/out" || fail "no failure line on the terminal"
    grep -q '`p0001-r0` failed: phase closed_loop: process controller' "$dir/f/report.md" || fail "report.md lists no failure"
    grep -q "p0001-r0,0,1,crash,closed_loop,track,0," "$dir/f/results.csv" || fail "results.csv has no failed row"
    ;;
  merge)
    # Two machines each ran half (--shard); report merges the two folders.
    for k in 0 1; do
      run --vary defaults.controller.latency_s=0,0.01,0.02 --shard $k/2 --results-dir "$dir/m$k" >"$dir/out$k" 2>&1
      [ $? -eq 1 ] || fail "shard $k: a partial run must exit 1"
    done
    [ "$(json "$dir/m0/experiment.json" "r['points_done']")" = 2 ] || fail "shard 0 ran $(json "$dir/m0/experiment.json" "r['points_done']")"
    [ "$(json "$dir/m1/experiment.json" "r['points_done']")" = 1 ] || fail "shard 1 ran $(json "$dir/m1/experiment.json" "r['points_done']")"
    "$exp" report "$dir/m0" "$dir/m1" --out "$dir/merged" --no-plots >"$dir/out" 2>"$dir/err" || fail "report exit $?"
    [ "$(json "$dir/merged/experiment.json" "r['points_done'], r['points_total'], r['ok']")" = "3 3 True" ] \
      || fail "merged: $(json "$dir/merged/experiment.json" "r['points_done'], r['points_total']")"
    [ "$(grep -c ',closed_loop,track,1,' "$dir/merged/results.csv")" = 3 ] || fail "merged results.csv"
    [ "$(grep -c ',training,train,1,' "$dir/merged/results.csv")" = 3 ] || fail "merged results.csv lacks the training rows"
    ;;
  parallel)
    # plan's job lists, run by GNU parallel, then report.
    command -v parallel >/dev/null || fail "GNU parallel is not installed (deploy/install-deps.sh)"
    "$exp" plan --scenario "$dir/s.pbtxt" --vary defaults.controller.latency_s=0,0.02 --repeats 2 --results-dir "$dir/p" \
      >"$dir/out" 2>"$dir/err" || fail "plan exit $?"
    [ "$(wc -l <"$dir/p/jobs/train.jobs")" = 2 ] || fail "train.jobs: $(cat "$dir/p/jobs/train.jobs")"
    [ "$(wc -l <"$dir/p/jobs/points.jobs")" = 4 ] || fail "points.jobs: $(cat "$dir/p/jobs/points.jobs")"
    parallel --will-cite --jobs 2 <"$dir/p/jobs/train.jobs" || fail "parallel: trainings"
    parallel --will-cite --jobs 2 <"$dir/p/jobs/points.jobs" || fail "parallel: points"
    "$exp" report "$dir/p" --no-plots >"$dir/out2" 2>"$dir/err2" || fail "report exit $?"
    [ "$(json "$dir/p/experiment.json" "r['points_done'], r['points_total']")" = "4 4" ] || fail "after parallel"
    ;;
  refusal)
    run --vary defaults.sensing.rate_hz=100,-5 --results-dir "$dir/x" >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 2 ] || fail "exit $rc, expected 2"
    grep -q "axis defaults.sensing.rate_hz = -5: phases\[0\].processes.sensing.rate_hz = -5: must be a positive number" "$dir/err" \
      || fail "the refusal does not name the axis and value: $(cat "$dir/err")"
    [ ! -e "$dir/x" ] || fail "something was written before the refusal"
    run --vary defaults.controler.latency_s=0 --results-dir "$dir/x" >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 2 ] && grep -q 'has no field "controler"' "$dir/err" || fail "unknown path: $(cat "$dir/err")"
    # crossings: an axis that is none, a phase the scenario does not have, a malformed flag
    run --vary defaults.controller.latency_s=0,0.02 --crossing latency:closed_loop:training --results-dir "$dir/x" \
      >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 2 ] && grep -q 'crossings\[0\].axis = "latency": not an axis of the experiment (axes: defaults.controller.latency_s)' "$dir/err" \
      || fail "crossing axis: exit $rc, $(cat "$dir/err")"
    run --vary defaults.controller.latency_s=0,0.02 --crossing defaults.controller.latency_s:closed_loop:open_loop \
      --results-dir "$dir/x" >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 2 ] && grep -q 'crossings\[0\].versus_phase = "open_loop": not a phase of the scenario .* (phases: training, closed_loop)' "$dir/err" \
      || fail "crossing phase: exit $rc, $(cat "$dir/err")"
    run --vary defaults.controller.latency_s=0,0.02 --crossing defaults.controller.latency_s --results-dir "$dir/x" \
      >"$dir/out" 2>"$dir/err"; rc=$?
    [ $rc -eq 2 ] && grep -q -- '--crossing defaults.controller.latency_s: must be AXIS:PHASE:VERSUS_PHASE' "$dir/err" \
      || fail "crossing flag: exit $rc, $(cat "$dir/err")"
    [ ! -e "$dir/x" ] || fail "something was written before a crossing's refusal"
    ;;
  crossing)
    # --crossing over two shards merged by report: the fake planner's path gives both phases the same RMS error,
    # so closed loop >= open loop already at the smallest latency, at both noise levels.
    { cat "$dir/s.pbtxt"; echo 'phases { name: "open_loop" kind: TRACK processes { controller { mode: OPEN } } }'; } >"$dir/s2.pbtxt"
    for k in 0 1; do
      "$exp" run --scenario "$dir/s2.pbtxt" --no-plots --vary defaults.sensing.latency_s+defaults.controller.latency_s=0,0.02 \
        --vary defaults.sensing.noise_sigma_m=0,0.001 --crossing defaults.sensing.latency_s:closed_loop:open_loop \
        --shard $k/2 --results-dir "$dir/c$k" >"$dir/out$k" 2>&1
      [ $? -eq 1 ] || fail "shard $k: a partial run must exit 1"
    done
    grep -q "| 0.001 | — (no successful run of closed_loop at defaults.sensing.latency_s = 0, open_loop at" "$dir/c0/report.md" \
      || fail "shard 0's report does not say which runs its crossing lacks: $(grep -A7 '## Crossings' "$dir/c0/report.md")"
    "$exp" report "$dir/c0" "$dir/c1" --out "$dir/merged" --no-plots >"$dir/out" 2>"$dir/err" || fail "report exit $?"
    grep -q "^## Crossings" "$dir/merged/report.md" || fail "report.md has no crossings"
    [ "$(grep -c "≤ 0 (closed_loop ≥ open_loop already at the smallest value)" "$dir/merged/report.md")" = 2 ] \
      || fail "report.md: $(grep -A6 '## Crossings' "$dir/merged/report.md")"
    [ "$(json "$dir/merged/experiment.json" "[(x['axes']['defaults.sensing.noise_sigma_m'], x['status'], x['value']) for x in r['crossing_results'][0]['rows']]")" \
      = "[('0', 'below_grid', 0), ('0.001', 'below_grid', 0)]" ] || fail "experiment.json: $(json "$dir/merged/experiment.json" "r['crossing_results']")"
    [ "$(wc -l <"$dir/merged/crossings.csv")" = 5 ] || fail "crossings.csv: $(cat "$dir/merged/crossings.csv")"
    ;;
  interrupt)
    # Ctrl-C: every softloop-run stopped, the record says interrupted, the same command resumes.
    "$exp" run --scenario "$dir/s.pbtxt" --no-plots --vary defaults.controller.latency_s=0,0.01,0.02,0.03 --jobs 1 \
      --results-dir "$dir/i" >"$dir/out" 2>"$dir/err" &
    pid=$!
    for _ in $(seq 200); do [ -d "$dir/i/points/p0000-r0/run" ] && break; sleep 0.05; done
    sleep 0.3
    kill -INT $pid
    wait $pid; rc=$?
    [ $rc -eq 130 ] || fail "exit $rc after SIGINT, expected 130"
    grep -q "interrupted; run the same command again to resume" "$dir/out" || fail "no resume hint"
    [ "$(json "$dir/i/experiment.json" "r['ok'], 'interrupted' in [p['status'] for p in r['points']]")" = "False True" ] \
      || fail "record after Ctrl-C: $(json "$dir/i/experiment.json" "[p['status'] for p in r['points']]")"
    ;;
esac
left=$(ours)
[ -z "$left" ] || fail "processes left running: $left"
# every process any softloop-run of the experiment started (its --pid-file beside each scenario), and /dev/shm
find "$dir" -name pids -exec cat {} + >"$dir/all-pids" 2>/dev/null
left=$(cleanup_problems "$dir/all-pids" "$dir/shm-before")
[ -z "$left" ] || fail "$left"
echo "experiment.$case: ok"
