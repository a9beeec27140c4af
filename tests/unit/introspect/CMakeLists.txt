softloop_add_test(introspect_test
  SOURCES stats_test.cpp reader_qos_test.cpp type_description_test.cpp cdr_check_test.cpp
  DEPS softloop::introspect softloop::idl
  LABELS unit)
