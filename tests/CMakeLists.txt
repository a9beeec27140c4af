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
# fuzz/                 libFuzzer targets (deploy/fuzz.sh); in this build each runs its corpus once (fuzz.*)
add_subdirectory(fuzz)
