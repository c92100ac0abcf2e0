#include "stack/control/velocity_pid.h"

#include <cmath>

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
};

Step step_response(const WheelPidParams& p, double target, double saturate_until_s = 0.0) {
  WheelPid pid(p);
  WheelPlant plant;
  Step s;
  const double dt = 0.01;
  double last_out = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double t = k * dt;
    double demand = pid.step(target, plant.v, dt);
    if (t < saturate_until_s) demand = std::min(demand, 0.05);  // the wheel is held back (a kerb)
    plant.step(demand, dt);
    s.overshoot = std::max(s.overshoot, (plant.v - target) / target);
    if (std::abs(plant.v - target) > 0.05 * target) last_out = t + dt;
  }
  s.settle_s = last_out;
  s.final_error = plant.v - target;
  return s;
}

TEST(WheelPid, StepResponseWithinStatedOvershootAndSettlingTime) {
  // Stated: a 0.4 m/s step settles within 5 % in 0.3 s with under 5 % overshoot, no steady error.
  const Step s = step_response({}, 0.4);
  EXPECT_LT(s.overshoot, 0.05);
  EXPECT_LT(s.settle_s, 0.3);
  EXPECT_NEAR(s.final_error, 0.0, 0.005);
}

TEST(WheelPid, AntiWindupAfterSaturation) {
  // Held back for 1.5 s, then released: without anti-windup the integral would overshoot badly.
  const Step s = step_response({}, 0.4, 1.5);
  EXPECT_LT(s.overshoot, 0.15);
  EXPECT_NEAR(s.final_error, 0.0, 0.005);
  WheelPidParams no_aw;
  no_aw.max_integral = 100.0;
  WheelPid pid(no_aw);
  for (int k = 0; k < 150; ++k) pid.step(0.4, 0.0, 0.01);
  EXPECT_LT(std::abs(pid.integral()), 0.4 * 1.5 + 1e-9);  // bounded even with a loose clamp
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
