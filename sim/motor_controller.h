#pragma once
// The simulated motor controller, a node on the chair bus: reads MOTOR_DEMAND,
// applies it to the motors through a slew limit, publishes ENCODERS at 100 Hz
// and HEARTBEAT at 10 Hz, and brakes to a stop when no valid demand has
// arrived for the watchdog period (DESIGN.md: 100 ms).

#include <cstdint>

#include "sim/physics_world.h"
#include "stack/io/can_bus.h"
#include "stack/io/chair_protocol.h"

namespace copilot::sim {

struct MotorControllerParams {
  double watchdog_s{0.1};          // demand older than this brakes the chair
  double demand_slew_per_s{4.0};   // how fast the applied demand may change (full scale per second)
  double heartbeat_period_s{0.1};
};

class MotorControllerNode {
 public:
  MotorControllerNode(bus::CanBus& bus, int encoder_ticks_per_rev, MotorControllerParams params = {});

  // One bus period at time t_s: drain the bus, update the command, publish
  // ENCODERS from the wheels' accumulated angles (and HEARTBEAT when due).
  void on_bus_tick(double t_s, double left_wheel_angle_rad, double right_wheel_angle_rad);

  const WheelCommand& command() const { return command_; }
  bool watchdog_tripped() const { return tripped_; }
  const bus::FrameReceiver& receiver() const { return rx_; }

 private:
  bus::CanBus& bus_;
  int ticks_per_rev_;
  MotorControllerParams params_;
  bus::FrameEncoder tx_;
  bus::FrameReceiver rx_;
  bus::MotorDemand target_;
  double last_demand_s_{-1e9};
  double last_tick_s_{0.0};
  double next_heartbeat_s_{0.0};
  bool tripped_{true};  // no demand yet: braked
  WheelCommand command_;
};

}  // namespace copilot::sim
