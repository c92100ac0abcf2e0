// The Copilot object from scripted bus frames and rendered depth: the door
// icon, the one-button traversal, the joystick override within one control
// period, and the stop causes, all seen on the bus as a chair would see them.
#include "stack/app/copilot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "tests/support/sim_fixtures.h"

namespace copilot {
namespace {

const ChairModel& chair() { return copilot::testing::test_chair(); }

// Two frames per sensor of a 90 cm doorway 2 m ahead (or, hidden, of the same doorway behind a
// box 1.9 m tall and 1.4 m wide 0.9 m ahead of the chair), rendered once.
std::vector<std::vector<DepthImage>> render_door_frames(bool hidden) {
  worlds::Scenario s = testing::doorway_two_metres_ahead(5);
  if (hidden) s.clutter.push_back({worlds::ClutterKind::kBox, {-0.9, 0.0, 0.0}, {0.4, 1.4, 1.9}, worlds::Material::kMatte});
  std::vector<std::vector<DepthImage>> out;
  for (std::uint64_t f = 0; f < 2; ++f) out.push_back(testing::render_sensors(s, testing::start_pose(s), "carmine-1.09", f));
  return out;
}
const std::vector<std::vector<DepthImage>>& door_frames() {
  static const std::vector<std::vector<DepthImage>> frames = render_door_frames(false);
  return frames;
}
const std::vector<std::vector<DepthImage>>& hidden_frames() {
  static const std::vector<std::vector<DepthImage>> frames = render_door_frames(true);
  return frames;
}

// A scripted chair bus around one Copilot: encoders, joystick and input events in; DISPLAY and MOTOR_DEMAND out.
struct Rig {
  explicit Rig(const CopilotConfig& config = {}) : copilot(chair(), config) {}
  Copilot copilot;
  bus::FrameEncoder input;    // the input device and the motor controller's frames
  bus::FrameReceiver watch;   // reads what the stack sends
  double t{0.0};
  bool encoders{true}, depth{true}, hidden{false};
  int joy_x{0}, joy_y{0};
  std::vector<bus::TimedFrame> extra;
  bus::Display display{};
  bus::MotorDemand demand{};
  int n{0};

  void press(bus::InputId id = bus::InputId::kTraverseButton) {
    extra.push_back({input.encode(bus::InputEvent{id, true, bus::DriveMode::kJoystick}), t});
    extra.push_back({input.encode(bus::InputEvent{id, false, bus::DriveMode::kJoystick}), t});
  }
  // One 10 ms bus period.
  void tick() {
    std::vector<bus::TimedFrame> rx = extra;
    extra.clear();
    if (encoders) rx.push_back({input.encode(bus::Encoders{1000, 1000}), t});
    rx.push_back({input.encode(bus::Joystick{joy_x, joy_y}), t});
    std::vector<DepthImage> frames;
    std::vector<const DepthImage*> ptrs(chair().sensors.size(), nullptr);
    if (depth && n % 3 == 0) {
      frames = (hidden ? hidden_frames() : door_frames())[static_cast<std::size_t>(n / 3) % 2];
      for (std::size_t k = 0; k < frames.size(); ++k) {
        frames[k].stamp_s = t;
        ptrs[k] = &frames[k];
      }
    }
    for (const can_frame& f : copilot.step(t, ptrs, rx)) {
      bus::ChairMessage m;
      EXPECT_EQ(watch.receive(f, m), bus::DecodeError::kNone) << "the stack sent a bad frame";
      if (const auto* d = std::get_if<bus::Display>(&m)) display = *d;
      if (const auto* md = std::get_if<bus::MotorDemand>(&m)) demand = *md;
    }
    t += 0.01;
    ++n;
  }
  void run(double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds / 0.01)); ++i) tick();
  }
};

TEST(Copilot, DoorIconButtonOverrideAndStopsOverTheBus) {
  Rig rig;
  rig.run(0.05);
  EXPECT_EQ(rig.display.state, bus::ControlState::kManual);
  EXPECT_FALSE(rig.display.door_icon);
  rig.run(1.0);
  ASSERT_TRUE(rig.display.door_icon) << "no door offered after 1 s of a 90 cm door at 2 m";
  EXPECT_EQ(rig.display.state, bus::ControlState::kDoorAvailable);
  ASSERT_TRUE(rig.copilot.status().door);
  EXPECT_NEAR(rig.copilot.status().door->width_m, 0.9, 0.05);
  EXPECT_NEAR(rig.copilot.status().door->centre_odom_m.x(), 2.0, 0.1);

  // One press: traversal; the chair is held still, so the PID asks for forward drive.
  rig.press();
  rig.run(0.3);
  EXPECT_EQ(rig.display.state, bus::ControlState::kTraversing);
  EXPECT_TRUE(rig.demand.enable);
  EXPECT_GT(rig.demand.left, 0.0);
  EXPECT_GT(rig.demand.right, 0.0);
  EXPECT_TRUE(rig.copilot.status().plan.valid);

  // The joystick takes over in the same control period it arrives in.
  rig.joy_x = 50;
  rig.tick();
  EXPECT_EQ(rig.display.state, bus::ControlState::kManual);
  EXPECT_EQ(rig.display.reason, bus::StopReason::kUserOverride);
  rig.joy_x = 0;
  rig.run(0.1);

  // Encoders go quiet: stopped within the 0.1 s timeout plus a period, drive released once still.
  rig.press();
  rig.run(0.1);
  ASSERT_EQ(rig.display.state, bus::ControlState::kTraversing);
  rig.encoders = false;
  rig.run(0.12);
  EXPECT_EQ(rig.display.state, bus::ControlState::kStopped);
  EXPECT_EQ(rig.display.reason, bus::StopReason::kEncodersStale);
  rig.encoders = true;
  rig.run(0.1);

  // Depth goes quiet during a traversal: stopped, reason sensors stale.
  rig.press();
  rig.run(0.1);
  ASSERT_EQ(rig.display.state, bus::ControlState::kTraversing);
  rig.depth = false;
  rig.run(0.4);
  EXPECT_EQ(rig.display.state, bus::ControlState::kStopped);
  EXPECT_EQ(rig.display.reason, bus::StopReason::kSensorsStale);
  EXPECT_FALSE(rig.display.door_icon);
}

// A traversal that stops leaves its door offered while the chair is within commit_distance_m
// of it, though the tracker has lost it (up close, a chair stopped with its corner at a jamb
// sees no door): a press resumes, or the user drives (backs off) and presses again. Farther
// than that, or once the user has taken over a traversal, the door goes with the tracker's.
TEST(Copilot, AStoppedTraversalsDoorIsOfferedAgainWhileItIsNear) {
  for (const bool near : {true, false}) {
    CopilotConfig config;
    if (!near) config.commit_distance_m = 1.5;  // the door is 2 m away
    Rig rig(config);
    rig.run(1.0);
    ASSERT_TRUE(rig.display.door_icon) << near;
    rig.press();
    rig.run(0.3);
    ASSERT_EQ(rig.display.state, bus::ControlState::kTraversing) << near;
    rig.depth = false;  // a stop (sensors stale) ...
    rig.run(0.4);
    ASSERT_EQ(rig.display.state, bus::ControlState::kStopped) << near;
    rig.depth = true;   // ... and, the depth back, the door hidden: the tracker loses it
    rig.hidden = true;
    rig.run(1.0);
    EXPECT_FALSE(rig.copilot.status().door) << near << ": the tracker still has the door";
    EXPECT_EQ(rig.display.state, bus::ControlState::kStopped) << near;
    if (!near) {
      EXPECT_FALSE(rig.display.door_icon) << "offered again 2 m from a door, beyond commit_distance_m";
      continue;
    }
    EXPECT_TRUE(rig.display.door_icon) << "the stopped traversal's door is not offered again";
    // The user drives (backs off): the door is still offered, and a press commits to it.
    rig.joy_y = -50;
    rig.run(0.1);
    rig.joy_y = 0;
    rig.run(0.1);
    EXPECT_EQ(rig.display.state, bus::ControlState::kDoorAvailable);
    EXPECT_TRUE(rig.display.door_icon);
    rig.press();
    rig.tick();
    EXPECT_EQ(rig.display.state, bus::ControlState::kTraversing);
    // Taken over, the traversal leaves nothing to resume.
    rig.joy_x = 50;
    rig.tick();
    rig.joy_x = 0;
    rig.run(0.1);
    EXPECT_EQ(rig.display.reason, bus::StopReason::kUserOverride);
    EXPECT_FALSE(rig.display.door_icon) << "a door offered after the user took over";
  }
}

TEST(Copilot, BadFramesAreCountedAndDropped) {
  Rig rig;
  rig.depth = false;
  can_frame bad = rig.input.encode(bus::Joystick{100, 100});
  bad.data[2] ^= 0x40;  // corrupt a payload bit: the CRC no longer matches
  rig.extra.push_back({bad, 0.0});
  rig.run(0.2);
  EXPECT_EQ(rig.copilot.status().bus_errors, 1u);
  EXPECT_EQ(rig.display.state, bus::ControlState::kManual);
  EXPECT_LE(std::abs(rig.demand.left), 0.05);  // the corrupted full-forward joystick did not drive

  DepthImage wrong;
  wrong.width = 10;
  wrong.height = 10;
  wrong.mm.assign(100, 1000);
  std::vector<const DepthImage*> ptrs(chair().sensors.size(), &wrong);
  rig.copilot.step(rig.t, ptrs, {});
  EXPECT_EQ(rig.copilot.status().frames_rejected, chair().sensors.size());
}

}  // namespace
}  // namespace copilot
