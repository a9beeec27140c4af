softloop_add_library(rod
  SOURCES config.cpp data.cpp dynamics.cpp energy.cpp force_jacobian.cpp kinematics.cpp model.cpp quadrature.cpp recursive_forces.cpp strain_domain.cpp tendon.cpp
  DEPS softloop::lie softloop::proto Eigen3::Eigen)
