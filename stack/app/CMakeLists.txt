copilot_library(copilot_app SOURCES chair_svg.cpp bus_exercise.cpp DEPS copilot_io copilot_core)

copilot_executable(copilot-inspect SOURCES copilot_inspect_main.cpp DEPS copilot_app CLI11::CLI11)
target_compile_definitions(copilot-inspect PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
