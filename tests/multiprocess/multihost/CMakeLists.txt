# Two hosts made of network namespaces, joined through the compose bridge profile's discovery server.
add_test(NAME multihost.discovery_server
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(multihost.discovery_server PROPERTIES LABELS multiprocess TIMEOUT 120 SKIP_RETURN_CODE 77)
