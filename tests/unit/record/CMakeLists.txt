softloop_add_test(record_test SOURCES gaps_test.cpp store_test.cpp DEPS softloop::record softloop::idl softloop::app LABELS unit)
