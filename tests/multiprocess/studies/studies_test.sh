#!/usr/bin/env bash
# Usage: studies_test.sh SOFTLOOP_EXPERIMENT SOURCE_DIR
# The --quick variant of every study in deploy/experiments/ on the real processes (DDS, private domains), one
# after the other with one shared training cache: the first tracking study trains once, the other two train
# nothing; the model studies train one arm each and evaluate its models offline. Checks that
# every point finished, that the results, plots and report exist, and the physically expected direction of the
# rate x latency x noise sweep: more loop latency, larger closed-loop error, and its crossing of the open loop in
# report.md and experiment.json; the model studies' time series and tip plots. (Every point's softloop-run checks
# that nothing of its phases is left running or in /dev/shm, and fails the point otherwise.)
set -u
exp=$1 src=$2
dir=$(mktemp -d "/tmp/softloop-studies-XXXXXX")
. "$(cd "$(dirname "$0")" && pwd)/../cleanup.sh"
shm_snapshot "$dir/shm-before"
fail() { echo "studies.quick: FAIL: $*" >&2; tail -30 "$dir"/out* 2>/dev/null; exit 1; }
cleanup() { rm -rf "$dir"; }
trap cleanup EXIT
py=/usr/bin/python3
trainings=0
for study in "$src"/deploy/experiments/*.pbtxt; do
  name=$(basename "$study" .pbtxt)
  "$exp" run "$study" --quick --jobs 2 --results-dir "$dir/$name" --cache-dir "$dir/cache" >"$dir/out-$name" 2>&1 \
    || fail "$name --quick: exit $?"
  "$py" - "$dir/$name" <<'EOP' || fail "$name: results"
import json, os, sys
d = sys.argv[1]
r = json.load(open(os.path.join(d, "experiment.json")))
assert r["ok"] and r["points_done"] == r["points_total"] > 0, (r["points_done"], r["points_total"])
assert os.path.getsize(os.path.join(d, "results.csv")) > 0
assert r["plots"] and all(os.path.exists(os.path.join(d, p)) for p in r["plots"]), r.get("plot_error")
assert "--quick" in open(os.path.join(d, "report.md")).read()
EOP
  n=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['trainings_run'])" "$dir/$name/experiment.json")
  trainings=$((trainings + n))
  echo "$name: $n trainings run"
  # the single-section arm with the quick training settings was trained by an earlier study (in name order)
  case $name in latency-noise|laws|learning|rate-latency-noise|tracking) [ "$n" = 0 ] || fail "$name trained $n times; the cache has its training" ;; esac
done
# nothing trained twice: 2 four-section arms, the single-section arm, and its density x2
[ "$trainings" = "$(ls "$dir/cache" | wc -l)" ] && [ "$trainings" = 4 ] \
  || fail "$trainings trainings run, $(ls "$dir/cache" | wc -l) in the cache; 4 expected"
# the model studies: forward1 and forward2 evaluated on held-out babbling of every arm
for name in learning density-viscosity arms; do
  "$py" - "$dir/$name/results.csv" <<'EOP' || fail "$name: evaluation rows"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for kind in ("forward1", "forward2"):
    ev = [r for r in rows if r["phase"] == "eval_babble_" + kind]
    assert ev and all(r["ok"] == "1" and float(r["free_run_rss_m"]) > 0 for r in ev), (kind, ev)
EOP
done
# the offline evaluation's time series: per training and input the ground truth, each model's predictions and the
# first-order physics as CSVs of the input's length, and the tip position over time drawn and in report.md
for name in learning density-viscosity arms; do
  "$py" - "$dir/$name" <<'EOP' || fail "$name: time series"
import csv, json, os, sys
d = sys.argv[1]
r = json.load(open(os.path.join(d, "experiment.json")))
ev, trainings = r["evaluation"], r["trainings"]
md = open(os.path.join(d, "report.md")).read()
assert "## Tip position over time" in md, md
for t in trainings:
    e = os.path.join(d, t["eval_dir"])
    for inp in ev["inputs"]:
        n = inp["name"]
        samples = json.load(open(os.path.join(e, n + "-forward1.json")))["n_samples"]
        files = {n + ".csv": ["x_m", "y_m", "z_m"]}
        files.update({f"{n}-{m}.csv": ["x_m", "free_run_x_m", "free_run_y_m", "free_run_z_m"] for m in ev["models"]})
        if inp.get("first_order_physics"):
            files[n + "-physics1.csv"] = ["x_m", "y_m", "z_m"]
        for f, columns in files.items():
            rows = list(csv.reader(open(os.path.join(e, f))))
            assert rows[0][0] == "t_s" and all(c in rows[0] for c in columns), (f, rows[0])
            assert len(rows) - 1 == samples, (f, len(rows) - 1, samples)
        png = f"plots/tip-{n}.png" if len(trainings) == 1 else f"plots/tip-{n}-{t['key']}.png"
        assert png in r["plots"] and os.path.getsize(os.path.join(d, png)) > 0 and f"({png})" in md, (png, r["plots"])
print(os.path.basename(d), "time series and tip plots of", len(trainings), "trainings ok")
EOP
done
# more latency, larger closed-loop error, at every noise level
"$py" - "$dir/rate-latency-noise/results.csv" <<'EOP' || fail "latency direction"
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["phase"] == "closed_loop" and r["ok"] == "1"]
rms = {(r["latency_each_s"], r["noise_sigma_m"]): float(r["rms_error_m"]) for r in rows}
for noise in ("0", "0.001"):
    lo, hi = rms[("0", noise)], rms[("0.03", noise)]
    print(f"noise {noise}: closed-loop RMS {lo * 1e3:.3f} mm without latency, {hi * 1e3:.3f} mm with 60 ms")
    assert hi > 1.2 * lo, (noise, lo, hi)
EOP
# the latency where the closed loop stops beating the open loop: one row per rate x noise x law, in report.md too
"$py" - "$dir/rate-latency-noise" <<'EOP' || fail "crossing"
import json, os, sys
d = sys.argv[1]
r = json.load(open(os.path.join(d, "experiment.json")))
(x,) = r["crossing_results"]
assert "error" not in x, x["error"]
rows = x["rows"]
assert sorted(row["axes"]["noise_sigma_m"] for row in rows) == ["0", "0.001"], rows
for row in rows:
    assert row["status"] in ("crossed", "below_grid", "above_grid"), row
    assert [g["label"] for g in row["grid"]] == ["0", "0.03"] and all(g["phase_n"] == g["versus_n"] == 1 for g in row["grid"]), row
    assert abs(row["scaled_value"] - 2 * row["value"]) < 1e-12, row
    print(f"noise {row['axes']['noise_sigma_m']}: crossing {row['status']} at latency_each_s {row['value']}")
md = open(os.path.join(d, "report.md")).read()
assert "## Crossings" in md and md.count("| 100 | ") >= 2, md
assert os.path.exists(os.path.join(d, "crossings.csv"))
EOP
left=$(pgrep -f -- "$dir" || true)
[ -z "$left" ] || fail "processes left running: $left"
find "$dir" -name pids -exec cat {} + >"$dir/all-pids" 2>/dev/null  # every process of every softloop-run
[ -s "$dir/all-pids" ] || fail "no softloop-run listed the processes it started"
left=$(cleanup_problems "$dir/all-pids" "$dir/shm-before")
[ -z "$left" ] || fail "$left"
echo "studies.quick: ok"
