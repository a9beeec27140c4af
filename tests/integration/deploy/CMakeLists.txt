# The runtime image installs every shared library the executables load (deploy/Dockerfile.runtime): checked on the
# host's packages in seconds, without Docker (the image itself is built only by deploy/compose-test.sh).
find_program(DPKG dpkg)
find_program(APT_CACHE apt-cache)
if(TARGET softloop-run AND DPKG AND APT_CACHE)
  add_test(NAME deploy.runtime_libraries
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/runtime_libraries.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
            ${PROJECT_SOURCE_DIR}/deploy/Dockerfile.runtime)
  set_tests_properties(deploy.runtime_libraries PROPERTIES LABELS integration TIMEOUT 120)
endif()
