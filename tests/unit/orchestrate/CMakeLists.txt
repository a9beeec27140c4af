softloop_add_test(orchestrate_test
  SOURCES scenario_test.cpp commands_test.cpp supervisor_test.cpp shm_test.cpp domain_test.cpp tracking_test.cpp summary_test.cpp progress_line_test.cpp
  DEPS softloop::orchestrate
  LABELS unit)
