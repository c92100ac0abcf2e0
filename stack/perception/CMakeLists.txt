find_package(OpenCV REQUIRED COMPONENTS core imgproc)
# stack/perception: the paper's §4 (in progress: depth LUTs, warp & fuse, occupancy histogram, feature detector, VALIDATE-DOORS, door tracker).
copilot_library(copilot_perception
  SOURCES warp_fuse.cpp occupancy_histogram.cpp door_validation.cpp door_tracker.cpp depth_lut.cpp
          feature_detector.cpp
  DEPS copilot_core
  PRIVATE_DEPS opencv_core opencv_imgproc)
