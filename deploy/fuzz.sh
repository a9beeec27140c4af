#!/usr/bin/env bash
# Fuzzes every parser and handler of outside data (tests/fuzz, one libFuzzer target each) under ASan + UBSan.
#   1. a clang build of the fuzz targets in build-fuzz/ (its own folder; -fsanitize=fuzzer,address,undefined,
#      every UBSan check fatal);
#   2. each target for --runs executions (default 1e6) from its corpus, tests/fuzz/corpus/<target>/, in a work
#      copy build-fuzz/corpus/<target>/ that keeps growing from run to run;
#   3. the inputs that add coverage are merged back (-merge=1) into tests/fuzz/corpus/<target>/ (commit them).
# Any crash, sanitizer report, leak, uncaught exception, timeout (> 10 s per input) or out-of-memory (> 2 GB)
# fails the script; the input is kept in build-fuzz/crashes/<target>/ and the log in build-fuzz/logs/<target>.log.
# Fixed bugs keep their input in the corpus (a regression input; the test suite's fuzz.* smoke tests run it).
#
# Usage: deploy/fuzz.sh [--runs N] [--max-time S] [--jobs J] [--no-merge] [TARGET...]
#   default: every target, one at a time, 1e6 runs each; --max-time stops a target after S seconds of fuzzing
#   (the table then shows how many runs it reached: "short" when fewer than --runs).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
runs=1000000
max_time=0
jobs=1
merge=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --max-time) max_time=$2; shift 2 ;;
    --no-merge) merge=0; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
corpus_root=$root/tests/fuzz/corpus
if [ ${#targets[@]} -eq 0 ]; then
  for d in "$corpus_root"/*/; do targets+=("$(basename "$d")"); done
fi
for t in "${targets[@]}"; do
  [ -f "$root/tests/fuzz/${t}_fuzz.cpp" ] || { echo "fuzz.sh: no target $t (tests/fuzz/${t}_fuzz.cpp)" >&2; exit 2; }
done

"$root/deploy/install-deps.sh"
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" \
    -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link $sanitize -include $root/tests/fuzz/clang_prelude.hpp" -DCMAKE_EXE_LINKER_FLAGS="$sanitize" \
    -DSOFTLOOP_FUZZ=ON -DSOFTLOOP_BUILD_BENCH=OFF >/dev/null
else
  cmake -S "$root" -B "$build" >/dev/null
fi
cmake --build "$build" --target fuzz_targets -j "${JOBS:-2}"

mkdir -p "$build/logs" "$build/crashes" "$build/corpus"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/deploy/sanitizers/lsan.supp:print_suppressions=0}

# Runs one target; prints "target executions seconds corpus_added" on success.
fuzz_one() {
  local t=$1 bin=$build/bin/fuzz_$1 work=$build/corpus/$1 log=$build/logs/$1.log
  mkdir -p "$work" "$build/crashes/$t"
  cp -n "$corpus_root/$t"/* "$work"/ 2>/dev/null || true
  local start end
  start=$(date +%s.%N)
  if ! "$bin" -runs="$runs" -max_total_time="$max_time" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$build/crashes/$t/" "$work" >"$log" 2>&1; then
    echo "FAILED $t: see $log and $build/crashes/$t/" >&2
    grep -m5 -E "ERROR|runtime error|SUMMARY|deadly|uncaught|Test unit written" "$log" >&2 || true
    return 1
  fi
  end=$(date +%s.%N)
  local execs before after
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  before=$(ls "$corpus_root/$t" | wc -l)
  if [ "$merge" = 1 ]; then
    "$bin" -merge=1 "$corpus_root/$t" "$work" >>"$log" 2>&1
  fi
  after=$(ls "$corpus_root/$t" | wc -l)
  local note=""
  [ "$execs" -lt "$runs" ] && note="short"
  printf '%-18s %10s %9.1f %8s %s\n' "$t" "$execs" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" "+$((after - before))" "$note"
}
export -f fuzz_one
export build corpus_root runs max_time merge

echo "$(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg); $runs runs per target"
printf '%-18s %10s %9s %8s\n' target executions seconds corpus
status=0
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'fuzz_one {}' || status=1
if [ $status -ne 0 ]; then
  echo "fuzz.sh: a target failed (crash, sanitizer report, leak, timeout or out of memory)" >&2
  exit 1
fi
echo "fuzz.sh: no crash, no sanitizer report"
