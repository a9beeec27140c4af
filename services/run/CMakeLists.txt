softloop_add_executable(softloop-run
  SOURCES main.cpp
  DEPS softloop::orchestrate softloop::dds softloop::app softloop::security CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(softloop-run PRIVATE SOFTLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
