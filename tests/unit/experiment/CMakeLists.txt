softloop_add_test(experiment_test
  SOURCES design_test.cpp results_test.cpp crossing_test.cpp
  DEPS softloop::experiment
  LABELS unit)
