# Thin Fast DDS 2.9 wrappers: cosim::Transport over DDS, QoS, XML profiles, IDL conversions.
softloop_add_library(dds SOURCES cli.cpp convert.cpp dds_transport.cpp domain_probe.cpp ping.cpp qos.cpp robot_filter.cpp DEPS softloop::cosim softloop::idl softloop::security CLI11::CLI11)
