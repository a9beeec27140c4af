#!/usr/bin/env bash
# Usage: deploy/compose-test.sh [--scenario FILE] [--secure] [BUILD_DIR]   (default build/; ctest -R compose.run: --if-enabled)
# docker-compose for real: a scenario's processes as compose services, on the host network and on a bridge network
# through softloop-discovery, each run against a local softloop-run of the same scenario: lockstep, so every state,
# command, tracking row and model file must be identical, byte for byte (a model file but for the training's wall
# time in it). Default scenario deploy/scenarios/compose-check.pbtxt (20 s babbling and training, then one path
# closed loop); deploy/compose.yaml is the compose file of deploy/scenarios/default.pbtxt.
#   1. Docker: uses the running daemon, or starts dockerd and stops it at the end.
#   2. Base image debian:12: made with debootstrap (minbase bookworm) when missing (no registry is needed).
#   3. Image: deploy/Dockerfile.runtime over this build's build/bin (same Debian 12), tagged softloop:compose-test.
#   4. Compose file: deploy/compose-generate.py for the scenario, on a domain reserved for this run.
#   5. Each profile: `up`; each phase's recorder is stopped (SIGTERM) once the rest of its phase has exited; every
#      container must exit with 0; then `down` (containers and network removed).
# --secure: the same secured with DDS Security (deploy/security/make-security.sh into the work folder, the local
# run and the compose file both with --security), host profile only (Fast DDS 2.9's discovery server has none).
# Skips (exit 77, with the reason) where Docker cannot run: not root, no docker/dockerd/docker-compose, or a daemon
# that does not start. --if-enabled (ctest): skips unless SOFTLOOP_COMPOSE_TEST=1 (a long check: minutes).
# Needs deploy/install-deps.sh's docker.io, docker-compose and debootstrap.
set -u
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ "${1:-}" = "--if-enabled" ]; then
  shift
  if [ "${SOFTLOOP_COMPOSE_TEST:-0}" != 1 ]; then
    echo "compose-test: SKIPPED: a long check (minutes); run it with SOFTLOOP_COMPOSE_TEST=1 or deploy/compose-test.sh" >&2
    exit 77
  fi
fi
scenario=$root/deploy/scenarios/compose-check.pbtxt
if [ "${1:-}" = "--scenario" ]; then
  scenario=$(realpath "$2") || exit 1
  shift 2
fi
secure=0
if [ "${1:-}" = "--secure" ]; then
  secure=1
  shift
fi
build=$(cd "${1:-$root/build}" && pwd) || exit 1
bin=$build/bin
skip() { echo "compose-test: SKIPPED: $*" >&2; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "needs root to run dockerd and containers"
for t in docker dockerd docker-compose protoc; do
  command -v "$t" >/dev/null || skip "no $t (deploy/install-deps.sh installs docker.io, docker-compose and protobuf-compiler)"
done
for b in softloop-run softloop-discovery softloop-physics softloop-sensing softloop-trainer softloop-planner \
         softloop-controller softloop-record; do
  [ -x "$bin/$b" ] || { echo "compose-test: FAIL: no $bin/$b (build first)" >&2; exit 1; }
done

t0=$(date +%s)
work=$(mktemp -d /tmp/softloop-compose-XXXXXX)
project=softloop-test-$$
image=softloop:compose-test
daemon_pid=""
compose_for() { echo docker-compose -p "$project-$1" -f "$work/compose.yaml" --project-directory "$root/deploy" --profile "$1"; }
cleanup() {
  for profile in host bridge; do
    [ -f "$work/compose.yaml" ] && SOFTLOOP_IMAGE=$image SOFTLOOP_RESULTS=$work/$profile \
      $(compose_for "$profile") down --remove-orphans -t 10 >>"$work/down.log" 2>&1
  done
  if [ -n "$daemon_pid" ]; then
    kill -TERM "$daemon_pid" 2>/dev/null
    for _ in $(seq 200); do kill -0 "$daemon_pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$daemon_pid" 2>/dev/null && { echo "compose-test: dockerd ($daemon_pid) ignored SIGTERM; killed" >&2; kill -9 "$daemon_pid"; }
  fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "compose-test: FAIL: $*" >&2
  for f in "$work"/*.log; do [ -f "$f" ] && { echo "== $f" >&2; tail -n 15 "$f" >&2; }; done
  exit 1
}
step() { echo "compose-test: [$(($(date +%s) - t0)) s] $*"; }
. "$root/tests/multiprocess/cleanup.sh"
shm_snapshot "$work/shm-before"

# 1. the daemon
if ! docker info >/dev/null 2>&1; then
  dockerd >"$work/dockerd.log" 2>&1 &
  daemon_pid=$!
  for _ in $(seq 300); do docker info >/dev/null 2>&1 && break; kill -0 "$daemon_pid" 2>/dev/null || break; sleep 0.1; done
  if ! docker info >/dev/null 2>&1; then
    tail -n 5 "$work/dockerd.log" >&2
    skip "dockerd does not start here (log above)"
  fi
  step "started dockerd (pid $daemon_pid)"
fi

# 2. the base image
if ! docker image inspect debian:12 >/dev/null 2>&1; then
  command -v debootstrap >/dev/null || skip "no debian:12 image and no debootstrap to make one (deploy/install-deps.sh)"
  step "making the base image debian:12 with debootstrap"
  debootstrap --variant=minbase bookworm "$work/rootfs" >"$work/debootstrap.log" 2>&1 || fail "debootstrap failed"
  tar -C "$work/rootfs" -c . | docker import - debian:12 >/dev/null || fail "docker import of the base image failed"
  rm -rf "$work/rootfs"
fi

# 3. the image: this build's executables and the deploy files the services read
mkdir -p "$work/context/build/bin" "$work/context/deploy"
cp -a "$bin"/softloop-* "$work/context/build/bin/"
cp -a "$root/deploy/configs" "$root/deploy/dds" "$root/deploy/scenarios" "$work/context/deploy/"
old=$(docker image inspect -f '{{.Id}}' "$image" 2>/dev/null)
docker build -q -f "$root/deploy/Dockerfile.runtime" -t "$image" "$work/context" >"$work/build.log" 2>&1 \
  || fail "docker build of deploy/Dockerfile.runtime failed"
new=$(docker image inspect -f '{{.Id}}' "$image")
[ -n "$old" ] && [ "$old" != "$new" ] && docker rmi "$old" >/dev/null 2>&1  # the image this build replaced
rm -rf "$work/context"
step "image $image built"

# 4. the compose file and the reference, on a domain no one else uses
domain=$("$bin/softloop-run" --reserve-domain-for $$) || fail "no free DDS domain"
secured=()
if [ "$secure" = 1 ]; then
  "$root/deploy/security/make-security.sh" "$work/security" >"$work/security.log" 2>&1 || fail "make-security.sh failed"
  secured=(--security "$work/security")
fi
/usr/bin/python3 "$root/deploy/compose-generate.py" "$bin/softloop-run" "$scenario" "$work/compose.yaml" --domain "$domain" \
  "${secured[@]}" || fail "compose-generate.py failed"
"$bin/softloop-run" --scenario "$scenario" --results-dir "$work/local" --domain "$domain" --no-plots "${secured[@]}" \
  >"$work/local.log" 2>&1 || fail "softloop-run of the scenario failed"
step "local softloop-run done (domain $domain)"
phases=$(awk '/^  [a-z_]+-recorder:$/ && !/bridge-/ { sub(/^  /, ""); sub(/-recorder:$/, ""); print }' "$work/compose.yaml")

# 5. each profile for real
# Two result files are the same: byte for byte, or, for a trained model (learn.proto ModelFile), in everything but
# the training's wall time (report.seconds).
same_result() {
  cmp -s "$1" "$2" && return 0
  case $1 in */models/dataset.pb | *.csv) return 1 ;; */models/*.pb) ;; *) return 1 ;; esac
  local a b
  a=$(protoc --decode=softloop.learn.pb.ModelFile --proto_path="$root/idl" learn.proto <"$1") || return 1
  b=$(protoc --decode=softloop.learn.pb.ModelFile --proto_path="$root/idl" learn.proto <"$2") || return 1
  diff <(echo "$a" | grep -v '^  seconds: ') <(echo "$b" | grep -v '^  seconds: ') >"$work/model.diff"
}
run_profile() {
  local profile=$1 prefix="" compose started services ph svc states all_done
  [ "$profile" = bridge ] && prefix=bridge-
  compose=$(compose_for "$profile")
  export SOFTLOOP_IMAGE=$image SOFTLOOP_RESULTS=$work/$profile
  mkdir -p "$SOFTLOOP_RESULTS"
  started=$(date +%s)
  $compose up --no-build --no-color >"$work/$profile.log" 2>&1 &
  local up=$!
  declare -A stopped=()
  while kill -0 "$up" 2>/dev/null; do
    [ $(($(date +%s) - started)) -gt 900 ] && { kill "$up"; fail "$profile: not done after 900 s"; }
    # "service state exitcode" of every container of the project
    states=$(docker ps -a --filter "label=com.docker.compose.project=$project-$profile" \
               --format '{{.Label "com.docker.compose.service"}} {{.State}}')
    all_done=1
    for ph in $phases; do
      svc=$(echo "$states" | awk -v p="$prefix$ph-" 'index($1, p) == 1 && $1 !~ /-recorder$/')
      if [ -n "$svc" ] && ! echo "$svc" | grep -qv " exited$" \
         && [ "$(echo "$svc" | wc -l)" -eq "$(grep "^  $prefix$ph-[a-z]*:$" "$work/compose.yaml" | grep -vc -- "-recorder:")" ]; then
        # every process of the phase but its recorder has exited: the phase is over
        [ -z "${stopped[$ph]:-}" ] && { $compose stop -t 10 "$prefix$ph-recorder" >>"$work/$profile.stop.log" 2>&1; stopped[$ph]=1; }
      else
        all_done=0
      fi
    done
    if [ "$all_done" = 1 ] && [ "$profile" = bridge ] && [ -z "${stopped[discovery]:-}" ]; then
      $compose stop -t 10 discovery >>"$work/$profile.stop.log" 2>&1
      stopped[discovery]=1
    fi
    sleep 1
  done
  wait "$up" || fail "$profile: docker-compose up exited $?"
  # every container exited with 0 (the recorders and the discovery server after SIGTERM)
  local bad
  bad=$(docker ps -a --filter "label=com.docker.compose.project=$project-$profile" \
          --format '{{.Label "com.docker.compose.service"}} {{.Status}}' | grep -v "Exited (0)")
  [ -z "$bad" ] || fail "$profile: containers that did not exit with 0: $bad"
  echo "$(($(date +%s) - started))" >"$work/$profile.seconds"
  # the same numbers as softloop-run: every CSV and model file of every phase
  local f n=0
  while IFS= read -r f; do
    same_result "$work/local/$f" "$SOFTLOOP_RESULTS/$f" || fail "$profile: $f differs from softloop-run's"
    n=$((n + 1))
  done < <(cd "$work/local" && find . -path './*/*' \( -name '*.csv' -o -path '*/models/*' \) -type f | sort)
  [ "$n" -gt 0 ] || fail "softloop-run wrote no CSV or model files"
  [ "$profile" = bridge ] && { grep -q "joined" "$work/$profile.log" || fail "bridge: softloop-discovery saw no client"; }
  $compose down --remove-orphans -t 10 >>"$work/down.log" 2>&1 || fail "$profile: docker-compose down failed"
  [ -z "$(docker ps -aq --filter "label=com.docker.compose.project=$project-$profile")" ] || fail "$profile: containers left"
  [ -z "$(docker network ls -q --filter "label=com.docker.compose.project=$project-$profile")" ] || fail "$profile: network left"
  step "$profile: $n files identical to softloop-run's, $(cat "$work/$profile.seconds") s"
}
run_profile host
[ "$secure" = 1 ] || run_profile bridge

left=$(cleanup_problems /dev/null "$work/shm-before")
[ -z "$left" ] || fail "$left"
rms=$(/usr/bin/python3 - "$work/local/summary.json" 2>/dev/null <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
print(", ".join("%s RMS %.7f mm" % (p, s[p]["rms_error_m"] * 1e3) for p in s["phases"] if "rms_error_m" in s[p]))
EOF
)
if [ "$secure" = 1 ]; then
  echo "compose-test: secured host run (DDS Security) identical to a secured softloop-run (${rms:-see summary.json});" \
    "host $(cat "$work/host.seconds") s, total $(($(date +%s) - t0)) s"
else
  echo "compose-test: host and bridge (softloop-discovery) runs identical to softloop-run (${rms:-see summary.json});" \
    "host $(cat "$work/host.seconds") s, bridge $(cat "$work/bridge.seconds") s, total $(($(date +%s) - t0)) s"
fi
