find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
copilot_library(copilot_io
  SOURCES chair_protocol.cpp loopback_bus.cpp socketcan_bus.cpp candump_log.cpp depth_png.cpp
  DEPS copilot_core
  PRIVATE_DEPS opencv_core opencv_imgcodecs)
