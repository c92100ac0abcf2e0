#include "stack/mapping/odometry.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace copilot {
namespace {

constexpr double kMetresPerTick = 0.0002;
constexpr double kSeparation = 0.56;

OdometryParams params() { return {kMetresPerTick, kSeparation, 0.03, 0.5}; }

// Ticks for a wheel that has driven d metres, wrapped to 24 bits as on the wire.
std::int32_t ticks(double d) {
  std::int64_t t = std::llround(d / kMetresPerTick) % (std::int64_t{1} << 24);
  if (t >= (std::int64_t{1} << 23)) t -= std::int64_t{1} << 24;
  if (t < -(std::int64_t{1} << 23)) t += std::int64_t{1} << 24;
  return static_cast<std::int32_t>(t);
}

TEST(Odometry, StraightLineAtConstantSpeed) {
  DiffDriveOdometry odo(params());
  for (int i = 0; i <= 200; ++i) odo.update(ticks(0.005 * i), ticks(0.005 * i), 0.01 * i);  // 0.5 m/s for 2 s
  EXPECT_NEAR(odo.pose().x(), 1.0, 1e-3);
  EXPECT_NEAR(odo.pose().y(), 0.0, 1e-9);
  EXPECT_NEAR(odo.pose().yaw_rad, 0.0, 1e-9);
  EXPECT_NEAR(odo.speed_mps(), 0.5, 1e-3);
  EXPECT_NEAR(odo.yaw_rate_rps(), 0.0, 1e-6);
  EXPECT_NEAR(odo.distance_m(), 1.0, 1e-3);
}

TEST(Odometry, ArcOfKnownRadiusClosesTheCircle) {
  // Wheels at different speeds: radius R = b/2 (vr + vl) / (vr - vl).
  const double vl = 0.3, vr = 0.5, R = 0.5 * kSeparation * (vr + vl) / (vr - vl);
  const double w = (vr - vl) / kSeparation;
  const double period = 2.0 * std::numbers::pi / w;
  DiffDriveOdometry odo(params());
  const int n = static_cast<int>(std::ceil(period / 0.01));
  double half_x = 0, half_y = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = period * i / n;
    odo.update(ticks(vl * t), ticks(vr * t), t);
    if (i == n / 2) {
      half_x = odo.pose().x();
      half_y = odo.pose().y();
    }
  }
  EXPECT_NEAR(half_x, 0.0, 2e-3);        // half way round: opposite side of the circle
  EXPECT_NEAR(half_y, 2.0 * R, 2e-3);
  EXPECT_NEAR(odo.pose().x(), 0.0, 2e-3);  // and back at the start
  EXPECT_NEAR(odo.pose().y(), 0.0, 2e-3);
  EXPECT_NEAR(odo.yaw_rate_rps(), w, 1e-3);
}

TEST(Odometry, TickWrapAndRepeatedStamps) {
  DiffDriveOdometry odo(params());
  // Start just below the 24-bit wrap: +2^23 - 10 ticks, then 20 ticks forward crosses it.
  const std::int32_t near_wrap = (1 << 23) - 10;
  odo.update(near_wrap, near_wrap, 0.0);
  const std::int32_t after = -(1 << 23) + 10;
  EXPECT_TRUE(odo.update(after, after, 0.01));
  EXPECT_NEAR(odo.pose().x(), 20 * kMetresPerTick, 1e-12);
  EXPECT_FALSE(odo.update(after + 100, after + 100, 0.01));  // same stamp: ignored
  EXPECT_FALSE(odo.update(after + 100, after + 100, 0.005)); // older: ignored
  EXPECT_NEAR(odo.pose().x(), 20 * kMetresPerTick, 1e-12);
}

TEST(Odometry, SpinInPlace) {
  DiffDriveOdometry odo(params());
  // Left back, right forward by a quarter turn's arc.
  const double arc = 0.25 * std::numbers::pi * kSeparation / 2.0;
  for (int i = 0; i <= 100; ++i) odo.update(ticks(-arc * i / 100), ticks(arc * i / 100), 0.01 * i);
  EXPECT_NEAR(odo.pose().yaw_rad, 0.25 * std::numbers::pi, 2e-3);
  EXPECT_NEAR(odo.pose().translation_m.norm(), 0.0, 1e-3);
}

}  // namespace
}  // namespace copilot
