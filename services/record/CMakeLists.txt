softloop_add_executable(softloop-record SOURCES main.cpp DEPS softloop::record softloop::idl softloop::app)
