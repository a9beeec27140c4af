#!/usr/bin/env bash
# The single-section arm study of the README (## Learning): babble 70 s, train forward1, forward2 and the
# inverse model, and evaluate them in free run on unseen babbling, a step and a periodic input.
# Usage: services/learn/arm_study.sh [BUILD_DIR] [OUT_DIR]      (defaults: build, runs/learn-study)
# Machine-readable results in OUT_DIR (each a tool's JSON report): train-KIND.json, eval-DATA-KIND.json
# (DATA = babble-test | step | periodic; KIND = forward1 | forward2, and inverse on babble-test),
# compare-DATA.json (the first-order physics against the full model), babble-step-physics1.json (its run's
# report: the workspace extent); tests/results/expected.json, group
# learning, compares them (deploy/results.sh learning).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
out=${2:-$root/runs/learn-study}
mkdir -p "$out"; out=$(cd "$out" && pwd)
L=$build/bin/softloop-learn
M=$root/deploy/configs/octopus-1section.pbtxt
mkdir -p "$out"
cd "$out"
last() { tail -n 1; }
field() { python3 -c "import json,sys; d=json.loads(sys.argv[1]); print(d[sys.argv[2]])" "$1" "$2"; }

echo "== data (physics: $M)"
$L babble --model "$M" --duration 70 --rate 100 --seed 1 --out babble-train.pb 2>/dev/null | last
$L babble --model "$M" --duration 70 --rate 100 --seed 2 --out babble-test.pb 2>/dev/null | last
$L babble --model "$M" --signal step --duration 6 --settle 5 --base 1 --tendon 0 --step-time 2 --amplitude 1 --out step.pb 2>/dev/null | last
$L babble --model "$M" --signal periodic --duration 6 --settle 5 --base 1 --tendon 0 --period 2 --amplitude 1.5 --out periodic.pb 2>/dev/null | last

# the same inputs on the first-order physics (M q_ddot dropped, paper eq. 3)
$L babble --model "$M" --signal step --duration 6 --settle 5 --base 1 --tendon 0 --step-time 2 --amplitude 1 --dynamics first_order --out step-physics1.pb 2>/dev/null | last | tee babble-step-physics1.json
$L babble --model "$M" --signal periodic --duration 6 --settle 5 --base 1 --tendon 0 --period 2 --amplitude 1.5 --dynamics first_order --out periodic-physics1.pb 2>/dev/null | last

echo "== training (7000 samples, LM, 70:15:15 dividerand, <= 100 epochs)"
for kind in forward1 forward2 inverse; do
  $L train --data babble-train.pb --kind $kind --seed 1 --quiet --history-csv $kind-history.csv --out $kind.pb 2>/dev/null | last | tee train-$kind.json
done

echo "== evaluation"
printf "| input | model | one-step RSS [mm] | free-run RSS [mm] | free-run RMSE [mm] | free-run max [mm] | extent [mm] |\n"
printf "|---|---|---|---|---|---|---|\n"
for data in babble-test step periodic; do
  for kind in forward1 forward2; do
    j=$($L eval --model $kind.pb --data $data.pb 2>/dev/null | last | tee eval-$data-$kind.json)
    $L export --data $data.pb --model $kind.pb --out $data-$kind.csv > /dev/null 2>&1
    python3 - "$j" "$data" "$kind" <<'PY'
import json, sys
d = json.loads(sys.argv[1]); mm = lambda k: "%.3f" % (1e3 * d[k])
print("| %s | %s | %s | %s | %s | %s | %s |" % (sys.argv[2], sys.argv[3], mm("one_step_rss_m"), mm("free_run_rss_m"),
      mm("free_run_rmse_m"), mm("free_run_max_m"), mm("workspace_extent_m")))
PY
  done
done
for data in step periodic; do
  j=$($L compare --data $data-physics1.pb --reference $data.pb 2>/dev/null | last | tee compare-$data.json)
  python3 - "$j" "$data" <<'PY'
import json, sys
d = json.loads(sys.argv[1]); mm = lambda k: "%.3f" % (1e3 * d[k])
print("| %s | first-order physics (eq. 3) | | %s | %s | %s | |" % (sys.argv[2], mm("rss_m"), mm("rmse_m"), mm("max_m")))
PY
done
echo "== inverse model on unseen babbling"
$L eval --model inverse.pb --data babble-test.pb 2>/dev/null | last | tee eval-babble-test-inverse.json
echo "== step input: free-run error in the 0.5 s after the step and in the last second [mm]"
for kind in forward1 forward2; do
  python3 - step-$kind.csv $kind <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def err(r): return 1e3 * math.dist([float(r[a]) for a in ("x_m", "y_m", "z_m")], [float(r["free_run_" + a]) for a in ("x_m", "y_m", "z_m")])
tr = [err(r) for r in rows if 2.0 <= float(r["t_s"]) < 2.5]
ss = [err(r) for r in rows if float(r["t_s"]) >= 5.0]
print("%s: after the step mean %.3f max %.3f; steady state mean %.3f" % (sys.argv[2], sum(tr) / len(tr), max(tr), sum(ss) / len(ss)))
PY
done
