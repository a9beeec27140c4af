# Real Fast DDS in one process: conversions, XML profiles, a lockstep run over DDS against the in-memory bus.
softloop_add_test(cosim_dds_test SOURCES cosim_dds_test.cpp DEPS softloop::dds softloop::orchestrate LABELS multiprocess)
softloop_add_test(dds_robot_filter_test SOURCES robot_filter_test.cpp DEPS softloop::dds softloop::introspect softloop::orchestrate LABELS multiprocess)
# A sample that does not decode is dropped, the transport keeps receiving (the fuzz regression input, over DDS).
softloop_add_test(dds_bad_sample_test SOURCES bad_sample_test.cpp DEPS softloop::dds softloop::introspect softloop::orchestrate LABELS multiprocess)
