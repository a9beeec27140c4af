cmake_minimum_required(VERSION 3.25)
project(softloop VERSION 0.1.0 LANGUAGES CXX)

# Release by default, with debug info available (RelWithDebInfo) for profiling.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SOFTLOOP_BUILD_TESTS "Build unit, integration and multi-process tests" ON)
option(SOFTLOOP_BUILD_BENCH "Build the benchmarks under tests/bench" ON)
set(SOFTLOOP_ARCH "auto" CACHE STRING
    "Instruction set of every target: auto (AVX2 and FMA if this machine's CPU has both, else the compiler's \
default), or a -march value: native, x86-64 (binaries that run on every x86-64 CPU), x86-64-v3, ...")
option(SOFTLOOP_FUZZ "Build tests/fuzz as libFuzzer targets (clang; deploy/fuzz.sh) instead of corpus smoke tests" OFF)

# Warnings for the project's own code; generated code gets none (see idl/).
set(SOFTLOOP_WARNINGS -Wall -Wextra -Wpedantic)
# AVX2 and FMA (Intel since 2013, AMD since 2015) train the learned models 2x faster than the compiler's
# default SSE2 (Eigen's products, README "Learning"); results differ between the two in the last digits.
set(softloop_arch_flags "")
if(SOFTLOOP_ARCH STREQUAL "auto")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND EXISTS /proc/cpuinfo)
    file(STRINGS /proc/cpuinfo softloop_cpu_flags REGEX "^flags" LIMIT_COUNT 1)
    if(softloop_cpu_flags MATCHES " avx2( |$)" AND softloop_cpu_flags MATCHES " fma( |$)")
      set(softloop_arch_flags -mavx2 -mfma)
    endif()
  endif()
else()
  set(softloop_arch_flags -march=${SOFTLOOP_ARCH})
endif()
add_compile_options(${softloop_arch_flags})
message(STATUS "softloop: SOFTLOOP_ARCH=${SOFTLOOP_ARCH}: ${softloop_arch_flags}")

# Every dependency from Debian 12 packages (deploy/install-deps.sh).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(Protobuf 3.21 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(Threads REQUIRED)
if(SOFTLOOP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(SOFTLOOP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# softloop_add_library(name SOURCES... DEPS...): one library per concept, aliased softloop::name.
function(softloop_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(softloop_${name} ${ARG_SOURCES})
  add_library(softloop::${name} ALIAS softloop_${name})
  target_include_directories(softloop_${name} PUBLIC ${PROJECT_SOURCE_DIR}/common)
  target_compile_options(softloop_${name} PRIVATE ${SOFTLOOP_WARNINGS})
  target_link_libraries(softloop_${name} PUBLIC ${ARG_DEPS})
endfunction()

# softloop_add_executable(name SOURCES... DEPS...): a binary in build/bin/.
function(softloop_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${SOFTLOOP_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
endfunction()

# softloop_add_test(name SOURCES... DEPS... [LABELS...]): a GoogleTest binary registered with ctest.
function(softloop_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  softloop_add_executable(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    SOFTLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SOFTLOOP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# Adds every direct subfolder of `dir` that has a CMakeLists.txt, in name order.
function(softloop_add_subfolders dir)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${dir} ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*)
  list(SORT children)
  foreach(child ${children})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${child}/CMakeLists.txt)
      add_subdirectory(${dir}/${child})
    endif()
  endforeach()
endfunction()

include(GoogleTest OPTIONAL)

add_subdirectory(idl)
softloop_add_subfolders(common)
softloop_add_subfolders(services)
if(SOFTLOOP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
