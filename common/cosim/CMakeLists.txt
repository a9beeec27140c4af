# The co-simulation time model and lockstep protocol, behind a transport interface (no DDS here).
softloop_add_library(cosim
  SOURCES clock_master.cpp identity.cpp in_memory_bus.cpp inbox.cpp lockstep.cpp loop_latency.cpp messages.cpp pacer.cpp participant.cpp peers.cpp
          tendon_validation.cpp tension_schedule.cpp time.cpp
  DEPS softloop::app spdlog::spdlog Threads::Threads)
