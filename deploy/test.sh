#!/usr/bin/env bash
# The one test command: installs what is missing, builds, runs every test. Non-zero exit on any failure.
#   deploy/test.sh [ctest args]              the Release build in build/
#   deploy/test.sh --sanitize [ctest args]   the same tests under ASan + UBSan (GCC) in build-asan/ (not in CI)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  exec "$root/deploy/sanitize.sh" "$@"
fi
build=${BUILD_DIR:-$root/build}
"$root/deploy/build.sh"
cd "$build"
ctest --output-on-failure -j2 "$@"
