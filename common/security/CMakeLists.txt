softloop_add_library(security SOURCES security.cpp DEPS fastrtps)
