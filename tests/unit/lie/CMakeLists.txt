softloop_add_test(lie_exp_test SOURCES exp_test.cpp DEPS softloop::lie LABELS unit)
softloop_add_test(lie_adjoint_test SOURCES adjoint_test.cpp DEPS softloop::lie LABELS unit)
softloop_add_test(lie_tangent_derivative_test SOURCES tangent_derivative_test.cpp DEPS softloop::lie LABELS unit)
