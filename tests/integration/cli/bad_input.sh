#!/usr/bin/env bash
# Usage: bad_input.sh BIN_DIR SOURCE_DIR CASE
# Issue 14 (a hostile new user), on the real executables, seconds each:
#   commands_csv   softloop-controller killed with SIGKILL leaves no commands.csv under its final name
#                  (only commands.csv.partial), and refuses a --commands-csv that names its --robot-model
#   strain_flag    softloop-physics started outside the model's strain domain logs it and counts the states
#                  in its report (states_outside_domain); the config with tension_max 50 is refused on load
#   method         softloop-physics --method: the first-order model under the W-method and RODASPR2 runs and says
#                  so; ida or rodas with the second-order model is refused naming both
set -u
bin=$1 src=$2 case=$3
dir=$(mktemp -d "/tmp/softloop-bad-input-$case-XXXXXX")
domain=$(( $$ % 233 ))
pids=()
fail() { echo "bad_input.$case: FAIL: $*" >&2; for f in "$dir"/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -20 "$f"; }; done; exit 1; }
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; rm -rf "$dir"; }
trap cleanup EXIT
model=$src/deploy/configs/octopus-1section.pbtxt
shm_before=$(ls /dev/shm | sort)

case $case in
  commands_csv)
    "$bin/softloop-controller" --robot-model "$model" --domain $domain --timeout 30 \
      --commands-csv "$dir/commands.csv" >"$dir/controller.log" 2>&1 &
    pid=$!; pids+=($pid)
    for _ in $(seq 100); do [ -e "$dir/commands.csv.partial" ] && break; sleep 0.05; done
    [ -e "$dir/commands.csv.partial" ] || fail "the controller did not open commands.csv.partial"
    sleep 0.3
    kill -9 $pid; wait $pid 2>/dev/null
    [ -e "$dir/commands.csv" ] && fail "commands.csv is left under its final name after SIGKILL"
    kill -0 $pid 2>/dev/null && fail "the controller is still running"
    cp "$model" "$dir/arm.pbtxt"
    "$bin/softloop-controller" --robot-model "$dir/arm.pbtxt" --domain $domain --commands-csv "$dir/arm.pbtxt" \
      >"$dir/same.log" 2>&1 && fail "a --commands-csv naming --robot-model was accepted"
    grep -q -- "--commands-csv = $dir/arm.pbtxt: is the same file as --robot-model" "$dir/same.log" \
      || fail "the refusal does not name both flags: $(cat "$dir/same.log")"
    cmp -s "$model" "$dir/arm.pbtxt" || fail "the robot model was overwritten"
    ;;
  strain_flag)
    # bent toward T0 so far that its side is at stretch 1 - 70 * 0.009 = 0.37 (the domain needs >= 0.5)
    printf 'q0,q1,q2,q3,q4,q5\n0,0,70,0,0,0\n' >"$dir/bent.csv"
    "$bin/softloop-physics" --model "$model" --initial "$dir/bent.csv" --domain $domain --duration 0.3 \
      --report "$dir/physics.json" >"$dir/physics.log" 2>&1 || fail "softloop-physics exited $?"
    grep -q "left the model's strain domain: the path of tendon T0 in piece 0 (section 0) is at stretch 0.37" \
      "$dir/physics.log" || fail "no warning naming the path and the stretch"
    grep -q "back in the model's strain domain" "$dir/physics.log" || fail "no line when it came back"
    n=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['counters']['states_outside_domain'])" \
        "$dir/physics.json") || fail "no states_outside_domain in the report: $(cat "$dir/physics.json")"
    [ "$n" -ge 1 ] || fail "states_outside_domain = $n"
    sed 's/tension_max: 3/tension_max: 50/' "$model" >"$dir/fifty.pbtxt"
    "$bin/softloop-physics" --model "$dir/fifty.pbtxt" --domain $domain --duration 0.1 >"$dir/fifty.log" 2>&1 \
      && fail "tension_max 50 was accepted"
    grep -q "fifty.pbtxt: tendons\[1\].tension_max = 50: outside the model's domain" "$dir/fifty.log" \
      || fail "the refusal does not name file, field and value: $(cat "$dir/fifty.log")"
    ;;
  method)
    for method in rosenbrock_w rodas; do
      "$bin/softloop-physics" --model "$model" --dynamics first --method $method --domain $domain --duration 0.5 \
        --out "$dir/states-$method.csv" >"$dir/physics-$method.log" 2>&1 || fail "softloop-physics exited $?"
      grep -q "first order, $method" "$dir/physics-$method.log" || fail "the log does not name the model and $method"
      rows=$(($(wc -l <"$dir/states-$method.csv") - 1))
      [ "$rows" -eq 50 ] || fail "$rows states for 0.5 s at 100 Hz under $method"
    done
    for method in ida rodas; do
      "$bin/softloop-physics" --model "$model" --dynamics second --method $method --domain $domain --duration 0.1 \
        >"$dir/$method.log" 2>&1 && fail "$method with the second-order model was accepted"
      grep -q "method $method integrates the first-order model (eq. 3) only; dynamics = second_order" "$dir/$method.log" \
        || fail "the refusal does not name the method and the dynamics: $(cat "$dir/$method.log")"
    done
    ;;
  *) fail "unknown case" ;;
esac
sleep 0.1
[ "$(ls /dev/shm | sort)" = "$shm_before" ] || fail "left behind in /dev/shm: $(comm -13 <(echo "$shm_before") <(ls /dev/shm | sort))"
echo "bad_input.$case: ok"
