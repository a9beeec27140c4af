softloop_add_executable(softloop-discovery SOURCES main.cpp DEPS softloop::dds softloop::app CLI11::CLI11)
