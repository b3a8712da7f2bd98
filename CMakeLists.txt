cmake_minimum_required(VERSION 3.22)
project(autotrans VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: every number this project reports is measured optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(AUTOTRANS_BUILD_TESTS "Build unit and conformance tests" ON)
# AddressSanitizer (with its leak checker) and UndefinedBehaviorSanitizer (without
# recovery) on everything built here: scripts/test-asan builds a second tree with both
# and runs the unit and conformance suites there (tests/CMakeLists.txt).
option(AUTOTRANS_ASAN "Build with AddressSanitizer" OFF)
option(AUTOTRANS_UBSAN "Build with UndefinedBehaviorSanitizer" OFF)
if(AUTOTRANS_ASAN)
  add_compile_options(-fsanitize=address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()
if(AUTOTRANS_UBSAN)
  add_compile_options(-fsanitize=undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=undefined)
endif()
# libFuzzer targets of every parser a user or a peer can feed (tests/fuzz, scripts/test-fuzz):
# clang only; the libraries they link are instrumented for coverage, ASan and UBSan here,
# the targets add libFuzzer itself. Build the umbrella target `fuzz_targets` only.
option(AUTOTRANS_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(AUTOTRANS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AUTOTRANS_FUZZ needs clang (CC=clang-14 CXX=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# ThreadSanitizer on everything built here (scripts/test-tsan: build-tsan, the unit tests
# of the threaded parts and three lockstep conformance tests, `tsan_test_binaries`;
# tests/tsan/README.md). TSan and ASan cannot share a process.
option(AUTOTRANS_TSAN "Build with ThreadSanitizer" OFF)
if(AUTOTRANS_TSAN)
  if(AUTOTRANS_ASAN OR AUTOTRANS_FUZZ)
    message(FATAL_ERROR "AUTOTRANS_TSAN cannot be combined with AUTOTRANS_ASAN or AUTOTRANS_FUZZ (ThreadSanitizer "
                        "and AddressSanitizer cannot share a process): configure a separate build tree for each")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Our own code is warning-clean under these; generated code is included as SYSTEM.
set(AUTOTRANS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# Where participants find config/ when no path is given.
set(AUTOTRANS_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

if(AUTOTRANS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# autotrans_unit_test(<name> SOURCES a_test.cpp ... LIBS lib ...): one GoogleTest
# executable whose tests ctest discovers under the label "unit". A no-op when
# tests are off, so components call it unconditionally.
function(autotrans_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT AUTOTRANS_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${AUTOTRANS_WARNINGS})
  target_compile_definitions(${name} PRIVATE AUTOTRANS_SOURCE_DIR="${AUTOTRANS_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  set_property(GLOBAL APPEND PROPERTY AUTOTRANS_UNIT_TEST_TARGETS ${name})
endfunction()

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(sim)
add_subdirectory(bridge)
if(AUTOTRANS_BUILD_TESTS)
  add_subdirectory(tests)
  if(AUTOTRANS_TSAN)
    add_subdirectory(tests/tsan)
  endif()
endif()
if(AUTOTRANS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
