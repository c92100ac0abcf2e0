# sim/: the simulator. Links stack/ and worlds/; the stack never links this.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)  # double precision
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

copilot_library(copilot_sim
  SOURCES motor_model.cpp physics_world.cpp motor_controller.cpp demand_script.cpp drive_episode.cpp
          top_down_view.cpp render/depth_renderer.cpp render/depth_renderer_egl.cpp render/scene_mesh.cpp
          render/software_rasterizer.cpp sensor/structured_light_model.cpp
          sensor/depth_camera.cpp ray_caster.cpp calibration_rig.cpp eval_detection.cpp simulated_user.cpp closed_loop.cpp
  DEPS copilot_app copilot_worlds copilot_perception copilot_io copilot_core
  PRIVATE_DEPS PkgConfig::BULLET opencv_core opencv_imgproc opencv_imgcodecs OpenGL::OpenGL OpenGL::EGL)

target_compile_definitions(copilot_sim PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

copilot_executable(copilot-sim SOURCES app/copilot_sim_main.cpp DEPS copilot_sim CLI11::CLI11)
target_compile_definitions(copilot-sim PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
