# softloop-experiment over softloop-run over fake services (no DDS): cached training, resume after SIGKILL, a failed
# point, report merging two partial folders (and their crossing), plan's job lists under GNU parallel, refusals, Ctrl-C.
if(TARGET softloop-experiment AND TARGET softloop-run)
  foreach(case cache resume failure merge parallel refusal interrupt crossing)
    add_test(NAME experiment.${case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiment_test.sh $<TARGET_FILE:softloop-experiment> ${case})
    set_tests_properties(experiment.${case} PROPERTIES LABELS multiprocess TIMEOUT 120)
  endforeach()
endif()
