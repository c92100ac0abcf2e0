find_package(OpenCV REQUIRED COMPONENTS core imgproc)
# PCL for the wall plane's RANSAC only (wall_plane.cpp; the header exposes Eigen).
find_package(PCL 1.13 REQUIRED COMPONENTS common sample_consensus segmentation)
# stack/perception: the paper's §4: depth LUTs and the RANSAC wall plane, warp & fuse, occupancy histogram,
# feature detector, VALIDATE-DOORS, door tracker.
copilot_library(copilot_perception
  SOURCES warp_fuse.cpp occupancy_histogram.cpp door_validation.cpp door_tracker.cpp depth_lut.cpp
          feature_detector.cpp wall_plane.cpp
  DEPS copilot_core
  PRIVATE_DEPS opencv_core opencv_imgproc pcl_sample_consensus pcl_common)
# PCL's headers warn under the project's flags: include them as system headers.
target_include_directories(copilot_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# The fuse's projection loop is branch-free selects; GCC vectorises it only when
# told floating-point compares cannot trap (the stack never unmasks FP exceptions).
set_source_files_properties(warp_fuse.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
