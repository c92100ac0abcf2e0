# The executables at their edges: clear errors and non-zero exits for bad input.
set(INSPECT $<TARGET_FILE:copilot-inspect>)

add_test(NAME cli.inspect_chair_prints_model COMMAND ${INSPECT} chair)
set_tests_properties(cli.inspect_chair_prints_model PROPERTIES
  PASS_REGULAR_EXPRESSION "0\\.990 m long x 0\\.610 m wide.*separation 0\\.540 m.*left_depth_optical.*portrait")

add_test(NAME cli.inspect_chair_missing_urdf COMMAND ${INSPECT} chair --urdf /nonexistent/chair.urdf)
set_tests_properties(cli.inspect_chair_missing_urdf PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.inspect_chair_missing_urdf_message COMMAND ${INSPECT} chair --urdf /nonexistent/chair.urdf)
set_tests_properties(cli.inspect_chair_missing_urdf_message PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/chair.urdf")

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/broken.urdf "<robot name='x'><link name='base_footprint'/>")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/broken.yaml "drive: {encoder_ticks_per_rev: 4096}\n")
add_test(NAME cli.inspect_chair_malformed_urdf COMMAND ${INSPECT} chair --urdf ${CMAKE_CURRENT_BINARY_DIR}/broken.urdf)
set_tests_properties(cli.inspect_chair_malformed_urdf PROPERTIES
  PASS_REGULAR_EXPRESSION "copilot-inspect: .*broken\\.urdf: not a valid URDF")

add_test(NAME cli.inspect_bad_flag COMMAND ${INSPECT} bus --drop 1.5)
set_tests_properties(cli.inspect_bad_flag PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.inspect_bad_flag_message COMMAND ${INSPECT} bus --drop 1.5)
set_tests_properties(cli.inspect_bad_flag_message PROPERTIES PASS_REGULAR_EXPRESSION "--drop")

add_test(NAME cli.inspect_bus_with_faults COMMAND ${INSPECT} bus --seconds 1 --drop 0.05 --corrupt 0.01 --latency-ms 20
  --log ${CMAKE_CURRENT_BINARY_DIR}/faulty.log)
set_tests_properties(cli.inspect_bus_with_faults PROPERTIES PASS_REGULAR_EXPRESSION "bad checksum.*stack")

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/garbage.log "(1.000000) can0 110#00\nnot a log line\n")
add_test(NAME cli.inspect_decode_bad_log COMMAND ${INSPECT} decode ${CMAKE_CURRENT_BINARY_DIR}/garbage.log)
set_tests_properties(cli.inspect_decode_bad_log PROPERTIES PASS_REGULAR_EXPRESSION "garbage\\.log:2: not a candump -L line")
add_test(NAME cli.inspect_decode_bad_log_fails COMMAND ${INSPECT} decode ${CMAKE_CURRENT_BINARY_DIR}/garbage.log)
set_tests_properties(cli.inspect_decode_bad_log_fails PROPERTIES WILL_FAIL TRUE)
