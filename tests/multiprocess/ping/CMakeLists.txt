# softloop-ping's round trips (the floor of every real-time phase's latency report).
add_test(NAME ping.round_trips COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ping_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(ping.round_trips PROPERTIES LABELS multiprocess TIMEOUT 90)
