# autotrans-nmpc: the NMPC as a DDS participant (glue only).
# The reference library lives in components/control_reference; it is added here,
# after the planner and the NMPC it depends on.
if(NOT TARGET autotrans_control_reference)
  add_subdirectory(${PROJECT_SOURCE_DIR}/components/control_reference
                   ${CMAKE_BINARY_DIR}/components/control_reference)
endif()
add_executable(autotrans-nmpc main.cpp)
target_link_libraries(autotrans-nmpc PRIVATE autotrans_nmpc autotrans_control_reference autotrans_control_config
                      autotrans_runtime)
target_compile_options(autotrans-nmpc PRIVATE ${AUTOTRANS_WARNINGS})

# `bench control` as its own executable, until the autotrans tool registers it.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(OpenCV_FOUND)
  add_executable(autotrans-bench-control bench_control_tool.cpp
                 ${PROJECT_SOURCE_DIR}/components/cli/bench_control.cpp ${PROJECT_SOURCE_DIR}/components/cli/options.cpp)
  target_include_directories(autotrans-bench-control SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_include_directories(autotrans-bench-control PRIVATE ${PROJECT_SOURCE_DIR}/components/cli)
  target_link_libraries(autotrans-bench-control PRIVATE autotrans_control_reference autotrans_control_config autotrans_runtime
                        opencv_core opencv_imgproc opencv_imgcodecs)
  target_compile_options(autotrans-bench-control PRIVATE ${AUTOTRANS_WARNINGS})
endif()
