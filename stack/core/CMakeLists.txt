copilot_library(copilot_core
  SOURCES pose.cpp polygon.cpp rng.cpp yaml_params.cpp depth_intrinsics.cpp chair_model.cpp
  DEPS Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp urdfdom::urdfdom_model console_bridge::console_bridge)
