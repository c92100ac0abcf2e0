#include "sim/motor_controller.h"

#include <gtest/gtest.h>

#include "sim/motor_model.h"
#include "stack/io/loopback_bus.h"

namespace copilot::sim {
namespace {

struct Rig {
  bus::LoopbackHub hub{1};
  std::unique_ptr<bus::CanBus> stack = hub.connect("stack");
  std::unique_ptr<bus::CanBus> motor = hub.connect("motor");
  MotorControllerNode node{*motor, 4096};
  bus::FrameEncoder tx;
  bus::FrameReceiver rx;
  int encoders = 0;
  int heartbeats = 0;
  bus::Encoders last;

  // One 10 ms bus period: the stack (optionally) sends a demand, the controller runs, the stack listens.
  void tick(int k, const bus::MotorDemand* demand, double angle_rad = 0.0) {
    hub.advance_to(0.01 * k);
    if (demand) stack->send(tx.encode(*demand));
    node.on_bus_tick(0.01 * k, angle_rad, -angle_rad);
    while (auto f = stack->receive(0.0)) {
      bus::ChairMessage m;
      if (rx.receive(f->frame, m) != bus::DecodeError::kNone) continue;
      if (auto* e = std::get_if<bus::Encoders>(&m)) {
        ++encoders;
        last = *e;
      }
      if (std::holds_alternative<bus::Heartbeat>(m)) ++heartbeats;
    }
  }
};

TEST(MotorController, PublishesEncodersAt100HzAndHeartbeatAt10Hz) {
  Rig r;
  const bus::MotorDemand d{0.2, 0.2, true};
  for (int k = 0; k < 100; ++k) r.tick(k, &d, 0.01 * k);
  EXPECT_EQ(r.encoders, 100);
  EXPECT_EQ(r.heartbeats, 10);
  // 0.99 rad of wheel turn = 0.99 / 2pi * 4096 ticks; the other wheel the other way.
  EXPECT_EQ(r.last.left_ticks, 645);
  EXPECT_EQ(r.last.right_ticks, -646);
}

TEST(MotorController, SlewsTowardsTheDemandAndBrakesWhenDisabled) {
  Rig r;
  const bus::MotorDemand full{1.0, -1.0, true};
  r.tick(0, &full);
  EXPECT_FALSE(r.node.command().brake);
  for (int k = 1; k <= 10; ++k) r.tick(k, &full);
  // 4 /s for 0.1 s: 0.4 of full scale, not a step.
  EXPECT_NEAR(r.node.command().left, 0.4, 1e-9);
  EXPECT_NEAR(r.node.command().right, -0.4, 1e-9);
  const bus::MotorDemand off{1.0, 1.0, false};
  r.tick(11, &off);
  EXPECT_TRUE(r.node.command().brake);
  EXPECT_EQ(r.node.command().left, 0.0);
}

TEST(MotorController, WatchdogBrakesAfter100msWithoutDemandAndIgnoresCorruptFrames) {
  Rig r;
  const bus::MotorDemand d{0.3, 0.3, true};
  r.tick(0, &d);
  EXPECT_FALSE(r.node.command().brake);
  for (int k = 1; k <= 10; ++k) {
    r.tick(k, nullptr);
    EXPECT_FALSE(r.node.command().brake) << "tripped early at " << k * 10 << " ms";
  }
  // A corrupted demand does not feed the watchdog.
  can_frame bad = r.tx.encode(d);
  bad.data[0] ^= 0x40;
  r.hub.advance_to(0.11);
  r.stack->send(bad);
  r.node.on_bus_tick(0.11, 0.0, 0.0);
  EXPECT_TRUE(r.node.command().brake);
  EXPECT_TRUE(r.node.watchdog_tripped());
  EXPECT_EQ(r.node.receiver().count(bus::DecodeError::kBadChecksum), 1u);
  r.tick(12, &d);
  EXPECT_FALSE(r.node.command().brake);  // a fresh valid demand releases it
}

TEST(MotorModel, TopSpeedCurrentLimitAndBrake) {
  const MotorParams p;
  const double w0 = no_load_wheel_speed_radps(p);
  EXPECT_NEAR(w0 * 0.165, 2.2, 0.05);  // ~2.2 m/s free-running on 0.33 m wheels
  EXPECT_LT(wheel_torque_nm(p, 1.0, w0, false), 0.0);  // at no-load speed only rolling resistance is left
  // Stalled at full demand: limited by the controller's current limit.
  const double stall = wheel_torque_nm(p, 1.0, 0.0, false);
  EXPECT_NEAR(stall, p.gear_efficiency * p.gear_ratio * p.torque_constant_nm_per_a * p.current_limit_a, 1e-9);
  EXPECT_DOUBLE_EQ(wheel_torque_nm(p, -1.0, 0.0, false), -stall);
  // Back-EMF: driving faster than the demand asks generates braking torque.
  EXPECT_LT(wheel_torque_nm(p, 0.2, 0.8 * w0, false), 0.0);
  // Brake: opposes motion, bounded.
  EXPECT_LT(wheel_torque_nm(p, 1.0, 2.0, true), 0.0);
  EXPECT_GE(wheel_torque_nm(p, 0.0, 100.0, true), -p.brake_max_nm - p.rolling_resistance_nm - 1e-9);
  EXPECT_DOUBLE_EQ(wheel_torque_nm(p, std::nan(""), 0.0, false), 0.0);
}

}  // namespace
}  // namespace copilot::sim
