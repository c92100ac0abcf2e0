copilot_library(copilot_io
  SOURCES chair_protocol.cpp loopback_bus.cpp socketcan_bus.cpp candump_log.cpp
  DEPS copilot_core)
