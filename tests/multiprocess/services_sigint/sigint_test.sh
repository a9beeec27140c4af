#!/usr/bin/env bash
# Usage: sigint_test.sh BIN_DIR SOURCE_DIR SERVICE
# SIGINT stops the service cleanly: it is started alone on a free private domain (softloop-run
# --reserve-domain-for), waiting for its peers, and after SIGINT it must exit 0 within 10 s, leaving no process
# of its group and nothing new in /dev/shm.
set -u
bin=$1 src=$2 service=$3
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../cleanup.sh"
dir=$(mktemp -d "/tmp/softloop-sigint-$service-XXXXXX")
trap 'rm -rf "$dir"' EXIT
fail() { echo "sigint.$service: FAIL: $*" >&2; echo "--- log"; tail -n 20 "$dir/log"; exit 1; }
domain=$("$bin/softloop-run" --reserve-domain-for $$) || fail "no free domain"
M=$src/deploy/configs/octopus-1section.pbtxt
case $service in
  physics) args=(--model "$M" --participants sensing) ;;
  sensing) args=() ;;
  cmd) printf 't,T0,T1,T2\n0,1,0,0\n' >"$dir/in.csv"; args=(--inputs "$dir/in.csv") ;;
  controller) args=(--robot-model "$M" --law mpc) ;;
  planner)
    "$bin/softloop-learn" babble --model "$M" --duration 2 --rate 100 --seed 1 --out "$dir/data.pb" >/dev/null 2>&1 \
      || fail "no workspace dataset"
    args=(--workspace "$dir/data.pb") ;;
  trainer) args=(--robot-model "$M" --duration 5 --out "$dir/models") ;;
  *) fail "unknown service" ;;
esac
shm_snapshot "$dir/shm-before"
"$bin/softloop-$service" --domain "$domain" --timeout 60 "${args[@]}" >"$dir/log" 2>&1 &
pid=$!
echo "$pid $service" >"$dir/pids"
sleep 1.5
kill -0 $pid 2>/dev/null || { wait $pid; fail "exited by itself with $? before SIGINT"; }
kill -INT $pid
for _ in $(seq 100); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
kill -0 $pid 2>/dev/null && { kill -KILL $pid; fail "still running 10 s after SIGINT"; }
wait $pid; rc=$?
[ $rc -eq 0 ] || fail "exit $rc after SIGINT, expected 0"
left=$(cleanup_problems "$dir/pids" "$dir/shm-before")
[ -z "$left" ] || fail "$left"
echo "sigint.$service: ok (domain $domain)"
