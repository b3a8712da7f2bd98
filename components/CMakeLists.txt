add_subdirectory(scenario)
add_subdirectory(runtime)
add_subdirectory(cli)
