# stack/: the driving aid. Never links or includes sim/.
add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(mapping)
add_subdirectory(planning)
add_subdirectory(control)
add_subdirectory(io)
add_subdirectory(app)
