softloop_add_library(sim
  SOURCES block_linear_solver.cpp first_order.cpp initial_state.cpp offline.cpp rosenbrock.cpp simulator.cpp statics.cpp
  DEPS softloop::rod softloop::cosim softloop::app SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::ida_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared spdlog::spdlog)
