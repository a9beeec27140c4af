# Two hosts made of network namespaces joined by a veth pair (README, "More than one host").
add_test(NAME multihost.two_namespaces
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(multihost.two_namespaces PROPERTIES LABELS multiprocess TIMEOUT 120 SKIP_RETURN_CODE 77)
