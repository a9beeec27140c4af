# The DDS traffic of R robots without their physics (run by hand: build/bin/traffic_bench --domain D; see README,
# Many robots on one domain). The smoke test: 3 robots for 2 s on a reserved domain, every sample delivered.
softloop_add_executable(traffic_bench SOURCES traffic_bench.cpp DEPS softloop::dds softloop::app CLI11::CLI11)
add_test(NAME bench.traffic_smoke
  COMMAND bash -c "d=$(\"$0/softloop-run\" --reserve-domain-for $$) && exec \"$0/traffic_bench\" --domain \"$d\" --robots 3 --duration 2 --warmup 2 --check"
          ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(bench.traffic_smoke PROPERTIES LABELS multiprocess TIMEOUT 60)
