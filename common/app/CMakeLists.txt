softloop_add_library(app
  SOURCES csv.cpp logging.cpp percentiles.cpp report.cpp shutdown.cpp
  DEPS softloop::proto spdlog::spdlog CLI11::CLI11)
