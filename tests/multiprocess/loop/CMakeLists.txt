# The whole loop as separate processes (physics, sensing, trainer, planner, controller) on a private DDS domain,
# through softloop-run on a shortened pipeline (deploy/scenarios/short.pbtxt): 20 s babbling, 30 epochs, one path,
# closed and open loop, then both again on the plant with a tip payload (physics.model_file).
if(TARGET softloop-run AND TARGET softloop-physics AND TARGET softloop-sensing AND TARGET softloop-trainer
   AND TARGET softloop-planner AND TARGET softloop-controller)
  add_test(NAME loop.short_pipeline
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loop_test.sh $<TARGET_FILE:softloop-run> ${PROJECT_SOURCE_DIR}/deploy/scenarios/short.pbtxt)
  # 31 s in the Release build; 104-180 s and more under ASan (deploy/test.sh --sanitize) beside other tests
  set_tests_properties(loop.short_pipeline PROPERTIES LABELS multiprocess TIMEOUT 420)
endif()
