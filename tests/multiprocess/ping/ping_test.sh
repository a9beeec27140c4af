#!/usr/bin/env bash
# Usage: ping_test.sh BIN_DIR
# softloop-ping (the transport floor softloop-run measures before a real-time phase) completes its round trips
# whatever --robot-id the service was given, and reports them as its last line.
set -u
bin=$1
domain=$("$bin/softloop-run" --reserve-domain-for $$) || { echo "ping: FAIL: no free domain"; exit 1; }
out=$(timeout 60 "$bin/softloop-ping" --domain "$domain" --count 200 --robot-id arm7 2>&1)
rc=$?
[ $rc -eq 0 ] || { echo "ping: FAIL: exit $rc: $out"; exit 1; }
echo "$out" | tail -n 1 | /usr/bin/python3 -c "
import json, sys
r = json.load(sys.stdin)
assert r['round_trips'] == 200, r
assert 0 < r['one_way_p50_us'] <= r['one_way_p99_us'], r
print('ping: ok:', r)"
