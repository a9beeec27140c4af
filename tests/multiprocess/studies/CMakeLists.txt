# The --quick variant of every study in deploy/experiments/ on the real processes, with one shared training cache.
if(TARGET softloop-experiment AND TARGET softloop-run AND TARGET softloop-physics AND TARGET softloop-sensing
   AND TARGET softloop-trainer AND TARGET softloop-planner AND TARGET softloop-controller)
  add_test(NAME studies.quick
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/studies_test.sh $<TARGET_FILE:softloop-experiment> ${PROJECT_SOURCE_DIR})
  set_tests_properties(studies.quick PROPERTIES LABELS multiprocess TIMEOUT 400)
endif()
