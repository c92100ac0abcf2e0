find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
copilot_library(copilot_app SOURCES chair_svg.cpp bus_exercise.cpp calibration.cpp copilot.cpp obstacle_scan.cpp
  DEPS copilot_control copilot_planning copilot_mapping copilot_perception copilot_io copilot_core
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_imgcodecs)

copilot_executable(copilot-inspect SOURCES copilot_inspect_main.cpp DEPS copilot_app CLI11::CLI11)
target_compile_definitions(copilot-inspect PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

copilot_executable(copilot-calibrate SOURCES copilot_calibrate_main.cpp DEPS copilot_app CLI11::CLI11)
target_compile_definitions(copilot-calibrate PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

copilot_executable(copilot SOURCES copilot_main.cpp DEPS copilot_app CLI11::CLI11)
target_compile_definitions(copilot PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
