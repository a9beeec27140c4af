#!/usr/bin/env bash
# The long results of the README as regression tests: runs each group's command and compares what it wrote
# with tests/results/expected.json (tests/results/results.py). The fast groups (physics, loop, the demo's
# checked-in landing) run in deploy/test.sh.
# Usage: deploy/results.sh [GROUP...]      GROUP = learning | demo | bench | control (default: all four; on an
#                                         idle 2-core machine about 3.5 min + 1.5 min + 1 min + 15 s)
# Exit 1 if any number is outside its tolerance.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build}
R="/usr/bin/python3 $root/tests/results/results.py"
groups=("$@")
[ ${#groups[@]} -gt 0 ] || groups=(learning demo bench control)
"$root/deploy/build.sh" || exit 1
mkdir -p "$root/runs"
status=0
for g in "${groups[@]}"; do
  case $g in
    learning)
      "$root/services/learn/arm_study.sh" "$build" "$root/runs/learn-study" >"$root/runs/learn-study.log" 2>&1 \
        || { echo "results: the learning study failed, see runs/learn-study.log"; status=1; continue; } ;;
    demo)
      (cd "$root" && "$build/bin/softloop-run" --scenario deploy/scenarios/demo.pbtxt --results-dir runs/demo) \
        >"$root/runs/demo.log" 2>&1 || { echo "results: the demo failed, see runs/demo.log"; status=1; continue; } ;;
    bench)
      mkdir -p "$root/runs/physics-bench"
      "$build/bin/physics_bench" --benchmark_filter=Babbling --benchmark_out="$root/runs/physics-bench/physics_bench.json" \
        --benchmark_out_format=json >"$root/runs/physics-bench.log" 2>&1 \
        || { echo "results: physics_bench failed, see runs/physics-bench.log"; status=1; continue; } ;;
    control)
      mkdir -p "$root/runs/control-bench"
      "$build/bin/control_bench" >"$root/runs/control-bench/control_bench.out" 2>&1 \
        || { echo "results: control_bench failed, see runs/control-bench/control_bench.out"; status=1; continue; } ;;
    *) echo "results: unknown group '$g' (learning, demo, bench, control)"; exit 2 ;;
  esac
  dir=$($R list "$g" | sed -n 's/.*results in \([^;]*\);.*/\1/p')
  $R compare "$g" "$root/$dir" || status=1
done
exit $status
