softloop_add_library(experiment
  SOURCES field_path.cpp design.cpp results.cpp crossing.cpp runner.cpp
  DEPS softloop::proto softloop::orchestrate softloop::rod softloop::learn softloop::app)
