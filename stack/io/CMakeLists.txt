find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenNI2 REQUIRED IMPORTED_TARGET libopenni2)
copilot_library(copilot_io
  SOURCES chair_protocol.cpp loopback_bus.cpp socketcan_bus.cpp candump_log.cpp depth_png.cpp depth_source.cpp
          openni2_source.cpp can_uri.cpp bridge.cpp
  DEPS copilot_core
  PRIVATE_DEPS opencv_core opencv_imgcodecs PkgConfig::OpenNI2)
