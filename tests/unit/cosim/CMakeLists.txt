foreach(t time delay_line tendon_validation tension_schedule pacer rate_limited_log lockstep lockstep_run loop_latency
    input_cadence
    solver_failure peers real_time_faults)
  softloop_add_test(cosim_${t}_test SOURCES ${t}_test.cpp DEPS softloop::cosim LABELS unit)
endforeach()
