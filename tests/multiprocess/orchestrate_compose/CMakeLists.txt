# deploy/compose.yaml is valid for docker-compose, and its services run the default scenario's processes with the
# same options as softloop-run (softloop-run --print-commands).
find_program(DOCKER_COMPOSE docker-compose)
if(TARGET softloop-run AND DOCKER_COMPOSE)
  add_test(NAME compose.valid COMMAND ${DOCKER_COMPOSE} -f ${PROJECT_SOURCE_DIR}/deploy/compose.yaml config -q)
  add_test(NAME compose.matches_orchestrator
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.py $<TARGET_FILE:softloop-run> ${PROJECT_SOURCE_DIR}
            ${DOCKER_COMPOSE})
  set_tests_properties(compose.valid compose.matches_orchestrator PROPERTIES LABELS multiprocess TIMEOUT 60)
endif()
# The compose file for real (deploy/compose-test.sh: Docker, the host and bridge profiles against softloop-run).
# A check of minutes that needs root and a Docker daemon: skipped unless SOFTLOOP_COMPOSE_TEST=1.
if(TARGET softloop-run AND TARGET softloop-discovery AND DOCKER_COMPOSE)
  add_test(NAME compose.run COMMAND ${PROJECT_SOURCE_DIR}/deploy/compose-test.sh --if-enabled ${CMAKE_BINARY_DIR})
  set_tests_properties(compose.run PROPERTIES LABELS multiprocess TIMEOUT 1800 SKIP_RETURN_CODE 77)
endif()
