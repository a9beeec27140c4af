#!/usr/bin/env bash
# Load benchmark of softloop-record (run by hand, not in the test suite): probe_publisher writes RATE small
# samples per second (probe::Reading, 152 B serialized, reliable, keep-all history of 2 s of samples: a write waits
# for the recorder's acknowledgements rather than drop a sample) for SECONDS; softloop-record records them; the
# summary must show every sample and zero gaps, and the publisher must have held the rate (it prints how long its
# writes took). Also measures softloop-topic hz on the stream.
# usage: tests/bench/record/record_load.sh [BUILD_DIR] [RATE] [SECONDS]
set -euo pipefail
build=${1:-build} rate=${2:-10000} seconds=${3:-30}
bin=$build/bin
domain=$("$bin/softloop-run" --reserve-domain-for $$) || { echo "record_load: no free domain" >&2; exit 1; }
tmp=$(mktemp -d)
pids=()
trap 'for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; rm -rf "$tmp"' EXIT
count=$(( rate * seconds ))
"$bin/softloop-record" --domain "$domain" --out "$tmp/load.db" > "$tmp/record.json" 2> "$tmp/record.log" & rec=$!; pids+=($rec)
sleep 1
"$bin/probe_publisher" --domain "$domain" --rate "$rate" --count "$count" --keep-all --depth $(( 2 * rate )) --wait 10 \
  --linger 5 > "$tmp/pub.txt" 2> "$tmp/pub.log" &
pub=$!; pids+=($pub)
sleep 2
"$bin/softloop-topic" hz probe/Reading --domain "$domain" --duration 10 > "$tmp/hz.json" 2> /dev/null || true
wait "$pub" || echo "record_load: probe_publisher exited $?" >&2
sleep 1
kill -INT "$rec"; wait "$rec"
cat "$tmp/pub.txt"
grep "^probe_publisher" "$tmp/pub.log" || true
grep -v "^recording\|^  writer" "$tmp/record.log" || true
python3 - "$tmp/record.json" "$tmp/hz.json" "$count" "$(stat -c %s "$tmp/load.db")" <<'PY'
import json, sys
r = json.loads(open(sys.argv[1]).read().splitlines()[-1])
hz = json.loads(open(sys.argv[2]).read().splitlines()[-1])
count, size = int(sys.argv[3]), int(sys.argv[4])
n = int(r["messages"].get("probe/Reading", 0))
print("recorded %d of %d samples, %s gaps (%s lost), %d transactions, %.1f s, %s B of samples, file %.1f MB" %
      (n, count, r["gaps"], r["lost"], int(r["transactions"]), r["seconds"], r["bytes"], size / 1e6))
print("softloop-topic hz meanwhile: %.1f Hz (source), %.1f Hz (reception), %.1f %% of a core" %
      (hz["rate_hz"], hz["reception_rate_hz"], 100 * hz["cpu_fraction"]))
sys.exit(0 if n == count and r["gaps"] == "0" else 1)
PY
