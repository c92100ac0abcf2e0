#include "sim/motor_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace copilot::sim {

MotorControllerNode::MotorControllerNode(bus::CanBus& bus, int encoder_ticks_per_rev, MotorControllerParams params)
    : bus_(bus), ticks_per_rev_(encoder_ticks_per_rev), params_(params) {}

void MotorControllerNode::on_bus_tick(double t_s, double left_angle, double right_angle) {
  while (auto f = bus_.receive(0.0)) {
    bus::ChairMessage m;
    if (rx_.receive(f->frame, m) != bus::DecodeError::kNone) continue;
    if (const auto* d = std::get_if<bus::MotorDemand>(&m)) {
      target_ = *d;
      last_demand_s_ = f->t_s;
    }
  }
  const double dt = std::max(0.0, t_s - last_tick_s_);
  last_tick_s_ = t_s;
  tripped_ = t_s - last_demand_s_ > params_.watchdog_s + 1e-9;
  const bool brake = tripped_ || !target_.enable;
  const double step = params_.demand_slew_per_s * dt;
  const auto slew = [&](double current, double target) { return current + std::clamp(target - current, -step, step); };
  if (brake) {
    command_ = {0.0, 0.0, true};
  } else {
    command_ = {slew(command_.left, target_.left), slew(command_.right, target_.right), false};
  }

  const auto ticks = [&](double angle) {
    return bus::wrap_ticks(static_cast<std::int64_t>(std::floor(angle / (2.0 * std::numbers::pi) * ticks_per_rev_)));
  };
  bus_.send(tx_.encode(bus::Encoders{ticks(left_angle), ticks(right_angle)}));
  if (t_s + 1e-9 >= next_heartbeat_s_) {
    bus_.send(tx_.encode(bus::Heartbeat{bus::NodeId::kMotorController,
                                        tripped_ ? bus::NodeState::kStopped : bus::NodeState::kOperational, 0}));
    next_heartbeat_s_ = t_s + params_.heartbeat_period_s;
  }
}

}  // namespace copilot::sim
