softloop_add_executable(softloop-topic SOURCES main.cpp DEPS softloop::introspect softloop::record softloop::idl softloop::app)
