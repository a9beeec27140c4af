#!/usr/bin/env bash
# A Cyclone DDS reader (cyclone_pose_reader, types by Cyclone's idlc from idl/softloop.idl) receives
# PoseMeasurement from a running softloop (physics in real time + sensing, Fast DDS 2.9 over UDP), with the same
# values softloop-sensing printed; softloop-topic still discovers the type and decodes the topic meanwhile.
# usage: cyclone_test.sh CYCLONE_READER BIN_DIR SOURCE_DIR
set -euo pipefail
reader=$1 bin=$2 src=$3
domain=$("$bin/softloop-run" --reserve-domain-for $$)  # free, reserved while we run
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
# Cyclone's default configuration: it picks the host's network interface, where Fast DDS announces its unicast
# locators (Fast DDS leaves loopback out of its announcements when the host has another interface, so a Cyclone
# restricted to lo discards every Fast DDS participant: "no unicast address").
unset CYCLONEDDS_URI

"$reader" "$domain" 150 25 > "$tmp/cyclone.txt" 2> "$tmp/cyclone.err" & rpid=$!; pids+=($rpid)
"$bin/softloop-physics" --domain "$domain" --model "$src/deploy/configs/octopus-1section.pbtxt" --participants sensing \
  --real-time 1 --duration 8 --log-level warn > "$tmp/physics.log" 2>&1 & ppid=$!; pids+=($ppid)
"$bin/softloop-sensing" --domain "$domain" --rate 50 --print --log-level warn > "$tmp/sensing.csv" 2> "$tmp/sensing.log" & spid=$!; pids+=($spid)
sleep 1.5
# the writer lives 6.5 s more, however long discovery takes under load (0.06-3 s measured); --duration: never a hang
"$bin/softloop-topic" echo PoseMeasurement --domain "$domain" --count 5 --duration 20 --json > "$tmp/topic.txt" 2> "$tmp/topic.err" || true
wait "$ppid" || { echo "physics failed"; cat "$tmp/physics.log"; exit 1; }
wait "$spid" || true
status=0
wait "$rpid" || status=$?
cat "$tmp/cyclone.err"
if [ "$status" -ne 0 ]; then echo "FAIL: the Cyclone reader did not get 150 samples"; head -3 "$tmp/cyclone.txt"; exit 1; fi
# every Cyclone sample equals what sensing published (sensing prints 9 decimals)
python3 - "$tmp/cyclone.txt" "$tmp/sensing.csv" "$tmp/topic.txt" <<'PY'
import json, sys
cy = [l.split() for l in open(sys.argv[1]) if l.strip()]
sensed = {}
for l in open(sys.argv[2]).read().splitlines()[1:]:
    c = l.split(",")
    sensed[int(c[2])] = (float(c[0]), [float(v) for v in c[3:6]])
bad = 0
for c in cy:
    seq, t, pos, robot = int(c[0]), int(c[1]), [float(v) for v in c[3:6]], c[6]
    st, sp = sensed[seq]
    if robot != "arm0" or abs(t * 1e-9 - st) > 1e-9 or any(abs(a - b) > 1e-9 for a, b in zip(pos, sp)):
        bad += 1
        print("mismatch", c, sensed[seq])
seqs = [int(c[0]) for c in cy]
assert seqs == list(range(seqs[0], seqs[0] + len(seqs))), "Cyclone sequence not contiguous"
lines = open(sys.argv[3]).read().splitlines()
summary = json.loads(lines[-1])
assert summary["samples"] == "5" and summary["type_name"] == "softloop::msg::PoseMeasurement", summary
sample = json.loads(lines[0])
assert sample["robot_id"] == "arm0" and len(sample["position"]) == 3, sample
print("cyclone: %d samples equal to softloop-sensing's; softloop-topic decoded %s" % (len(cy), summary["type_name"]))
sys.exit(1 if bad else 0)
PY
