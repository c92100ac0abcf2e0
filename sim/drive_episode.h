#pragma once
// `copilot-sim drive`: the chair in a scenario's world, driven by scripted
// MOTOR_DEMAND frames over the loopback bus through the simulated motor
// controller, in lockstep (physics 240 Hz, bus 100 Hz).

#include <cstdint>
#include <iosfwd>
#include <vector>

#include "sim/demand_script.h"
#include "sim/motor_controller.h"
#include "sim/physics_world.h"
#include "stack/io/loopback_bus.h"
#include "stack/core/chair_model.h"
#include "worlds/scenario.h"

namespace copilot::sim {

struct TrajectorySample {
  double t_s{0.0};
  double x_m{0.0};          // ground-truth vehicle origin, world frame
  double y_m{0.0};
  double yaw_rad{0.0};
  double speed_mps{0.0};
  double yaw_rate_radps{0.0};
  std::int32_t left_ticks{0};   // the last ENCODERS the scripted stack received
  std::int32_t right_ticks{0};
  bool braking{true};           // the motor controller's state
};

struct DriveOptions {
  double duration_s{-1.0};      // < 0: until 2 s after the script's last row
  std::ostream* bus_log{nullptr};  // candump -L of every frame on the bus (as a listener saw it)
  PhysicsParams physics;
  MotorControllerParams controller;
};

struct DriveResult {
  std::vector<TrajectorySample> trajectory;  // at 100 Hz
  std::vector<Contact> contacts;
  std::uint64_t encoder_frames{0};  // ENCODERS frames the stack side accepted
};

// The loopback bus faults a scenario asks for (every node's frames suffer them).
bus::LoopbackFaults loopback_faults(const worlds::Scenario& scenario);

DriveResult run_drive(const worlds::Scenario& scenario, const ChairModel& chair, const DemandScript& script,
                      const DriveOptions& options = {});

// The trajectory as CSV (header t_s,x_m,y_m,yaw_rad,speed_mps,yaw_rate_radps,left_ticks,right_ticks,braking).
void write_trajectory_csv(std::ostream& out, const std::vector<TrajectorySample>& trajectory);

}  // namespace copilot::sim
