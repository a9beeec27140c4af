softloop_add_library(orchestrate
  SOURCES scenario.cpp commands.cpp supervisor.cpp shm.cpp domain.cpp tracking.cpp summary.cpp run.cpp
  DEPS softloop::proto softloop::cosim softloop::planner softloop::rod softloop::control softloop::learn softloop::app spdlog::spdlog)
target_compile_definitions(softloop_orchestrate PRIVATE SOFTLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
