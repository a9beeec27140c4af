# The scheduling floor of the machine: how late a sleeping thread wakes, below any softloop code (run by hand:
# build/bin/wakeup_bench; README, Real time). The smoke test: 0.2 s at 1 kHz, every wake-up measured.
softloop_add_executable(wakeup_bench SOURCES wakeup_bench.cpp DEPS softloop::app CLI11::CLI11)
add_test(NAME bench.wakeup_smoke COMMAND wakeup_bench --duration 0.2 --check)
set_tests_properties(bench.wakeup_smoke PROPERTIES TIMEOUT 30)
