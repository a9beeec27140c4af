#!/usr/bin/env bash
# deploy/test.sh --sanitize: every unit, integration and multi-process test under AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC, -O1 -g1, every UBSan check fatal) in its own build folder, build-asan/
# (BUILD_DIR overrides). Leaks are reported, except those of third-party libraries listed in
# deploy/sanitizers/lsan.supp. The benchmarks are not built. Extra arguments go to ctest.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build-asan}
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
if [ ! -f "$build/CMakeCache.txt" ]; then
  "$root/deploy/install-deps.sh"
  # -O1 (as ASan's documentation advises) with line tables (-g1) for the reports
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DCMAKE_CXX_FLAGS="$sanitize" \
    -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" -DSOFTLOOP_BUILD_BENCH=OFF >/dev/null
fi
BUILD_DIR=$build "$root/deploy/build.sh"
# Every process the tests start inherits these (softloop-run's children too). new_delete_type_mismatch=0: Debian's
# Fast DDS 2.9 deletes every DataReader's StatisticsReaderImpl (64 B) through ~RTPSReader as a 56-byte object, so
# every process that deletes a DDS reader stopped there; ASan has no suppression for one library's sized deletes.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0:new_delete_type_mismatch=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/deploy/sanitizers/lsan.supp:print_suppressions=0}
cd "$build"
# Left out: tests.none_vanished holds the Release build's list, benchmarks' tests included (this build has none);
# results.physics runs the known-answer tests again for the README's table (they run here as unit tests, Quadrature.*
# and Integration.*), over its 120 s under ASan.
ctest --output-on-failure -j2 -E '^(tests\.none_vanished|results\.physics)$' "$@"
