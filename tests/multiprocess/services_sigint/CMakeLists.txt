# SIGINT stops each lockstep service cleanly with exit 0 (alone on a private domain, waiting for its peers).
foreach(service physics sensing cmd controller planner trainer)
  add_test(NAME sigint.${service}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sigint_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${service})
  set_tests_properties(sigint.${service} PROPERTIES LABELS multiprocess TIMEOUT 60)
endforeach()
