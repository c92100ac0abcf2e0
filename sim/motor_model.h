#pragma once
// A permanent-magnet DC motor and gearbox driving one wheel: voltage from the
// demand, back-EMF from the wheel speed, a current limit, and an
// electromagnetic brake that holds the wheel when the controller brakes.

namespace copilot::sim {

struct MotorParams {
  double bus_voltage_v{24.0};
  double resistance_ohm{0.15};      // armature
  double torque_constant_nm_per_a{0.09};  // = back-EMF constant in V s/rad
  double gear_ratio{20.0};           // motor turns per wheel turn
  double gear_efficiency{0.85};
  double current_limit_a{25.0};      // the controller's limit
  double rolling_resistance_nm{3.4}; // at the wheel (C_rr ~0.02 of a 213 kg chair on two wheels)
  double brake_damping_nms{400.0};   // electromagnetic brake: torque per wheel rad/s ...
  double brake_max_nm{80.0};         // ... up to this holding torque
};

// Wheel torque (N m) for demand in [-1, 1] (fraction of bus voltage) at wheel
// speed omega (rad/s). brake: no drive, the brake holds the wheel instead.
double wheel_torque_nm(const MotorParams& p, double demand, double wheel_omega_radps, bool brake);

// The free-running wheel speed (rad/s) at full demand, ignoring rolling resistance.
double no_load_wheel_speed_radps(const MotorParams& p);

}  // namespace copilot::sim
