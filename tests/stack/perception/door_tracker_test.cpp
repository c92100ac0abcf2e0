#include "stack/perception/door_tracker.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "stack/core/rng.h"

namespace copilot {
namespace {

// A door 2 m ahead of the odometry origin, facing +x, seen from vehicle pose T.
DoorDetection seen_from(const Transform2<frame::Odom, frame::Vehicle>& T, const Eigen::Vector2d& door_odom,
                        double noise_m, Rng& rng) {
  std::normal_distribution<double> n(0.0, noise_m);
  DoorDetection d;
  d.centre_m = T.inverse() * door_odom + Eigen::Vector2d(n(rng), n(rng));
  d.yaw_rad = wrap_angle(-T.yaw_rad + 0.2 * n(rng));
  d.normal = {std::cos(d.yaw_rad), std::sin(d.yaw_rad)};
  d.width_m = 0.9 + n(rng);
  return d;
}

TEST(DoorTracker, AvailableOnlyAfterConsistentDetectionsWhileTheChairMoves) {
  DoorTracker tracker;
  const int n = DoorTrackerParams{}.min_hits;
  Rng rng = rng_for(1, "tracker");
  const Eigen::Vector2d door(2.0, 0.0);
  for (int k = 0; k < n + 6; ++k) {
    const Transform2<frame::Odom, frame::Vehicle> T(0.05 * k, 0.01 * k, 0.015 * k);  // driving towards it, turning
    tracker.update(T, seen_from(T, door, 0.01, rng));
    ASSERT_TRUE(tracker.track().has_value());
    EXPECT_EQ(tracker.available(), k + 1 >= n) << "frame " << k;
    EXPECT_EQ(tracker.track()->id, 1u) << "the same door throughout";
  }
  EXPECT_NEAR(tracker.track()->centre_odom_m.x(), 2.0, 0.02);
  EXPECT_NEAR(tracker.track()->centre_odom_m.y(), 0.0, 0.02);
  EXPECT_NEAR(tracker.track()->yaw_odom_rad, 0.0, 0.02);
  EXPECT_NEAR(tracker.track()->width_m, 0.9, 0.02);
}

TEST(DoorTracker, OneOffDetectionsAreNotOfferedAndOutliersDoNotMoveAnOfferedDoor) {
  DoorTracker tracker;
  Rng rng = rng_for(2, "tracker");
  const Transform2<frame::Odom, frame::Vehicle> T;
  // A different "door" every frame: never available.
  for (int k = 0; k < 6; ++k) {
    tracker.update(T, seen_from(T, Eigen::Vector2d(2.0, 0.5 * k), 0.0, rng));
    EXPECT_FALSE(tracker.available());
  }
  tracker.reset();
  for (int k = 0; k < DoorTrackerParams{}.min_hits + 1; ++k) tracker.update(T, seen_from(T, {2.0, 0.0}, 0.005, rng));
  ASSERT_TRUE(tracker.available());
  tracker.update(T, seen_from(T, {3.5, 1.0}, 0.0, rng));  // an outlier far away
  EXPECT_TRUE(tracker.available());
  EXPECT_NEAR(tracker.track()->centre_odom_m.x(), 2.0, 0.02);
  EXPECT_EQ(tracker.track()->misses, 1);
}

// paper_00143: close to a door whose leaf is swung towards the chair (and returns nothing at a
// grazing angle), the opening runs on past the hidden jamb to the wall beyond the leaf: a
// detection 0.47 m too wide, its centre 0.24 m over. It must not pull the offered door along.
TEST(DoorTracker, ADetectionOfAnotherWidthDoesNotMoveAnOfferedDoor) {
  DoorTracker tracker;
  Rng rng = rng_for(4, "tracker");
  const Transform2<frame::Odom, frame::Vehicle> T;
  // Before the door is offered, a detection of another width starts the track afresh.
  tracker.update(T, seen_from(T, {2.0, 0.0}, 0.0, rng));
  DoorDetection wide = seen_from(T, {2.0, -0.24}, 0.0, rng);
  wide.width_m = 1.37;
  tracker.update(T, wide);
  ASSERT_TRUE(tracker.track().has_value());
  EXPECT_EQ(tracker.track()->id, 2u);
  EXPECT_EQ(tracker.track()->hits, 1);
  EXPECT_NEAR(tracker.track()->width_m, 1.37, 1e-9);

  tracker.reset();
  for (int k = 0; k < DoorTrackerParams{}.min_hits; ++k) tracker.update(T, seen_from(T, {2.0, 0.0}, 0.005, rng));
  ASSERT_TRUE(tracker.available());
  const TrackedDoor before = *tracker.track();
  tracker.update(T, std::nullopt);
  for (int k = 0; k < 3 * DoorTrackerParams{}.max_misses; ++k) tracker.update(T, wide);
  ASSERT_TRUE(tracker.available()) << "the door is still seen: the track lives on";
  EXPECT_EQ(tracker.track()->id, before.id);
  EXPECT_EQ(tracker.track()->misses, 0);
  EXPECT_EQ(tracker.track()->width_m, before.width_m);
  EXPECT_EQ(tracker.track()->centre_odom_m, before.centre_odom_m);
  // A detection of its own width still refines it.
  DoorDetection good = seen_from(T, {2.0, 0.05}, 0.0, rng);
  good.width_m = before.width_m + 0.05;
  tracker.update(T, good);
  EXPECT_GT(tracker.track()->width_m, before.width_m);
  EXPECT_GT(tracker.track()->centre_odom_m.y(), before.centre_odom_m.y());
}

TEST(DoorTracker, ALostDoorIsDroppedAfterMaxMisses) {
  DoorTrackerParams p;
  p.max_misses = 3;
  p.min_hits = 3;
  DoorTracker tracker(p);
  Rng rng = rng_for(3, "tracker");
  const Transform2<frame::Odom, frame::Vehicle> T;
  for (int k = 0; k < 3; ++k) tracker.update(T, seen_from(T, {2.0, 0.0}, 0.0, rng));
  ASSERT_TRUE(tracker.available());
  for (int k = 0; k < 3; ++k) {
    tracker.update(T, std::nullopt);
    EXPECT_TRUE(tracker.track().has_value());
  }
  tracker.update(T, std::nullopt);
  EXPECT_FALSE(tracker.track().has_value());
  EXPECT_FALSE(tracker.available());
}

}  // namespace
}  // namespace copilot
