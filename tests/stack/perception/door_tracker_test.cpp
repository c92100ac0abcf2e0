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
