#!/usr/bin/env bash
# Usage: multihost_test.sh SOURCE_DIR BIN_DIR
# A run across two hosts, for real: two network namespaces made here ("hosts" A and B, joined by a veth pair,
# with addresses 10.213.P.1 and 10.213.P.2 that exist only inside them, and a multicast route for DDS discovery),
# the UDP-only profiles of deploy/dds/softloop-profiles.xml: physics and sensing on A, softloop-cmd on B. The
# recorded poses and the physics' states must equal, byte for byte, those of the same run on this host alone.
# Then the same across the two hosts with the compose bridge profile's setup instead of multicast: no multicast
# route, softloop-discovery on A, every participant its client through ROS_DISCOVERY_SERVER=10.213.P.1:11811.
# Needs root for `ip netns` (exit 77, reported by ctest as skipped with this script's message, when not root).
set -u
src=$1 bin=$2
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then
  echo "multihost: SKIPPED: needs root and iproute2 to make network namespaces" >&2
  exit 77
fi
tag=$(($$ % 250 + 1))
a=slA$tag b=slB$tag net=10.213.$tag
dir=$(mktemp -d /tmp/softloop-multihost-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  ip netns del "$a" 2>/dev/null
  ip netns del "$b" 2>/dev/null
  rm -rf "$dir"
}
trap cleanup EXIT
fail() { echo "multihost: FAIL: $*" >&2; for f in "$dir"/*.log; do echo "== $f" >&2; tail -n 8 "$f" >&2; done; exit 1; }
. "$(cd "$(dirname "$0")" && pwd)/../cleanup.sh"
shm_snapshot "$dir/shm-before"

ip netns add "$a" && ip netns add "$b" || fail "cannot make the namespaces"
ip link add "veth$a" type veth peer name "veth$b" || fail "cannot make the veth pair"
ip link set "veth$a" netns "$a" && ip link set "veth$b" netns "$b" || fail "cannot move the veth ends"
ip -n "$a" addr add "$net.1/24" dev "veth$a" && ip -n "$b" addr add "$net.2/24" dev "veth$b" || fail "addresses"
for n in "$a" "$b"; do
  ip -n "$n" link set lo up
  ip -n "$n" link set "veth$n" up
  ip -n "$n" route add 224.0.0.0/4 dev "veth$n" || fail "multicast route in $n"  # SIMPLE discovery's multicast
done
ip -o addr show | grep -q "$net\." && fail "the test addresses exist outside the namespaces"

model=$src/deploy/configs/octopus-1section.pbtxt
printf 't,T0,T1,T2\n0,0,0,0\n0.2,2,0,0\n0.7,0,1,1\n' >"$dir/inputs.csv"
run() {  # $1 = name, $2 = simple (multicast discovery) or server (clients of the discovery server on A)
  local name=$1 env=(env FASTRTPS_DEFAULT_PROFILES_FILE="$src/deploy/dds/softloop-profiles.xml")
  [ "$2" = server ] && env+=(ROS_DISCOVERY_SERVER="$net.1:11811")
  local on_a=(ip netns exec "$a" "${env[@]}") on_b=(ip netns exec "$b" "${env[@]}")
  "${on_a[@]}" "$bin/softloop-physics" --model "$model" --domain 0 --participants sensing,cmd --duration 1.5 --timeout 30 \
    --out "$dir/$name.states.csv" >"$dir/$name.physics.log" 2>&1 &
  local p1=$!
  "${on_a[@]}" "$bin/softloop-sensing" --domain 0 --timeout 30 --noise-sigma 0.0005 --seed 9 >"$dir/$name.sensing.log" 2>&1 &
  local p2=$!
  "${on_b[@]}" "$bin/softloop-cmd" --domain 0 --timeout 30 --inputs "$dir/inputs.csv" --record "$dir/$name.poses.csv" \
    >"$dir/$name.cmd.log" 2>&1 &
  local p3=$!
  pids+=($p1 $p2 $p3)
  wait $p1 || fail "$name: physics exited $?"
  wait $p2 || fail "$name: sensing exited $?"
  wait $p3 || fail "$name: cmd exited $?"
}

run simple simple
for n in "$a" "$b"; do
  ip -n "$n" route del 224.0.0.0/4 dev "veth$n" || fail "cannot remove the multicast route in $n"
done
ip netns exec "$a" "$bin/softloop-discovery" --address "$net.1" --port 11811 >"$dir/discovery.log" 2>&1 &
server=$!
pids+=($server)
run server server
kill -INT "$server"
wait "$server" || fail "softloop-discovery exited $?"
clients=$(grep -c "joined" "$dir/discovery.log")
[ "$clients" -ge 3 ] || fail "the discovery server saw $clients clients join, not 3"
# the reference on this host, on a private domain (domain 0 here could meet a user's running system)
run_local() {
  local d
  d=$("$bin/softloop-run" --reserve-domain-for $$) || fail "no free domain"
  "$bin/softloop-physics" --model "$model" --domain $d --participants sensing,cmd --duration 1.5 --timeout 30 \
    --out "$dir/local.states.csv" >"$dir/local.physics.log" 2>&1 &
  local p1=$!
  "$bin/softloop-sensing" --domain $d --timeout 30 --noise-sigma 0.0005 --seed 9 >"$dir/local.sensing.log" 2>&1 &
  local p2=$!
  "$bin/softloop-cmd" --domain $d --timeout 30 --inputs "$dir/inputs.csv" --record "$dir/local.poses.csv" >"$dir/local.cmd.log" 2>&1 &
  local p3=$!
  pids+=($p1 $p2 $p3)
  wait $p1 && wait $p2 && wait $p3 || fail "the run on this host failed"
}
run_local
for f in states poses; do
  [ -s "$dir/local.$f.csv" ] || fail "no $f on this host"
  cmp -s "$dir/simple.$f.csv" "$dir/local.$f.csv" || fail "$f across two hosts differ from this host alone"
  cmp -s "$dir/server.$f.csv" "$dir/local.$f.csv" || fail "$f through the discovery server differ from this host alone"
done
ip netns del "$a" && ip netns del "$b" || fail "cannot remove the namespaces"
ip netns list | grep -q "sl[AB]$tag\b" && fail "namespaces left behind"
printf '%s multihost-test\n' "${pids[@]}" >"$dir/pids"
left=$(cleanup_problems "$dir/pids" "$dir/shm-before")
[ -z "$left" ] || fail "$left"
echo "multihost: physics + sensing on $net.1, cmd on $net.2, multicast discovery and then softloop-discovery" \
  "($clients clients): $(wc -l <"$dir/local.poses.csv") poses and the states identical to one host"
