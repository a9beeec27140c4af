#!/usr/bin/env bash
# Benchmark of a TRAIN phase's macro step (run by hand, not in the test suite): the demo's 70 s of babbling
# (deploy/scenarios/demo.pbtxt's physics, sensing and trainer; one-epoch, four-neuron models, so that the phase is
# the babbling) in steps of time.macro_step_s = 0.01 s against time.train_step_s = STEP, without and with
# recording, alternating, ROUNDS times. Prints per run the physics' macro steps and its stepping wall time
# (physics.report.json: loop_ns, of which plant_ns integrating and wait_ns waiting for StepAcks), then the
# SHA-256 of every run's dataset.pb: they must all be the same.
# usage: tests/bench/cosim/babbling_step.sh [BUILD_DIR] [STEP] [ROUNDS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd) step=${2:-0.5} rounds=${3:-1}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "$(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg)"
for h in none "$step"; do
  for record in false true; do
    cat > "$tmp/$h-$record.pbtxt" <<PB
name: "the demo's babbling, step $h, record $record"
robot_model: "$root/deploy/configs/octopus-1section.pbtxt"
seed: 1
results_dir: "$tmp/run-$h-$record"
record: $record
time { mode: LOCKSTEP macro_step_s: 0.01 $([ "$h" = none ] || echo "train_step_s: $h") step_timeout_s: 30 }
defaults {
  physics { rate_hz: 100 dynamics: "second" }
  sensing { rate_hz: 100 latency_s: 0 noise_sigma_m: 0 }
  trainer { rate_hz: 100 babble_duration_s: 70 epochs: 1 hidden_forward: 4 hidden_inverse: 4 divide: "random" }
}
phases { name: "training" kind: TRAIN }
PB
  done
done
for i in $(seq "$rounds"); do
  for v in none-false "$step"-false none-true "$step"-true; do
    rm -rf "$tmp/run-$v"
    "$build/bin/softloop-run" --scenario "$tmp/$v.pbtxt" > "$tmp/$v.log" 2>&1 || { cat "$tmp/$v.log"; exit 1; }
    python3 - "$tmp/run-$v/training/physics.report.json" "$v" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["counters"]
step, record = sys.argv[2].split("-")
print("step %-4s record %-5s: %5s macro steps, stepping %.2f s (plant %.2f s, waiting %.2f s)" %
      ("0.01" if step == "none" else step, record, c["steps"], int(c["loop_ns"]) / 1e9, int(c["plant_ns"]) / 1e9,
       int(c["wait_ns"]) / 1e9))
PY
  done
done
(cd "$tmp" && sha256sum run-*/training/models/dataset.pb)
