# Interoperability: a PoseMeasurement reader built with Eclipse Cyclone DDS (Debian cyclonedds-dev) from
# idl/softloop.idl by Cyclone's idlc, receiving from a running softloop (physics + sensing over Fast DDS).
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND OR NOT TARGET softloop-physics OR NOT TARGET softloop-sensing OR NOT TARGET softloop-topic)
  message(STATUS "cyclone interoperability test: Cyclone DDS (cyclonedds-dev) or a softloop service missing; not built")
  return()
endif()
enable_language(C)
idlc_generate(TARGET softloop_cyclone_idl FILES ${PROJECT_SOURCE_DIR}/idl/softloop.idl DEFAULT_EXTENSIBILITY final)
add_executable(cyclone_pose_reader cyclone_pose_reader.c)
target_link_libraries(cyclone_pose_reader PRIVATE softloop_cyclone_idl CycloneDDS::ddsc)
add_test(NAME cyclone.reads_pose_measurements_from_softloop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cyclone_test.sh $<TARGET_FILE:cyclone_pose_reader>
          $<TARGET_FILE_DIR:softloop-physics> ${PROJECT_SOURCE_DIR})
set_tests_properties(cyclone.reads_pose_measurements_from_softloop PROPERTIES LABELS multiprocess TIMEOUT 60)
