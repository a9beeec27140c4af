# Several robots on one DDS domain: each one's results equal its run alone (zero cross-talk).
add_test(NAME robots.zero_cross_talk
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robots_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(robots.zero_cross_talk PROPERTIES LABELS multiprocess TIMEOUT 120)
