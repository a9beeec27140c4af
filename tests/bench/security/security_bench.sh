#!/usr/bin/env bash
# Usage: tests/bench/security/security_bench.sh [BIN_DIR] [STEPS] [REPEATS]
# What DDS Security costs, open against secured in one run, alternating (open, secured, open, ...):
#  - the lockstep overhead per macro step of physics + sensing + cmd (h = 10 ms, STEPS steps, default 2000):
#    (the physics' stepping wall time - its plant time) / steps, from its --report (handshakes excluded);
#  - the transport floor: softloop-ping's one-way latency p50 / p99 over 2000 round trips.
# Last line: JSON with the medians over REPEATS (default 2) and the secured / open ratios.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
bin=${1:-$root/build/bin} steps=${2:-2000} repeats=${3:-2}
dir=$(mktemp -d /tmp/softloop-security-bench-XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$root/deploy/security/make-security.sh" "$dir/sec" >/dev/null
domain=$((1 + $$ % 232))
duration=$(/usr/bin/python3 -c "print($steps * 0.01)")
/usr/bin/python3 - "$dir/inputs.csv" "$duration" <<'EOP'
import random, sys
random.seed(7)
with open(sys.argv[1], "w") as f:
    f.write("t,T0,T1,T2\n")
    for k in range(int(float(sys.argv[2]) / 0.1)):
        f.write(f"{k * 0.1:.1f},{random.uniform(0, 3):.3f},{random.uniform(0, 3):.3f},{random.uniform(0, 3):.3f}\n")
EOP
lockstep() {  # $1 = file prefix, $2.. = extra flags per process: "" or the security folder
  local sec=$2 a=() b=() c=()
  [ -z "$sec" ] || { a=(--security "$sec/physics"); b=(--security "$sec/sensing"); c=(--security "$sec/cmd"); }
  "$bin/softloop-physics" --model "$root/deploy/configs/octopus-1section.pbtxt" --domain "$domain" "${a[@]}" \
    --participants sensing,cmd --duration "$duration" --report "$dir/$1.json" >"$dir/$1.log" 2>&1 &
  local p=$!
  "$bin/softloop-sensing" --domain "$domain" "${b[@]}" >/dev/null 2>&1 &
  local s=$!
  "$bin/softloop-cmd" --domain "$domain" "${c[@]}" --inputs "$dir/inputs.csv" >/dev/null 2>&1
  wait $p $s
  /usr/bin/python3 -c "
import json, sys
c = json.load(open(sys.argv[1]))['counters']
print((int(c['loop_ns']) - int(c['plant_ns'])) / int(c['steps']) / 1e3)" "$dir/$1.json"
}
ping() { "$bin/softloop-ping" --domain "$domain" --count 2000 "$@" | tail -n 1; }
results=()
for r in $(seq "$repeats"); do
  for mode in open secured; do
    sec=""; flags=()
    [ $mode = open ] || { sec=$dir/sec; flags=(--security "$dir/sec/ping"); }
    us=$(lockstep "$mode-$r" "$sec")
    p=$(ping "${flags[@]}")
    echo "security_bench: $mode: lockstep overhead $us us per step; ping $p"
    results+=("$mode $us $p")
  done
done
printf '%s\n' "${results[@]}" | /usr/bin/python3 -c "
import json, statistics, sys
rows = {}
for line in sys.stdin:
    mode, us, ping = line.split(' ', 2)
    p = json.loads(ping)
    rows.setdefault(mode, []).append((float(us), p['one_way_p50_us'], p['one_way_p99_us']))
m = {k: [statistics.median(x[i] for x in v) for i in range(3)] for k, v in rows.items()}
out = {'steps': $steps, 'repeats': $repeats}
for k, (us, p50, p99) in m.items():
    out[k] = {'overhead_per_step_us': round(us, 1), 'one_way_p50_us': p50, 'one_way_p99_us': p99}
out['overhead_ratio'] = round(m['secured'][0] / m['open'][0], 2)
out['one_way_p50_ratio'] = round(m['secured'][1] / m['open'][1], 2)
print(json.dumps(out))"
