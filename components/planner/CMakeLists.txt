# The planner: flatness map and penalties, MINCO trajectory class, ESDF,
# kinodynamic A* front end, the trajectory file format and the independent
# trajectory check. Each part is a small library with its tests beside it; none
# of them uses DDS.
add_subdirectory(trajectory)
add_subdirectory(check)
add_subdirectory(flatness)
add_subdirectory(minco)
add_subdirectory(esdf)
add_subdirectory(frontend)
add_subdirectory(optimizer)
add_subdirectory(ipopt)
add_subdirectory(core)
add_subdirectory(plot)
add_subdirectory(families)
add_subdirectory(participant)
