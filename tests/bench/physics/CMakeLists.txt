# Real-time factors of the PCS simulator (run by hand: build/bin/physics_bench; see README, Physics).
softloop_add_executable(physics_bench SOURCES physics_bench.cpp DEPS softloop::sim benchmark::benchmark)
target_compile_definitions(physics_bench PRIVATE SOFTLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Where the tip error of an integration comes from: each babbling interval's local error and the drag
# velocities' sign changes (run by hand: build/bin/physics_local_error; see README, Physics).
softloop_add_executable(physics_local_error SOURCES local_error.cpp DEPS softloop::sim CLI11::CLI11)
target_compile_definitions(physics_local_error PRIVATE SOFTLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
