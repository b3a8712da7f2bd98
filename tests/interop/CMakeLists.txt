# Wire conformance between Fast DDS 2.9 (fastddsgen types, target autotrans_msgs) and
# Cyclone DDS 0.10 (idlc types generated here from the same IDL): every contract
# message type is exchanged in both directions and compared field for field.
#
# Expects from the including project: target autotrans_msgs, AUTOTRANS_IDL_DIR,
# AUTOTRANS_WARNINGS, Python3_EXECUTABLE, enable_testing().
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
if(TARGET CycloneDDS::idlc)
  set(AUTOTRANS_IDLC $<TARGET_FILE:CycloneDDS::idlc>)
else()
  find_program(AUTOTRANS_IDLC idlc REQUIRED)
endif()

# --- Cyclone C types, generated in the build tree only -----------------------------
set(cyclone_gen_dir ${CMAKE_BINARY_DIR}/generated/cyclone)
file(MAKE_DIRECTORY ${cyclone_gen_dir})
file(GLOB interop_idl_files CONFIGURE_DEPENDS ${AUTOTRANS_IDL_DIR}/*.idl)
list(SORT interop_idl_files)

set(cyclone_sources)
foreach(idl ${interop_idl_files})
  get_filename_component(name ${idl} NAME_WE)
  add_custom_command(
    OUTPUT ${cyclone_gen_dir}/${name}.c ${cyclone_gen_dir}/${name}.h
    COMMAND ${AUTOTRANS_IDLC} -I ${AUTOTRANS_IDL_DIR} -o ${cyclone_gen_dir} ${idl}
    # Any IDL may be included by this one.
    DEPENDS ${interop_idl_files}
    COMMENT "idlc ${name}.idl"
    VERBATIM)
  list(APPEND cyclone_sources ${cyclone_gen_dir}/${name}.c)
endforeach()

set(cyclone_reflect ${cyclone_gen_dir}/autotrans_cyclone_reflect.hpp)
add_custom_command(
  OUTPUT ${cyclone_reflect}
  COMMAND ${Python3_EXECUTABLE} ${AUTOTRANS_IDL_DIR}/reflect_gen.py --lang cyclone --out ${cyclone_reflect}
          ${interop_idl_files}
  DEPENDS ${interop_idl_files} ${AUTOTRANS_IDL_DIR}/reflect_gen.py
  COMMENT "reflection of the contract types (Cyclone C)"
  VERBATIM)

add_library(autotrans_cyclone_msgs STATIC ${cyclone_sources} ${cyclone_reflect})
target_include_directories(autotrans_cyclone_msgs SYSTEM PUBLIC ${cyclone_gen_dir})
target_link_libraries(autotrans_cyclone_msgs PUBLIC CycloneDDS::ddsc)
set_target_properties(autotrans_cyclone_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- The two sides ------------------------------------------------------------------
# Cyclone DDS only: no Fast DDS header or library may reach this one.
add_executable(interop_cyclone_peer cyclone_peer.cpp)
target_link_libraries(interop_cyclone_peer PRIVATE autotrans_cyclone_msgs)
target_compile_options(interop_cyclone_peer PRIVATE ${AUTOTRANS_WARNINGS})

# Fast DDS only; also the driver that starts the peer.
add_executable(interop_fastdds_side fastdds_side.cpp)
target_link_libraries(interop_fastdds_side PRIVATE autotrans_msgs Threads::Threads)
target_compile_options(interop_fastdds_side PRIVATE ${AUTOTRANS_WARNINGS})

# --- Offline check of the fill/dump pattern itself (no network) ---------------------
# Both families in one binary: the same seed must give the same dump in both, and a
# changed field a different dump. The generated headers of the two families share
# names (common.h, ...) but each includes its siblings by quoted relative path, and
# the two reflection headers have distinct names, so both directories can be on the
# include path.
if(TARGET GTest::gtest_main)
  add_executable(interop_pattern_test pattern_test.cpp)
  target_link_libraries(interop_pattern_test PRIVATE autotrans_msgs autotrans_cyclone_msgs GTest::gtest_main)
  target_compile_options(interop_pattern_test PRIVATE ${AUTOTRANS_WARNINGS})
  add_test(NAME interop_pattern COMMAND interop_pattern_test)
  set_tests_properties(interop_pattern PROPERTIES LABELS "unit" TIMEOUT 60)
  set_property(GLOBAL APPEND PROPERTY AUTOTRANS_UNIT_TEST_TARGETS interop_pattern_test)
endif()

# --- The conformance test -----------------------------------------------------------
# Runs in a private network namespace (tests/isolated.sh: loopback only, multicast
# on); exits 77 (skipped) when namespaces cannot be created (not root).
get_filename_component(interop_isolated ${CMAKE_CURRENT_SOURCE_DIR}/../isolated.sh ABSOLUTE)
add_test(NAME interop_cyclone
  COMMAND ${interop_isolated}
          $<TARGET_FILE:interop_fastdds_side> --peer $<TARGET_FILE:interop_cyclone_peer>
          --domain 0 --timeout 20)
set_tests_properties(interop_cyclone PROPERTIES
  SKIP_RETURN_CODE 77
  LABELS "conformance"
  TIMEOUT 120
  # Cyclone: loopback is the only interface in the namespace; use it, with multicast.
  ENVIRONMENT "CYCLONEDDS_URI=file://${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_loopback.xml")
if(AUTOTRANS_ASAN)  # the AddressSanitizer run of the conformance suite (tests/CMakeLists.txt)
  set_tests_properties(interop_cyclone PROPERTIES FIXTURES_REQUIRED asan_reports TIMEOUT 300 ENVIRONMENT
    "CYCLONEDDS_URI=file://${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_loopback.xml;${AUTOTRANS_ASAN_ENVIRONMENT}")
endif()
