#!/usr/bin/env bash
# Usage: tests/results/local_error.sh BUILD_DIR OUT_DIR
# Where the four-section arm's tip error comes from (README, Physics): physics_local_error on RODASPR2 25x and
# 100x looser (OUT_DIR/local_error_V.out, the last line JSON), compared with tests/results/expected.json (group
# local-error). About 5 s on the 2-core machine.
set -u
build=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
status=0
for v in 25 100; do
  "$build/bin/physics_local_error" --looser $v >"$out/local_error_$v.out" 2>&1 || {
    echo "local-error: physics_local_error --looser $v failed"; tail -n 20 "$out/local_error_$v.out"; status=1; }
done
/usr/bin/python3 "$here/results.py" compare local-error "$out" || status=1
exit $status
