#include "sim/motor_model.h"

#include <algorithm>
#include <cmath>

namespace copilot::sim {

double wheel_torque_nm(const MotorParams& p, double demand, double omega, bool brake) {
  // Rolling resistance opposes motion, smoothed through zero so a stopped wheel does not chatter.
  const double rolling = -p.rolling_resistance_nm * std::tanh(omega / 0.2);
  if (brake) return rolling + std::clamp(-p.brake_damping_nms * omega, -p.brake_max_nm, p.brake_max_nm);
  const double u = std::isfinite(demand) ? std::clamp(demand, -1.0, 1.0) : 0.0;
  const double motor_omega = p.gear_ratio * omega;
  const double current = std::clamp((u * p.bus_voltage_v - p.torque_constant_nm_per_a * motor_omega) / p.resistance_ohm,
                                    -p.current_limit_a, p.current_limit_a);
  return rolling + p.gear_efficiency * p.gear_ratio * p.torque_constant_nm_per_a * current;
}

double no_load_wheel_speed_radps(const MotorParams& p) {
  return p.bus_voltage_v / (p.torque_constant_nm_per_a * p.gear_ratio);
}

}  // namespace copilot::sim
