#include "stack/control/velocity_pid.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace copilot {
namespace {

// A wheel as the PID sees it: speed follows demand * top speed with a first-order
// lag, less a constant drag (rolling resistance).
struct WheelPlant {
  double top_mps{2.16};
  double tau_s{0.25};
  double drag_mps{0.06};
  double v{0.0};
  void step(double demand, double dt) {
    const double target = demand * top_mps - (std::abs(demand) > 1e-6 ? std::copysign(drag_mps, demand) : 0.0);
    v += (target - v) * (1.0 - std::exp(-dt / tau_s));
  }
};

struct Step {
  double overshoot{0.0};
  double settle_s{1e9};   // last time outside the 5 % band
  double final_error{0.0};
  double ripple{0.0};     // peak-to-peak over the last 2 s (a sustained oscillation shows here)
};

// delay_s: how late the PID sees the wheel speed (the bus round trip: demand out, encoders back).
Step step_response(const WheelPidParams& p, double target, double saturate_until_s = 0.0, double delay_s = 0.0) {
  WheelPid pid(p);
  WheelPlant plant;
  Step s;
  const double dt = 0.01;
  double last_out = 0.0;
  std::vector<double> seen(static_cast<std::size_t>(std::lround(delay_s / dt)) + 1, 0.0);
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 800; ++k) {
    const double t = k * dt;
    double demand = pid.step(target, seen.front(), dt);
    if (t < saturate_until_s) demand = std::min(demand, 0.05);  // the wheel is held back (a kerb)
    plant.step(demand, dt);
    seen.erase(seen.begin());
    seen.push_back(plant.v);
    s.overshoot = std::max(s.overshoot, (plant.v - target) / target);
    if (std::abs(plant.v - target) > 0.05 * target) last_out = t + dt;
    if (k >= 600) {
      lo = std::min(lo, plant.v);
      hi = std::max(hi, plant.v);
    }
  }
  s.settle_s = last_out;
  s.final_error = plant.v - target;
  s.ripple = hi - lo;
  return s;
}

TEST(WheelPid, StepResponseWithinStatedOvershootAndSettlingTime) {
  // Stated: a 0.4 m/s step (the worst case: the controller slews real setpoints) settles within
  // 5 % in 2 s with under 10 % overshoot and no steady error, with no bus delay ...
  const Step s = step_response({}, 0.4);
  EXPECT_LT(s.overshoot, 0.10);
  EXPECT_LT(s.settle_s, 2.0);
  EXPECT_NEAR(s.final_error, 0.0, 0.005);
  // ... and stays stable with 100 ms round the loop (50 ms CAN latency each way): under 20 %
  // overshoot, no sustained oscillation.
  const Step d = step_response({}, 0.4, 0.0, 0.1);
  EXPECT_LT(d.overshoot, 0.20);
  EXPECT_LT(d.ripple, 0.01);
  EXPECT_NEAR(d.final_error, 0.0, 0.005);
}

TEST(WheelPid, HighGainsOscillateWithBusDelay) {
  // Why the defaults are low: twice-stiffer gains ring with the same 100 ms delay.
  WheelPidParams stiff;
  stiff.kp = 2.0;
  stiff.ki = 2.0;
  EXPECT_GT(step_response(stiff, 0.4, 0.0, 0.1).ripple, 0.05);
}

TEST(WheelPid, AntiWindupAfterSaturation) {
  // Asked for more than the motors can give (3 m/s; top speed 2.16) for 2 s, the output sits at
  // full demand and the integral must not wind up; then asked for 0.4 m/s, the wheel comes down
  // to it without undershooting far or ringing.
  for (const double loose : {0.3, 100.0}) {  // the integral clamp, and conditional integration alone
    WheelPidParams p;
    p.max_integral = loose;
    WheelPid pid(p);
    WheelPlant plant;
    double integral_at_switch = 0.0, lowest = 1e9, final_v = 0.0;
    for (int k = 0; k < 600; ++k) {
      const double target = k < 200 ? 3.0 : 0.4;
      const double demand = pid.step(target, plant.v, 0.01);
      if (k < 200) {
        EXPECT_LE(demand, 1.0);
      }
      if (k == 199) integral_at_switch = pid.integral();
      plant.step(demand, 0.01);
      if (k >= 200) lowest = std::min(lowest, plant.v);
      final_v = plant.v;
    }
    EXPECT_LT(std::abs(integral_at_switch) * p.ki, 0.05) << "wound up while saturated (clamp " << loose << ")";
    EXPECT_GT(lowest, 0.4 * 0.75) << "clamp " << loose;  // no reversal, no deep dip
    EXPECT_NEAR(final_v, 0.4, 0.02) << "clamp " << loose;
  }
}

TEST(VelocityController, AccelerationLimitedSetpointAndRelease) {
  VelocityControlParams p;
  VelocityController c(p, 0.56);
  WheelSpeeds measured;
  WheelDemand d;
  for (int k = 0; k < 10; ++k) d = c.step({1.0, 0.0}, measured, 0.01);
  EXPECT_NEAR(c.setpoint().v_mps, 10 * 0.01 * p.acc_mps2, 1e-9);  // 0.1 s of acceleration
  EXPECT_TRUE(d.enable);
  EXPECT_GT(d.left, 0.0);
  // Turning: the right wheel (outside of a left turn) gets more.
  VelocityController t(p, 0.56);
  for (int k = 0; k < 100; ++k) d = t.step({0.3, 0.5}, measured, 0.01);
  EXPECT_GT(d.right, d.left);
  // Stop: setpoint ramps to zero, then the drive is released once the wheels are still.
  for (int k = 0; k < 200; ++k) d = c.step({0.0, 0.0}, measured, 0.01);
  EXPECT_FALSE(d.enable);
  EXPECT_EQ(d.left, 0.0);
}

}  // namespace
}  // namespace copilot
