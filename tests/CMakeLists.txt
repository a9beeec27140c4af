# unit/<module>/        one test file per source file, no DDS
# integration/<name>/   several libraries together, or real DDS in one process
# multiprocess/<name>/  the real binaries started by ctest on a private DDS domain
# bench/                Google Benchmark programs (run by hand; see README)
softloop_add_subfolders(unit)
softloop_add_subfolders(integration)
softloop_add_subfolders(multiprocess)
if(SOFTLOOP_BUILD_BENCH)
  softloop_add_subfolders(bench)
endif()

# No test vanishes silently: every name in tests/registered.txt must be registered (tests/registered_check.py).
add_test(NAME tests.none_vanished
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/registered_check.py ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/registered.txt)
set_tests_properties(tests.none_vanished PROPERTIES LABELS unit TIMEOUT 60)
# The README's headline numbers as regression tests (tests/results/expected.json).
add_subdirectory(results)
# fuzz/                 libFuzzer targets (deploy/fuzz.sh); in this build each runs its corpus once (fuzz.*)
add_subdirectory(fuzz)
