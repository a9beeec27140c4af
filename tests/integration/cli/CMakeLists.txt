# Every softloop executable: `--help` prints usage and exits 0; an unknown flag exits non-zero naming the flag.
# CLI11 reports a missing required option before an unexpected one, so an executable with required options
# lists a minimal valid set in cli_smoke_args_<exe>; the unknown flag is then the only error left.
set(softloop_executables
  softloop-sim softloop-learn softloop-physics softloop-sensing softloop-cmd
  softloop-trainer softloop-controller softloop-planner softloop-run)
# The runs stop at the command line, so a file-valued option needs only an existing file, never read.
set(rod_model ${PROJECT_SOURCE_DIR}/deploy/configs/octopus-1section.pbtxt)
set(any_file ${CMAKE_CURRENT_LIST_FILE})
set(cli_smoke_args_softloop-sim --model ${rod_model} --out cli_smoke_unused.csv)
set(cli_smoke_args_softloop-controller --robot-model ${rod_model})
set(cli_smoke_args_softloop-physics --model ${rod_model})
set(cli_smoke_args_softloop-trainer --robot-model ${rod_model} --out cli_smoke_unused)
set(cli_smoke_args_softloop-cmd --inputs ${any_file})
set(cli_smoke_args_softloop-planner --workspace ${any_file})
foreach(exe ${softloop_executables})
  if(TARGET ${exe})
    add_test(NAME cli_smoke.${exe}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_smoke.sh $<TARGET_FILE:${exe}> ${cli_smoke_args_${exe}})
    set_tests_properties(cli_smoke.${exe} PROPERTIES LABELS integration TIMEOUT 30)
  endif()
endforeach()
# Issue 14's findings on the real executables (tests/integration/cli/bad_input.sh).
if(TARGET softloop-controller AND TARGET softloop-physics)
  foreach(case commands_csv strain_flag method)
    add_test(NAME bad_input.${case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${case})
    set_tests_properties(bad_input.${case} PROPERTIES LABELS integration TIMEOUT 60)
  endforeach()
endif()
# --rt-priority: every thread of a real-time service under SCHED_FIFO (skipped where it is not permitted).
if(TARGET softloop-physics)
  add_test(NAME cli.rt_priority
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rt_priority.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.rt_priority PROPERTIES LABELS integration TIMEOUT 30 SKIP_RETURN_CODE 77)
endif()
