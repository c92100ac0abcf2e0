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

# copilot-sim
set(SIM $<TARGET_FILE:copilot-sim>)
set(OUT ${CMAKE_CURRENT_BINARY_DIR})
set(EXAMPLES ${PROJECT_SOURCE_DIR}/worlds/examples)

add_test(NAME cli.sim_generate_a COMMAND ${SIM} generate --profile paper --count 25 --seed 4 --out ${OUT}/gen_a)
add_test(NAME cli.sim_generate_b COMMAND ${SIM} generate --profile paper --count 25 --seed 4 --out ${OUT}/gen_b)
add_test(NAME cli.sim_generate_same_bytes
  COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/gen_a/paper_00024.yaml ${OUT}/gen_b/paper_00024.yaml)
set_tests_properties(cli.sim_generate_same_bytes PROPERTIES DEPENDS "cli.sim_generate_a;cli.sim_generate_b")
add_test(NAME cli.sim_generate_bad_profile COMMAND ${SIM} generate --profile easy --count 1 --out ${OUT}/gen_x)
set_tests_properties(cli.sim_generate_bad_profile PROPERTIES PASS_REGULAR_EXPRESSION "--profile 'easy': unknown")

add_test(NAME cli.sim_draw COMMAND ${SIM} draw ${EXAMPLES}/doorway_82cm.yaml --out ${OUT}/doorway.png)
set_tests_properties(cli.sim_draw PROPERTIES PASS_REGULAR_EXPRESSION "clear width 0\\.820 m")
add_test(NAME cli.sim_draw_png_exists COMMAND ${CMAKE_COMMAND} -E cat ${OUT}/doorway.png)
set_tests_properties(cli.sim_draw_png_exists PROPERTIES DEPENDS cli.sim_draw PASS_REGULAR_EXPRESSION "PNG")

add_test(NAME cli.sim_drive_through_82cm COMMAND ${SIM} drive ${EXAMPLES}/doorway_82cm.yaml
  --script ${EXAMPLES}/straight_through.csv --out ${OUT}/drive)
set_tests_properties(cli.sim_drive_through_82cm PROPERTIES PASS_REGULAR_EXPRESSION "0 contact\\(s\\)")

file(WRITE ${OUT}/bad_scenario.yaml "seed: 1\nchair: {x_m: -2, y_m: 0, yaw_deg: 0}\ndoorway:\n  width_m: wide\n")
add_test(NAME cli.sim_draw_bad_scenario COMMAND ${SIM} draw ${OUT}/bad_scenario.yaml --out ${OUT}/bad.png)
set_tests_properties(cli.sim_draw_bad_scenario PROPERTIES
  PASS_REGULAR_EXPRESSION "bad_scenario\\.yaml:4: doorway\\.width_m: expected a number, got 'wide'")
add_test(NAME cli.sim_draw_bad_scenario_fails COMMAND ${SIM} draw ${OUT}/bad_scenario.yaml --out ${OUT}/bad.png)
set_tests_properties(cli.sim_draw_bad_scenario_fails PROPERTIES WILL_FAIL TRUE)

file(WRITE ${OUT}/bad_script.csv "t_s,left,right\n0,0.2,0.2\n1,fast,0.2\n")
add_test(NAME cli.sim_drive_bad_script COMMAND ${SIM} drive ${EXAMPLES}/doorway_82cm.yaml --script ${OUT}/bad_script.csv)
set_tests_properties(cli.sim_drive_bad_script PROPERTIES PASS_REGULAR_EXPRESSION "bad_script\\.csv:3: left 'fast' is not a number")

add_test(NAME cli.sim_render COMMAND ${SIM} render ${EXAMPLES}/hinged_door.yaml --sensor right --time 1.5 --out ${OUT}/render)
set_tests_properties(cli.sim_render PROPERTIES ENVIRONMENT COPILOT_RENDERER=software
  PASS_REGULAR_EXPRESSION "renderer: software rasteriser .*640x480, [0-9.]+ % returns")
add_test(NAME cli.sim_render_egl COMMAND ${SIM} render ${EXAMPLES}/hinged_door.yaml --sensor right --time 1.5 --out ${OUT}/render_egl)
set_tests_properties(cli.sim_render_egl PROPERTIES ENVIRONMENT COPILOT_RENDERER=egl
  PASS_REGULAR_EXPRESSION "renderer: EGL .*640x480, [0-9.]+ % returns")
add_test(NAME cli.sim_render_bad_renderer COMMAND ${SIM} render ${EXAMPLES}/hinged_door.yaml --out ${OUT}/render)
set_tests_properties(cli.sim_render_bad_renderer PROPERTIES ENVIRONMENT COPILOT_RENDERER=vulkan
  PASS_REGULAR_EXPRESSION "COPILOT_RENDERER='vulkan': expected auto, software or egl")
add_test(NAME cli.sim_render_bad_sensor COMMAND ${SIM} render ${EXAMPLES}/hinged_door.yaml --sensor rear --out ${OUT}/render)
set_tests_properties(cli.sim_render_bad_sensor PROPERTIES
  PASS_REGULAR_EXPRESSION "--sensor 'rear': no such sensor on the chair \\(sensors: left_depth_optical, right_depth_optical\\)")
add_test(NAME cli.sim_render_bad_preset COMMAND ${SIM} render ${EXAMPLES}/hinged_door.yaml --preset kinect2 --out ${OUT}/render)
set_tests_properties(cli.sim_render_bad_preset PROPERTIES PASS_REGULAR_EXPRESSION "sensor preset 'kinect2': unknown")
file(WRITE ${OUT}/bad_sensor.yaml "preset: carmine-1.09\nnoise_k: -1\n")
add_test(NAME cli.sim_render_bad_sensor_config COMMAND ${SIM} render ${EXAMPLES}/hinged_door.yaml --sensor-config ${OUT}/bad_sensor.yaml --out ${OUT}/render)
set_tests_properties(cli.sim_render_bad_sensor_config PROPERTIES PASS_REGULAR_EXPRESSION "bad_sensor\\.yaml:2: noise_k: noise_k and noise_scale must be >= 0")
add_test(NAME cli.sim_wall_capture COMMAND ${SIM} wall-capture --sensor left --depths 0.5,1.5 --tilt-deg 10 --frames 2 --out ${OUT}/walls)
set_tests_properties(cli.sim_wall_capture PROPERTIES PASS_REGULAR_EXPRESSION "wall at 1.50 m, tilt \\+10.0 deg.*wrote 2 captures x 2 frames")
add_test(NAME cli.sim_wall_capture_index COMMAND ${CMAKE_COMMAND} -E cat ${OUT}/walls/captures.yaml)
set_tests_properties(cli.sim_wall_capture_index PROPERTIES DEPENDS cli.sim_wall_capture
  PASS_REGULAR_EXPRESSION "file: wall_1.50m_tilt\\+10.0_01.png, distance_m: 1.5, tilt_deg: 10")

add_test(NAME cli.sim_eval_detection_generate COMMAND ${SIM} generate --profile paper --count 3 --seed 2 --out ${OUT}/eval_paper)
add_test(NAME cli.sim_eval_detection COMMAND ${SIM} eval-detection --scenarios ${OUT}/eval_paper --json ${OUT}/eval.json)
set_tests_properties(cli.sim_eval_detection PROPERTIES DEPENDS cli.sim_eval_detection_generate
  PASS_REGULAR_EXPRESSION "3 scenarios from .* 9 poses, detector histogram.*recall, door in view at 1-3 m: [0-9]+ / [0-9]+.*found with the width within 5 cm too: [0-9]+ / [0-9]+")
add_test(NAME cli.sim_eval_detection_features COMMAND ${SIM} eval-detection --scenarios ${OUT}/eval_paper --detector features)
set_tests_properties(cli.sim_eval_detection_features PROPERTIES DEPENDS cli.sim_eval_detection_generate
  PASS_REGULAR_EXPRESSION "3 scenarios from .* 9 poses, detector features.*recall, door in view at 1-3 m: [0-9]+ / [0-9]+")
# --config: the stack's histogram and validation sections score in place of the defaults. With no
# width an ADA door can have, nothing is found; a mistyped key is named with its file and line.
file(WRITE ${OUT}/eval_none_wide.yaml "validation:\n  min_width_m: 1.7\n  max_width_m: 1.8\n")
add_test(NAME cli.sim_eval_detection_config COMMAND ${SIM} eval-detection --scenarios ${OUT}/eval_paper --calibration none --config ${OUT}/eval_none_wide.yaml)
set_tests_properties(cli.sim_eval_detection_config PROPERTIES DEPENDS cli.sim_eval_detection_generate
  PASS_REGULAR_EXPRESSION "stack parameters .*eval_none_wide\\.yaml.*recall, door in view at 1-3 m: 0 / [1-9]")
file(WRITE ${OUT}/eval_bad_key.yaml "validation:\n  min_widht_m: 0.8\n")
add_test(NAME cli.sim_eval_detection_bad_config COMMAND ${SIM} eval-detection --scenarios ${OUT}/eval_paper --config ${OUT}/eval_bad_key.yaml)
set_tests_properties(cli.sim_eval_detection_bad_config PROPERTIES DEPENDS cli.sim_eval_detection_generate
  PASS_REGULAR_EXPRESSION "eval_bad_key\\.yaml:2.*min_widht_m")
add_test(NAME cli.sim_eval_detection_bad_detector COMMAND ${SIM} eval-detection --scenarios ${OUT}/eval_paper --detector hough)
set_tests_properties(cli.sim_eval_detection_bad_detector PROPERTIES DEPENDS cli.sim_eval_detection_generate
  PASS_REGULAR_EXPRESSION "--detector 'hough': expected 'histogram' or 'features'")

# copilot-calibrate, on simulated wall captures
set(CAL $<TARGET_FILE:copilot-calibrate>)
add_test(NAME cli.calibrate_capture_train COMMAND ${SIM} wall-capture --sensor left --depths 0.5,1.0,1.5,2.0,2.5,3.0 --frames 3 --out ${OUT}/cal_train)
add_test(NAME cli.calibrate_capture_test COMMAND ${SIM} wall-capture --sensor left --depths 1.25,2.25 --tilt-deg 10 --frames 3 --seed 2 --out ${OUT}/cal_test)
add_test(NAME cli.calibrate_intrinsic COMMAND ${CAL} intrinsic --captures ${OUT}/cal_train --out ${OUT}/lut.yml.gz)
set_tests_properties(cli.calibrate_intrinsic PROPERTIES DEPENDS cli.calibrate_capture_train
  PASS_REGULAR_EXPRESSION "fitted 640x480 LUTs for left_depth_optical \\(serial 1206240137\\) from 18 captures")
add_test(NAME cli.calibrate_report COMMAND ${CAL} report --captures ${OUT}/cal_test --lut ${OUT}/lut.yml.gz --out ${OUT}/fig2.png)
set_tests_properties(cli.calibrate_report PROPERTIES DEPENDS "cli.calibrate_intrinsic;cli.calibrate_capture_test"
  PASS_REGULAR_EXPRESSION "2\\.25 +[0-9.]+ +[0-9.]+ .*report: ")
file(MAKE_DIRECTORY ${OUT}/cal_bad)
file(WRITE ${OUT}/cal_bad/captures.yaml "sensor: left_depth_optical\nwidth_px: 640\nheight_px: 480\ncaptures:\n  - {file: missing.png, distance_m: 1.0}\n")
add_test(NAME cli.calibrate_missing_capture COMMAND ${CAL} intrinsic --captures ${OUT}/cal_bad --out ${OUT}/bad_lut.yml)
set_tests_properties(cli.calibrate_missing_capture PROPERTIES PASS_REGULAR_EXPRESSION "cal_bad/missing\\.png: cannot read the depth PNG")
file(MAKE_DIRECTORY ${OUT}/cal_badkey)
file(WRITE ${OUT}/cal_badkey/captures.yaml "sensor: left_depth_optical\nwidth_px: 640\nheight_px: 480\ncaptures:\n  - {file: a.png, distance: 1.0}\n")
add_test(NAME cli.calibrate_bad_index COMMAND ${CAL} intrinsic --captures ${OUT}/cal_badkey --out ${OUT}/bad_lut.yml)
set_tests_properties(cli.calibrate_bad_index PROPERTIES PASS_REGULAR_EXPRESSION "captures\\.yaml:5: captures\\[0\\]\\.distance_m: missing required key")

# copilot-calibrate align: live squaring to a wall, on png:// sequences of rendered walls
add_test(NAME cli.calibrate_align_capture_tilted COMMAND ${SIM} wall-capture --sensor left --depths 2.0 --tilt-deg 5 --frames 3 --seed 5 --out ${OUT}/align_tilted)
add_test(NAME cli.calibrate_align_capture_square COMMAND ${SIM} wall-capture --sensor left --depths 1.5 --tilt-deg -0.4 --frames 3 --seed 6 --out ${OUT}/align_square)
add_test(NAME cli.calibrate_align_tilted COMMAND ${CAL} align --depth png://${OUT}/align_tilted)
set_tests_properties(cli.calibrate_align_tilted PROPERTIES DEPENDS cli.calibrate_align_capture_tilted
  PASS_REGULAR_EXPRESSION "frame +0  angle (4\\.[5-9]|5\\.[0-4])[0-9]* deg  turn right (4\\.[5-9]|5\\.[0-4]).*3 frames, 0 aligned"
  FAIL_REGULAR_EXPRESSION "ALIGNED")
add_test(NAME cli.calibrate_align_square COMMAND ${CAL} align --depth png://${OUT}/align_square --frames 2)
set_tests_properties(cli.calibrate_align_square PROPERTIES DEPENDS cli.calibrate_align_capture_square
  PASS_REGULAR_EXPRESSION "frame +0  angle 0\\.[0-9]+ deg  ALIGNED.*frame +1  angle 0\\.[0-9]+ deg  ALIGNED.*2 frames, 2 aligned"
  FAIL_REGULAR_EXPRESSION "turn")
add_test(NAME cli.calibrate_align_missing_folder COMMAND ${CAL} align --depth png://${OUT}/no_such_walls)
set_tests_properties(cli.calibrate_align_missing_folder PROPERTIES
  PASS_REGULAR_EXPRESSION "copilot-calibrate: png://.*/no_such_walls: no such folder")
add_test(NAME cli.calibrate_align_missing_folder_fails COMMAND ${CAL} align --depth png://${OUT}/no_such_walls)
set_tests_properties(cli.calibrate_align_missing_folder_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.calibrate_align_bad_scheme COMMAND ${CAL} align --depth kinect://0)
set_tests_properties(cli.calibrate_align_bad_scheme PROPERTIES PASS_REGULAR_EXPRESSION "copilot-calibrate: .*kinect://0")
add_test(NAME cli.calibrate_align_bad_sensor COMMAND ${CAL} align --depth png://${OUT}/align_square --sensor rear_depth_optical)
set_tests_properties(cli.calibrate_align_bad_sensor PROPERTIES DEPENDS cli.calibrate_align_capture_square
  PASS_REGULAR_EXPRESSION "copilot-calibrate: .*no sensor 'rear_depth_optical'")

# copilot-sim run: the stack's depth LUTs.
add_test(NAME cli.sim_run_lut_count COMMAND ${SIM} run ${EXAMPLES}/hinged_door.yaml --fast-depth --lut ${EXAMPLES}/hinged_door.yaml)
set_tests_properties(cli.sim_run_lut_count PROPERTIES PASS_REGULAR_EXPRESSION "--lut: give one per sensor \\(2\\) or none")
add_test(NAME cli.sim_run_lut_with_bridge COMMAND ${SIM} run ${EXAMPLES}/hinged_door.yaml --bridge ${OUT}/unused.sock
  --lut ${EXAMPLES}/hinged_door.yaml --lut ${EXAMPLES}/hinged_door.yaml)
set_tests_properties(cli.sim_run_lut_with_bridge PROPERTIES PASS_REGULAR_EXPRESSION "--lut with --bridge: the stack is the copilot process")
add_test(NAME cli.sim_run_bad_lut COMMAND ${SIM} run ${EXAMPLES}/hinged_door.yaml --fast-depth
  --lut ${EXAMPLES}/hinged_door.yaml --lut ${EXAMPLES}/hinged_door.yaml)
set_tests_properties(cli.sim_run_bad_lut PROPERTIES PASS_REGULAR_EXPRESSION "hinged_door.yaml: not a depth LUT file")
