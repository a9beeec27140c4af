softloop_add_test(learn_test
  SOURCES babbling_test.cpp divide_test.cpp files_test.cpp inverse_model_test.cpp levenberg_marquardt_test.cpp
    mlp_test.cpp narx_test.cpp recorder_test.cpp scaling_test.cpp sha256_test.cpp
  DEPS softloop::learn LABELS unit)
# Runs the built softloop-learn: needs it built first.
softloop_add_test(learn_cli_test SOURCES cli_test.cpp DEPS softloop::learn LABELS integration)
add_dependencies(learn_cli_test softloop-learn)
# On the physics library's single-section arm.
softloop_add_test(learn_arm_test SOURCES arm_test.cpp DEPS softloop::learn softloop::sim softloop::rod softloop::control_nodes LABELS integration)
