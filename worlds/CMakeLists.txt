# worlds/: scenarios, their geometry and the procedural generator. Depends on stack/core only.
copilot_library(copilot_worlds SOURCES scenario.cpp world_geometry.cpp generator.cpp DEPS copilot_core)
