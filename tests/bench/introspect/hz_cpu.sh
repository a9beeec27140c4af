#!/usr/bin/env bash
# CPU benchmark of softloop-topic hz (run by hand, not in the test suite; target: at most 5 % of one core at
# 1 kHz): probe_publisher writes RATE samples per second (probe::Reading, 152 B, reliable), softloop-topic hz
# listens for SECONDS, REPEATS times; prints the CPU fraction of each run (the process's CPU time over its wall
# time while listening, discovery excluded) and the rates it measured.
# usage: tests/bench/introspect/hz_cpu.sh [BUILD_DIR] [RATE] [SECONDS] [REPEATS]
set -euo pipefail
build=${1:-build} rate=${2:-1000} seconds=${3:-10} repeats=${4:-3}
bin=$build/bin
read -r domain < <("$bin/softloop-run" --reserve-domain-for $$)
tmp=$(mktemp -d)
pub=""
trap '[ -n "$pub" ] && kill -INT "$pub" 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"' EXIT
"$bin/probe_publisher" --domain "$domain" --rate "$rate" --count 0 > /dev/null 2>&1 &
pub=$!
echo "$(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg); ${rate} Hz, ${seconds} s per run"
for i in $(seq "$repeats"); do
  "$bin/softloop-topic" hz probe/Reading --domain "$domain" --duration "$seconds" > "$tmp/hz.json" 2> /dev/null
  python3 - "$tmp/hz.json" <<'PY'
import json, sys
s = json.loads(open(sys.argv[1]).read().splitlines()[-1])
print("%.2f %% of a core; %s samples, %.3f Hz (source), %.3f Hz (reception)" %
      (100 * s["cpu_fraction"], s["samples"], s["rate_hz"], s["reception_rate_hz"]))
PY
done
