find_package(GTest REQUIRED)
include(GoogleTest)

# Debian's python3 (not a pyenv or venv one on PATH): it sees python3-can and python3-canmatrix.
find_program(COPILOT_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

# copilot_test(<source relative to tests/> DEPS ...): one line per test, named after the file.
function(copilot_test source)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             COPILOT_BINARY_DIR="${PROJECT_BINARY_DIR}" COPILOT_PYTHON="${COPILOT_DEBIAN_PYTHON}")
  copilot_defaults(${name})
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_MODE PRE_TEST)
endfunction()

copilot_test(stack/core/pose_test.cpp DEPS copilot_core)
copilot_test(stack/core/polygon_test.cpp DEPS copilot_core)
copilot_test(stack/core/rng_test.cpp DEPS copilot_core)
copilot_test(stack/core/yaml_params_test.cpp DEPS copilot_core)
copilot_test(stack/core/chair_model_test.cpp DEPS copilot_core)
copilot_test(stack/perception/door_detection_test.cpp DEPS copilot_perception copilot_sim)
copilot_test(stack/perception/feature_detector_test.cpp DEPS copilot_perception copilot_sim)
copilot_test(stack/perception/door_tracker_test.cpp DEPS copilot_perception)
copilot_test(stack/perception/depth_lut_test.cpp DEPS copilot_perception copilot_sim)
copilot_test(stack/io/chair_protocol_test.cpp DEPS copilot_io)
copilot_test(stack/io/loopback_bus_test.cpp DEPS copilot_io)
copilot_test(stack/io/socketcan_bus_test.cpp DEPS copilot_io)
copilot_test(stack/io/candump_log_test.cpp DEPS copilot_io)
copilot_test(stack/io/chair_dbc_test.cpp DEPS copilot_io)
copilot_test(stack/app/bus_exercise_test.cpp DEPS copilot_app)
copilot_test(worlds/scenario_test.cpp DEPS copilot_worlds)
copilot_test(worlds/world_geometry_test.cpp DEPS copilot_worlds)
copilot_test(worlds/generator_test.cpp DEPS copilot_worlds)
copilot_test(sim/motor_controller_test.cpp DEPS copilot_sim)
copilot_test(sim/demand_script_test.cpp DEPS copilot_sim)
copilot_test(sim/drive_episode_test.cpp DEPS copilot_sim)
copilot_test(sim/depth_sensor_test.cpp DEPS copilot_sim)

# The executables' edges: bad input gives a named error and a non-zero exit.
add_subdirectory(cli)
