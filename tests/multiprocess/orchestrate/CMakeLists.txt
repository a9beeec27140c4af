# softloop-run supervising fake services (shell scripts that take the real command lines): success, a crashing
# process, Ctrl-C, a bad scenario, and already-trained models (--models). No DDS: this tests the orchestrator alone.
if(TARGET softloop-run)
  foreach(case success models crash segv stubborn interrupt parent_killed bad_scenario)
    add_test(NAME orchestrate.${case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/orchestrate_test.sh $<TARGET_FILE:softloop-run> ${case})
    set_tests_properties(orchestrate.${case} PROPERTIES LABELS multiprocess TIMEOUT 60)
  endforeach()
endif()
