# stack/control: wheel velocity PID and the shared-control state machine.
copilot_library(copilot_control
  SOURCES velocity_pid.cpp shared_control.cpp
  DEPS copilot_planning copilot_mapping)
