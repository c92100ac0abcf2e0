#include "stack/control/shared_control.h"

#include <gtest/gtest.h>

namespace copilot {
namespace {

// Inputs of a healthy chair at time t with a door offered and a plan.
SharedControlInputs healthy(double t) {
  SharedControlInputs in;
  in.t_s = t;
  in.joystick_stamp_s = t;
  in.sensors_stamp_s = t;
  in.encoders_stamp_s = t;
  in.door_available = true;
  in.plan_valid = true;
  in.plan = {0.3, 0.05};
  return in;
}

// Drives the machine to TRAVERSING: one period with the door offered, one with the button.
SharedControl traversing(const SharedControlParams& p = {}) {
  SharedControl sc(p);
  EXPECT_EQ(sc.step(healthy(0.00)).state, AidState::kDoorAvailable);
  auto in = healthy(0.01);
  in.traverse_pressed = true;
  const auto out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kTraversing);
  EXPECT_TRUE(out.traversal_started);
  return sc;
}

TEST(SharedControl, ManualThenDoorIconThenOneButtonThenDone) {
  SharedControl sc;
  auto in = healthy(0.0);
  in.door_available = false;
  in.joystick_y = 0.5;
  auto out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kManual);
  EXPECT_FALSE(out.door_icon);
  EXPECT_GT(out.command.v_mps, 0.0);  // the joystick drives
  in.door_available = true;
  out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kDoorAvailable);
  EXPECT_TRUE(out.door_icon);
  in = healthy(0.02);
  in.traverse_pressed = true;
  out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kTraversing);
  EXPECT_DOUBLE_EQ(out.command.v_mps, 0.3);  // the planner drives
  EXPECT_FALSE(out.door_icon);
  in = healthy(0.03);
  in.at_goal = true;
  out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kDone);
  EXPECT_FALSE(out.drive);
  out = sc.step(healthy(2.5));  // after done_hold_s
  EXPECT_EQ(out.state, AidState::kDoorAvailable);
}

TEST(SharedControl, TheButtonDoesNothingWithoutADoor) {
  SharedControl sc;
  auto in = healthy(0.0);
  in.door_available = false;
  in.traverse_pressed = true;
  EXPECT_EQ(sc.step(in).state, AidState::kManual);
}

TEST(SharedControl, JoystickTakesControlBackInTheSamePeriod) {
  SharedControl sc = traversing();
  auto in = healthy(0.02);
  in.joystick_x = 0.3;  // past the 0.2 threshold
  const auto out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kManual);
  EXPECT_EQ(out.reason, StopCause::kUserOverride);
  EXPECT_LT(out.command.w_rps, 0.0);  // already the user's command (right = negative yaw rate)
  EXPECT_DOUBLE_EQ(out.command.v_mps, 0.0);
}

TEST(SharedControl, SmallJoystickNoiseDoesNotOverride) {
  SharedControl sc = traversing();
  auto in = healthy(0.02);
  in.joystick_x = 0.1;
  EXPECT_EQ(sc.step(in).state, AidState::kTraversing);
}

TEST(SharedControl, EveryStopCause) {
  struct Case {
    const char* what;
    void (*apply)(SharedControlInputs&);
    StopCause expected;
  };
  const Case cases[] = {
      {"door lost", [](SharedControlInputs& in) { in.door_lost = true; }, StopCause::kDoorLost},
      {"blocked", [](SharedControlInputs& in) { in.plan_valid = false; }, StopCause::kPathBlocked},
      {"sensors stale", [](SharedControlInputs& in) { in.sensors_stamp_s = in.t_s - 0.5; }, StopCause::kSensorsStale},
      {"encoders stale", [](SharedControlInputs& in) { in.encoders_stamp_s = in.t_s - 0.2; }, StopCause::kEncodersStale},
      {"fault", [](SharedControlInputs& in) { in.fault = true; }, StopCause::kFault},
  };
  for (const Case& c : cases) {
    SharedControl sc = traversing();
    auto in = healthy(0.02);
    c.apply(in);
    const auto out = sc.step(in);
    EXPECT_EQ(out.state, AidState::kStopped) << c.what;
    EXPECT_EQ(out.reason, c.expected) << c.what;
    EXPECT_FALSE(out.drive) << c.what;
    EXPECT_DOUBLE_EQ(out.command.v_mps, 0.0) << c.what;
  }
}

TEST(SharedControl, AfterAStopTheButtonResumesAndTheJoystickTakesOver) {
  SharedControl sc = traversing();
  auto in = healthy(0.02);
  in.plan_valid = false;
  ASSERT_EQ(sc.step(in).state, AidState::kStopped);
  auto out = sc.step(healthy(0.03));
  EXPECT_EQ(out.state, AidState::kStopped);  // does not restart by itself
  EXPECT_TRUE(out.door_icon);                // but offers the door again
  in = healthy(0.04);
  in.traverse_pressed = true;
  EXPECT_EQ(sc.step(in).state, AidState::kTraversing);
  in = healthy(0.05);
  in.plan_valid = false;
  ASSERT_EQ(sc.step(in).state, AidState::kStopped);
  in = healthy(0.06);
  in.joystick_y = 0.6;
  out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kDoorAvailable);  // the user drives; the door is still offered
  EXPECT_GT(out.command.v_mps, 0.0);
}

TEST(SharedControl, StaleEncodersStopManualDrivingToo) {
  SharedControl sc;
  auto in = healthy(0.0);
  in.joystick_y = 1.0;
  in.encoders_stamp_s = -1.0;
  const auto out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kStopped);
  EXPECT_EQ(out.reason, StopCause::kEncodersStale);
  EXPECT_FALSE(out.drive);
  // Encoders back: manual again, but the held joystick must be released first.
  in = healthy(0.01);
  in.joystick_y = 1.0;
  auto back = sc.step(in);
  EXPECT_EQ(back.state, AidState::kDoorAvailable);
  EXPECT_DOUBLE_EQ(back.command.v_mps, 0.0);
  in.joystick_y = 0.0;
  sc.step(in);
  in.joystick_y = 1.0;
  back = sc.step(in);
  EXPECT_GT(back.command.v_mps, 0.0);
}

TEST(SharedControl, HeadArrayTapStartsAndAnyPadStops) {
  SharedControl sc;
  auto in = healthy(0.0);
  in.head_array_mode = true;
  in.pad_back = true;
  auto out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kDoorAvailable);
  EXPECT_GT(out.command.v_mps, 0.0);  // the back pad drives forward
  in = healthy(0.1);
  in.head_array_mode = true;
  in.head_array_tapped = true;
  out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kTraversing);
  in = healthy(0.2);
  in.head_array_mode = true;
  in.joystick_x = 1.0;  // a head-array user has no joystick: ignored
  EXPECT_EQ(sc.step(in).state, AidState::kTraversing);
  in.head_array_pressed = true;
  in.pad_left = true;
  out = sc.step(in);
  EXPECT_EQ(out.state, AidState::kManual);
  EXPECT_EQ(out.reason, StopCause::kUserOverride);
}

TEST(SharedControl, ManualJoystickMapping) {
  SharedControl sc;
  auto in = healthy(0.0);
  in.door_available = false;
  in.joystick_y = 1.0;
  in.joystick_x = -1.0;
  auto out = sc.step(in);
  EXPECT_NEAR(out.command.v_mps, SharedControlParams{}.manual_max_mps, 1e-12);
  EXPECT_NEAR(out.command.w_rps, SharedControlParams{}.manual_max_rps, 1e-12);  // left = positive yaw rate
  in.joystick_y = 0.05;  // inside the deadband
  in.joystick_x = 0.0;
  out = sc.step(in);
  EXPECT_DOUBLE_EQ(out.command.v_mps, 0.0);
  in.joystick_y = 1.0;
  in.joystick_stamp_s = -1.0;  // stale joystick: centred
  out = sc.step(in);
  EXPECT_DOUBLE_EQ(out.command.v_mps, 0.0);
}

}  // namespace
}  // namespace copilot
