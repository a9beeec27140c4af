#!/usr/bin/env bash
# Usage: tests/results/physics.sh BUILD_DIR OUT_DIR
# The physics validation numbers of the README: the known-answer tests run with GoogleTest's JSON report
# (OUT_DIR/NAME.json; each number a property the test recorded), then compared with tests/results/expected.json
# (group physics). About 15 s on the 2-core machine.
set -u
build=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
status=0
for t in sim_statics_test sim_frequency_test sim_first_second_test sim_energy_test sim_integration_test; do
  filter='*'
  [ $t = sim_integration_test ] && filter='Quadrature.*:ArmsModelsMethods/Integration.*:ArmsFirstOrderOnly/Integration.*'
  "$build/bin/$t" --gtest_filter="$filter" --gtest_output="json:$out/$t.json" >"$out/$t.log" 2>&1 || {
    echo "physics: $t failed (log $out/$t.log)"; tail -n 20 "$out/$t.log"; status=1; }
done
/usr/bin/python3 "$here/results.py" compare physics "$out" || status=1
exit $status
