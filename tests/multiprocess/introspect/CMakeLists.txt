# softloop-topic and softloop-record against probe_publisher, a writer of a type the tools are not compiled
# with (probe.idl, generated here only), at known rates, contents and QoS; each case a separate ctest.
if(NOT TARGET softloop-topic OR NOT TARGET softloop-record OR NOT TARGET softloop-replay)
  return()
endif()
set(probe_out ${CMAKE_CURRENT_BINARY_DIR}/probe)
set(probe_sources ${probe_out}/probe.cxx ${probe_out}/probePubSubTypes.cxx ${probe_out}/probeTypeObject.cxx)
add_custom_command(
  OUTPUT ${probe_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${probe_out}
  COMMAND ${FASTDDSGEN} -replace -typeobject -d ${probe_out} ${CMAKE_CURRENT_SOURCE_DIR}/probe.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/probe.idl
  COMMENT "fastddsgen: probe.idl (test type)"
  VERBATIM)
add_library(probe_idl STATIC ${probe_sources})
target_include_directories(probe_idl SYSTEM PUBLIC ${probe_out})
target_link_libraries(probe_idl PUBLIC fastcdr fastrtps)
target_compile_options(probe_idl PRIVATE -w)
softloop_add_executable(probe_publisher SOURCES probe_publisher.cpp DEPS probe_idl CLI11::CLI11)

foreach(case list_info echo_foreign_type echo_best_effort hz_1khz record_export_roundtrip gap_detection
             sigint_during_recording sigkill_loses_at_most_a_transaction replay_real_time)
  add_test(NAME introspect.${case}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/introspect_test.py ${case}
            $<TARGET_FILE_DIR:softloop-topic> $<TARGET_FILE:probe_publisher>)
  set_tests_properties(introspect.${case} PROPERTIES LABELS multiprocess TIMEOUT 60)
endforeach()
