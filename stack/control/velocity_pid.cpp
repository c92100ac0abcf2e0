#include "stack/control/velocity_pid.h"

#include <algorithm>
#include <cmath>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, WheelPidParams& p) {
  r.field("kp", p.kp);
  r.field("ki", p.ki);
  r.field("kd", p.kd);
  r.field("feedforward_per_mps", p.feedforward_per_mps);
  r.field("static_demand", p.static_demand);
  r.field("max_demand", p.max_demand);
  r.field("max_integral", p.max_integral);
  r.ensure(p.kp >= 0.0 && p.ki >= 0.0 && p.kd >= 0.0, "kp", "gains must not be negative");
  r.ensure(p.max_demand > 0.0 && p.max_demand <= 1.0, "max_demand", "must be in (0, 1]");
  r.ensure(p.max_integral >= 0.0, "max_integral", "must not be negative");
}

void load(ParamReader& r, VelocityControlParams& p) {
  r.section("pid", p.pid);
  r.field("acc_mps2", p.acc_mps2);
  r.field("dec_mps2", p.dec_mps2);
  r.field("acc_rps2", p.acc_rps2);
  r.field("stop_speed_mps", p.stop_speed_mps);
  r.ensure(p.acc_mps2 > 0.0 && p.dec_mps2 > 0.0 && p.acc_rps2 > 0.0, "acc_mps2", "acceleration limits must be positive");
}

double WheelPid::step(double target, double measured, double dt) {
  const double error = target - measured;
  const double derivative = has_last_ && dt > 0.0 ? (error - last_error_) / dt : 0.0;
  last_error_ = error;
  has_last_ = true;
  const double ff = p_.feedforward_per_mps * target +
                    (std::abs(target) > 1e-3 ? std::copysign(p_.static_demand, target) : 0.0);
  const double unclamped = ff + p_.kp * error + p_.ki * integral_ + p_.kd * derivative;
  // Anti-windup: integrate only while the output is not saturated in the error's direction.
  const bool saturated = (unclamped >= p_.max_demand && error > 0.0) || (unclamped <= -p_.max_demand && error < 0.0);
  if (!saturated && dt > 0.0) {
    integral_ += error * dt;
    if (p_.ki > 0.0) integral_ = std::clamp(integral_, -p_.max_integral / p_.ki, p_.max_integral / p_.ki);
  }
  return std::clamp(ff + p_.kp * error + p_.ki * integral_ + p_.kd * derivative, -p_.max_demand, p_.max_demand);
}

void WheelPid::reset() {
  integral_ = 0.0;
  last_error_ = 0.0;
  has_last_ = false;
}

VelocityController::VelocityController(const VelocityControlParams& params, double wheel_separation_m)
    : p_(params), separation_m_(wheel_separation_m), left_(params.pid), right_(params.pid) {}

void VelocityController::reset() {
  left_.reset();
  right_.reset();
  setpoint_ = {};
}

namespace {

double slew(double current, double target, double up, double down, double dt) {
  // Speeding up (away from zero) is limited by up, slowing down by down.
  const bool slowing = std::abs(target) < std::abs(current) || target * current < 0.0;
  const double step = (slowing ? down : up) * dt;
  return current + std::clamp(target - current, -step, step);
}

}  // namespace

WheelDemand VelocityController::step(const VelocityCommand& target, const WheelSpeeds& measured, double dt) {
  setpoint_.v_mps = slew(setpoint_.v_mps, target.v_mps, p_.acc_mps2, p_.dec_mps2, dt);
  setpoint_.w_rps = slew(setpoint_.w_rps, target.w_rps, p_.acc_rps2, p_.acc_rps2, dt);
  const double half = 0.5 * separation_m_;
  const double vl = setpoint_.v_mps - setpoint_.w_rps * half;
  const double vr = setpoint_.v_mps + setpoint_.w_rps * half;
  const bool stopping = target.v_mps == 0.0 && target.w_rps == 0.0 && setpoint_.v_mps == 0.0 && setpoint_.w_rps == 0.0;
  const bool still = std::abs(measured.left_mps) < p_.stop_speed_mps && std::abs(measured.right_mps) < p_.stop_speed_mps;
  if (stopping && still) {
    left_.reset();
    right_.reset();
    return {0.0, 0.0, false};  // released: the controller's brake holds the chair
  }
  return {left_.step(vl, measured.left_mps, dt), right_.step(vr, measured.right_mps, dt), true};
}

}  // namespace copilot
