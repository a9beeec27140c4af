# Record a lockstep run (physics + cmd) with softloop-record, replay its TendonCommands into a fresh physics with
# softloop-replay, and require every RobotState to be identical byte for byte; a plant with another model must
# not be (the comparison can fail).
if(TARGET softloop-physics AND TARGET softloop-cmd AND TARGET softloop-record AND TARGET softloop-replay)
  add_test(NAME replay.reproduces_robot_states_bit_for_bit
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh $<TARGET_FILE_DIR:softloop-physics> ${PROJECT_SOURCE_DIR})
  set_tests_properties(replay.reproduces_robot_states_bit_for_bit PROPERTIES LABELS multiprocess TIMEOUT 90)
endif()
