# libFuzzer targets: one file per parser or handler of outside data (LLVMFuzzerTestOneInput), each with its seed
# corpus in corpus/<target>/ (kept minimal with -merge=1 by deploy/fuzz.sh).
#   SOFTLOOP_FUZZ=ON (deploy/fuzz.sh: clang, -fsanitize=fuzzer-no-link,address,undefined): fuzz_<target>, the
#     libFuzzer binaries;
#   otherwise (the normal build): fuzz_<target>_smoke, the same target under smoke_driver.cpp, which feeds it every
#     corpus file once; one ctest "fuzz.<target>" each.
set(SOFTLOOP_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
if(SOFTLOOP_FUZZ)
  add_custom_target(fuzz_targets)
endif()

function(softloop_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  if(SOFTLOOP_FUZZ)
    set(binary fuzz_${name})
    softloop_add_executable(${binary} SOURCES ${name}_fuzz.cpp DEPS ${ARG_DEPS})
    target_link_options(${binary} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets ${binary})
  else()
    set(binary fuzz_${name}_smoke)
    softloop_add_executable(${binary} SOURCES ${name}_fuzz.cpp smoke_driver.cpp DEPS ${ARG_DEPS})
    add_test(NAME fuzz.${name} COMMAND ${binary} ${SOFTLOOP_FUZZ_CORPUS}/${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_compile_definitions(${binary} PRIVATE SOFTLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

softloop_add_fuzz_target(rod_model DEPS softloop::rod)
softloop_add_fuzz_target(scenario DEPS softloop::orchestrate)
softloop_add_fuzz_target(experiment DEPS softloop::experiment)
softloop_add_fuzz_target(dataset DEPS softloop::learn)
softloop_add_fuzz_target(model_file DEPS softloop::learn softloop::control_nodes)
softloop_add_fuzz_target(tension_csv DEPS softloop::cosim softloop::sim softloop::rod)
softloop_add_fuzz_target(initial_state DEPS softloop::sim softloop::rod)
softloop_add_fuzz_target(dds_sample DEPS softloop::dds softloop::cosim softloop::learn softloop::sensing)
softloop_add_fuzz_target(sample_decoder DEPS softloop::introspect softloop::dds)
softloop_add_fuzz_target(type_description DEPS softloop::introspect)
softloop_add_fuzz_target(recording DEPS softloop::record softloop::replay)
