softloop_add_test(robot_id_filter_test SOURCES robot_id_filter_test.cpp DEPS softloop::dds LABELS unit)
