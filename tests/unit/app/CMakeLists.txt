softloop_add_test(app_test SOURCES printable_test.cpp same_file_test.cpp DEPS softloop::app LABELS unit)
