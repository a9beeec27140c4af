# DDS Security for real: deploy/security/make-security.sh's authority, governance and permissions; an
# unauthenticated participant, one without the permission to command, and the controller's identity against a
# secured physics; a secured lockstep run against an open one.
softloop_add_executable(security_intruder SOURCES intruder.cpp DEPS softloop::dds softloop::app CLI11::CLI11)
add_test(NAME security.dds_security
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(security.dds_security PROPERTIES LABELS multiprocess TIMEOUT 120)
