softloop_add_executable(softloop-replay SOURCES main.cpp DEPS softloop::replay softloop::cosim softloop::dds softloop::app)
