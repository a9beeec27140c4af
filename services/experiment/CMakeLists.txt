softloop_add_executable(softloop-experiment
  SOURCES main.cpp
  DEPS softloop::experiment softloop::app CLI11::CLI11)
target_compile_definitions(softloop-experiment PRIVATE SOFTLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
