#!/usr/bin/env bash
# Usage: tests/bench/robots/robots_bench.sh [--bin BIN_DIR] [--duration D] [--keep DIR] [--rt-priority P]
#                                          (--robots N | --sweep N1,N2,...)
# The load test of many robots: N robots on one reserved DDS domain, each a physics (octopus-1section, h = 10 ms),
# a sensing (100 Hz) and a controller (softloop-controller, 100 Hz, the paper's law without a model: it reads every
# pose and publishes a zero-tension TendonCommand at every control step, the whole DDS path of the closed loop
# without a trained network), all in real time (--real-time 1) for D seconds of wall time (default 60).
# Counted from every process's --report: the physics' late steps (deadline_misses: steps begun more than h late),
# dds_deadline_missed of every process (offered by the periodic writers, requested by the Clock readers), and the
# commands the physics received. A robot holds when every one of its counters is 0 and its physics received a
# command at (nearly) every step; N holds when every robot does.
# --sweep runs the values in order and stops after the first N that does not hold.
# --keep DIR: every process's log and report is kept in DIR/nN/ (a late physics step is logged with its time).
# --rt-priority P: every process runs under SCHED_FIFO at priority P (the services' --rt-priority; root or CAP_SYS_NICE).
# Prints a table row per N, and as its last line JSON: {"duration_s":..., "runs":[...], "largest_n_held": N}.
# Every process is stopped by the end of its run; the script checks that none is left and nothing new is in
# /dev/shm (exit 1 if so).
set -u
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
bin=$root/build/bin duration=60 sweep="" keep="" priority=()
while [ $# -gt 0 ]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --robots) sweep=$2; shift 2 ;;
    --sweep) sweep=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    --rt-priority) priority=(--rt-priority "$2"); shift 2 ;;
    *) echo "robots_bench: unknown argument $1 (--bin DIR, --duration S, --keep DIR, --rt-priority P, --robots N, --sweep N1,N2,...)" >&2; exit 2 ;;
  esac
done
[ -n "$sweep" ] || { echo "robots_bench: give --robots N or --sweep N1,N2,..." >&2; exit 2; }
model=$root/deploy/configs/octopus-1section.pbtxt
dir=$(mktemp -d /tmp/softloop-robots-bench-XXXXXX)
pids=()
trap 'for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; sleep 1; for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; [ -z "$keep" ] || { mkdir -p "$keep" && cp -r "$dir"/n* "$keep"/; }; rm -rf "$dir"' EXIT
. "$root/tests/multiprocess/cleanup.sh"
shm_snapshot "$dir/shm-before"
domain=$("$bin/softloop-run" --reserve-domain-for $$) || { echo "robots_bench: no free domain" >&2; exit 1; }

# One run of $1 robots; prints its JSON object (one line).
run() {
  local n=$1 r k run=$dir/n$1 failed=0
  mkdir -p "$run"
  # the participants first (they wait for the first Clock), then the physics: nobody misses the start
  for k in $(seq 0 $((n - 1))); do
    r=arm$k
    "$bin/softloop-sensing" --domain "$domain" --robot-id "$r" --timeout 120 --log-level warn "${priority[@]}" \
      --report "$run/$r.sensing.json" >"$run/$r.sensing.log" 2>&1 &
    pids+=($!)
    "$bin/softloop-controller" --domain "$domain" --robot-id "$r" --timeout 120 --log-level warn "${priority[@]}" \
      --robot-model "$model" --report "$run/$r.controller.json" >"$run/$r.controller.log" 2>&1 &
    pids+=($!)
  done
  sleep 2
  for k in $(seq 0 $((n - 1))); do
    r=arm$k
    "$bin/softloop-physics" --model "$model" --domain "$domain" --robot-id "$r" --real-time 1 --duration "$duration" \
      --timeout 120 --log-level warn "${priority[@]}" --report "$run/$r.physics.json" >"$run/$r.physics.log" 2>&1 &
    pids+=($!)
  done
  for p in "${pids[@]}"; do
    wait "$p" || { failed=$((failed + 1)); echo "robots_bench: N=$n: process $p exited $?" >&2; }
  done
  printf '%s robots-bench\n' "${pids[@]}" >"$run/pids"
  pids=()
  left=$(cleanup_problems "$run/pids" "$dir/shm-before")
  [ -z "$left" ] || { echo "robots_bench: N=$n: $left" >&2; failed=$((failed + 1)); }
  /usr/bin/python3 - "$run" "$n" "$duration" "$failed" <<'EOP'
import json, os, sys
run, n, duration, failed = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
steps_expected = round(duration * 100)  # h = 10 ms
tot = {"physics_late_steps": 0, "dds_deadline_missed": 0, "commands_received": 0, "physics_steps": 0,
       "poses_published": 0, "controller_commands": 0, "missing_reports": 0}
worst = {"commands_received_min": None, "robots_not_held": 0}
for k in range(n):
    c = {}
    for proc in ("physics", "sensing", "controller"):
        path = os.path.join(run, f"arm{k}.{proc}.json")
        try:
            c[proc] = json.load(open(path))["counters"]
        except (OSError, ValueError, KeyError):
            c[proc] = None
            tot["missing_reports"] += 1
    ph, se, co = c["physics"] or {}, c["sensing"] or {}, c["controller"] or {}
    late = int(ph.get("deadline_misses", 0))
    dds = sum(int(x.get("dds_deadline_missed", 0)) for x in (ph, se, co))
    received = int(ph.get("commands_received", 0))
    tot["physics_late_steps"] += late
    tot["dds_deadline_missed"] += dds
    tot["commands_received"] += received
    tot["physics_steps"] += int(ph.get("steps", 0))
    tot["poses_published"] += int(se.get("poses_published", 0))
    tot["controller_commands"] += int(co.get("commands_published", 0))
    m = worst["commands_received_min"]
    worst["commands_received_min"] = received if m is None else min(m, received)
    # held: no late step, no DDS deadline miss, every report there, commands at >= 99 % of the steps
    if late or dds or None in c.values() or received < 0.99 * steps_expected:
        worst["robots_not_held"] += 1
held = failed == 0 and tot["missing_reports"] == 0 and worst["robots_not_held"] == 0
print(json.dumps({"robots": n, "duration_s": duration, "steps_expected_per_robot": steps_expected,
                  **tot, **worst, "processes_failed": failed, "held": held}))
EOP
}

echo "robots_bench: domain $domain, $duration s per run, $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p' | head -n 1)${priority[*]:+, ${priority[*]}}"
printf '%-4s %-6s %-11s %-11s %-13s %-14s %-9s %s\n' N held late_steps dds_missed commands_recv min_per_robot failed load
results=()
for n in ${sweep//,/ }; do
  load_before=$(cut -d' ' -f1 /proc/loadavg)
  run "$n" >"$dir/n$n.result"  # not in a subshell: the EXIT trap sees its processes
  line=$(tail -n 1 "$dir/n$n.result")
  load_after=$(cut -d' ' -f1 /proc/loadavg)
  line=$(/usr/bin/python3 -c "import json,sys; d=json.loads(sys.argv[1]); d['load_before']=float(sys.argv[2]); d['load_after']=float(sys.argv[3]); print(json.dumps(d))" "$line" "$load_before" "$load_after")
  results+=("$line")
  /usr/bin/python3 -c "
import json, sys
d = json.loads(sys.argv[1])
print('%-4d %-6s %-11d %-11d %-13d %-14s %-9d %s' % (d['robots'], 'yes' if d['held'] else 'no', d['physics_late_steps'],
      d['dds_deadline_missed'], d['commands_received'], d['commands_received_min'], d['processes_failed'],
      '%s -> %s' % (d['load_before'], d['load_after'])))" "$line"
  held=$(/usr/bin/python3 -c "import json,sys; print(json.loads(sys.argv[1])['held'])" "$line")
  [ "$held" = True ] || break
done
printf '%s\n' "${results[@]}" | /usr/bin/python3 -c "
import json, sys
runs = [json.loads(l) for l in sys.stdin if l.strip()]
held = [r['robots'] for r in runs if r['held']]
print(json.dumps({'duration_s': runs[0]['duration_s'], 'runs': runs, 'largest_n_held': max(held) if held else 0}))"
