# Planner + controller + a sensor + the clock master on the in-memory bus (no DDS), over an analytic plant.
if(TARGET softloop::control_nodes AND TARGET softloop::planner_node)
  softloop_add_test(closed_loop_bus_test
    SOURCES closed_loop_bus_test.cpp
    DEPS softloop::control_nodes softloop::planner_node softloop::cosim
    LABELS integration)
endif()
softloop_add_test(trainer_bus_test
  SOURCES trainer_bus_test.cpp
  DEPS softloop::control_nodes softloop::cosim
  LABELS integration)
