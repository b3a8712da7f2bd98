# The contract's Trajectory sample <-> the planner's trajectory file, for every
# participant and tool that sends or receives trajectories.
add_library(autotrans_trajectory_message STATIC src/trajectory_message.cpp)
target_include_directories(autotrans_trajectory_message PUBLIC include)
target_link_libraries(autotrans_trajectory_message PUBLIC autotrans_trajectory autotrans_msgs)
target_compile_options(autotrans_trajectory_message PRIVATE ${AUTOTRANS_WARNINGS})

autotrans_unit_test(trajectory_message_unit_tests SOURCES tests/trajectory_message_test.cpp
                    LIBS autotrans_trajectory_message)
