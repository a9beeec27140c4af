# Lockstep overhead against the transport floor, measured in one run (run by hand: build/bin/cosim_bench;
# README, Co-simulation speed).
softloop_add_executable(cosim_bench SOURCES cosim_bench.cpp DEPS softloop::cosim softloop::dds softloop::app CLI11::CLI11)
