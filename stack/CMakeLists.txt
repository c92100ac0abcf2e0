# stack/: the driving aid. Never links or includes sim/.
add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(io)
add_subdirectory(app)
# mapping/, planning/, control/ join here as their issues land.
