# Multi-process tests of issue 4: the real softloop-physics, softloop-sensing and softloop-cmd on a private
# DDS domain per test (from the test's pid). Needs the physics engine for the reference trajectory.
if(NOT TARGET softloop-physics)
  return()
endif()
softloop_add_test(cosim_multiprocess_test SOURCES cosim_multiprocess_test.cpp process.cpp DEPS softloop::sim LABELS multiprocess)
add_dependencies(cosim_multiprocess_test softloop-physics softloop-sensing softloop-cmd)
if(TARGET softloop-sim)
  target_compile_definitions(cosim_multiprocess_test PRIVATE SOFTLOOP_SIM_CLI="$<TARGET_FILE:softloop-sim>")
  add_dependencies(cosim_multiprocess_test softloop-sim)
endif()

# Faults in real time (issue 14): kill -9 and restart of every process, signals at any pacing, duplicates.
if(TARGET softloop-controller AND TARGET softloop-planner AND TARGET softloop-trainer AND TARGET softloop-learn)
  softloop_add_test(rt_faults_test SOURCES rt_faults_test.cpp process.cpp LABELS multiprocess)
  add_dependencies(rt_faults_test softloop-physics softloop-sensing softloop-cmd softloop-controller softloop-planner
                   softloop-trainer softloop-learn)
endif()
