#!/usr/bin/env bash
# CPU benchmark of softloop-topic hz (run by hand, not in the test suite; target: at most 5 % of one core at
# 1 kHz): probe_publisher writes RATE samples per second (probe::Reading, 152 B, reliable), softloop-topic hz
# listens for SECONDS, REPEATS times; prints the CPU fraction of each run (the process's CPU time over its wall
# time while listening, discovery excluded) and the rates it measured. Further arguments go to hz (--reliable:
# the reliable reader, alternated with the default one when given as ALTERNATE).
# usage: tests/bench/introspect/hz_cpu.sh [BUILD_DIR] [RATE] [SECONDS] [REPEATS] [HZ ARGS... | ALTERNATE]
set -euo pipefail
build=${1:-build} rate=${2:-1000} seconds=${3:-10} repeats=${4:-3}
shift $(( $# < 4 ? $# : 4 ))
variants=("$*")
[ "${1:-}" = ALTERNATE ] && variants=("" "--reliable")
bin=$build/bin
read -r domain < <("$bin/softloop-run" --reserve-domain-for $$)
tmp=$(mktemp -d)
pub=""
trap '[ -n "$pub" ] && kill -INT "$pub" 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"' EXIT
"$bin/probe_publisher" --domain "$domain" --rate "$rate" --count 0 > /dev/null 2>&1 &
pub=$!
echo "$(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg); ${rate} Hz, ${seconds} s per run"
for i in $(seq "$repeats"); do
  for v in "${variants[@]}"; do
    # shellcheck disable=SC2086  # $v is zero or more hz options
    "$bin/softloop-topic" hz probe/Reading --domain "$domain" --duration "$seconds" $v > "$tmp/hz.json" 2> /dev/null
    python3 - "$tmp/hz.json" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().splitlines()[-1])
print("%.2f %% of a core; %s samples, %s lost, %.3f Hz (source), %.3f Hz (reception); reader %s" %
      (100 * s["cpu_fraction"], s["samples"], s["lost_samples"], s["rate_hz"], s["reception_rate_hz"], s["reader_qos"]))
PY
  done
done
