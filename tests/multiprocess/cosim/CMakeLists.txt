# Multi-process tests of issue 4: the real softloop-physics, softloop-sensing and softloop-cmd on a private
# DDS domain per test (from the test's pid). Needs the physics engine for the reference trajectory.
foreach(t softloop-physics softloop-sensing softloop-cmd softloop-sim)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "tests/multiprocess/cosim needs the target ${t}")
  endif()
endforeach()
softloop_add_test(cosim_multiprocess_test SOURCES cosim_multiprocess_test.cpp process.cpp DEPS softloop::sim softloop::orchestrate LABELS multiprocess)
add_dependencies(cosim_multiprocess_test softloop-physics softloop-sensing softloop-cmd)
target_compile_definitions(cosim_multiprocess_test PRIVATE SOFTLOOP_SIM_CLI="$<TARGET_FILE:softloop-sim>")
add_dependencies(cosim_multiprocess_test softloop-sim)

# Faults in real time (issue 14): kill -9 and restart of every process, signals at any pacing, duplicates.
foreach(t softloop-controller softloop-planner softloop-trainer softloop-learn)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "tests/multiprocess/cosim needs the target ${t}")
  endif()
endforeach()
softloop_add_test(rt_faults_test SOURCES rt_faults_test.cpp process.cpp DEPS softloop::orchestrate LABELS multiprocess)
add_dependencies(rt_faults_test softloop-physics softloop-sensing softloop-cmd softloop-controller softloop-planner
                 softloop-trainer softloop-learn)
