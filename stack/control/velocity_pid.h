#pragma once
// Wheel velocity control: the body command (v, w) slewed within comfortable
// acceleration limits, split into left and right wheel speeds, and one PID
// per wheel on the encoder speed, with feed-forward and anti-windup, giving
// the MOTOR_DEMAND fractions (-1..1) at the control rate (100 Hz).

#include "stack/mapping/odometry.h"
#include "stack/planning/local_planner.h"

namespace copilot {

class ParamReader;

struct WheelPidParams {
  double kp{0.5};                  // demand per m/s of speed error (low: stable with 150 ms of bus delay round the loop)
  double ki{0.5};                  // demand per m of integrated error
  double kd{0.0};                  // demand per m/s^2 of error rate
  double feedforward_per_mps{0.46};  // demand per m/s of setpoint (1 / the motors' top speed)
  double static_demand{0.03};      // added in the direction of motion (rolling resistance)
  double max_demand{1.0};          // output clamp
  double max_integral{0.3};        // |ki * integral| never exceeds this (a second anti-windup bound)
};
void load(ParamReader& r, WheelPidParams& p);

struct VelocityControlParams {
  WheelPidParams pid;
  double acc_mps2{0.6};            // body linear acceleration limit (comfort)
  double dec_mps2{1.0};            // ... when slowing down
  double acc_rps2{1.2};            // body angular acceleration limit
  double stop_speed_mps{0.02};     // below this with a zero target the demand is released
};
void load(ParamReader& r, VelocityControlParams& p);

// One wheel.
class WheelPid {
 public:
  explicit WheelPid(const WheelPidParams& params = {}) : p_(params) {}
  // Demand for target speed given the measured one, dt_s after the last call.
  double step(double target_mps, double measured_mps, double dt_s);
  void reset();
  double integral() const { return integral_; }

 private:
  WheelPidParams p_;
  double integral_{0.0};
  double last_error_{0.0};
  bool has_last_{false};
};

struct WheelDemand {
  double left{0.0};
  double right{0.0};
  bool enable{false};
};

class VelocityController {
 public:
  VelocityController(const VelocityControlParams& params, double wheel_separation_m);
  // One control period: slews the setpoint towards target, runs both PIDs.
  // enable = false (a stop) ramps the setpoint down at dec_mps2 and releases
  // the drive once the chair has stopped.
  WheelDemand step(const VelocityCommand& target, const WheelSpeeds& measured, double dt_s);
  // Drops the setpoint and integrators (e.g. after a fault).
  void reset();
  const VelocityCommand& setpoint() const { return setpoint_; }

 private:
  VelocityControlParams p_;
  double separation_m_;
  WheelPid left_, right_;
  VelocityCommand setpoint_;
};

}  // namespace copilot
