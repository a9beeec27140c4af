# Thin Fast DDS 2.9 wrappers: cosim::Transport over DDS, QoS, XML profiles, IDL conversions, the discovery server.
softloop_add_library(dds SOURCES cli.cpp convert.cpp dds_transport.cpp discovery_server.cpp domain_probe.cpp ping.cpp qos.cpp robot_filter.cpp DEPS softloop::cosim softloop::idl softloop::security CLI11::CLI11)
