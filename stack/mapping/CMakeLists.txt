# stack/mapping: the paper's §5.1 (rolling costmap) and wheel odometry.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
copilot_library(copilot_mapping
  SOURCES odometry.cpp costmap.cpp
  DEPS copilot_core
  PRIVATE_DEPS opencv_core opencv_imgproc)
