#include "stack/core/pose.h"

#include <gtest/gtest.h>

#include <numbers>

namespace copilot {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(2.5 * kPi), 0.5 * kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.25 * kPi), -0.25 * kPi, 1e-12);
}

TEST(Transform2, MapsPointsAndComposes) {
  const Transform2<frame::Odom, frame::Vehicle> T_odom_vehicle(1.0, 2.0, kPi / 2);
  const Transform2<frame::Vehicle, frame::Sensor> T_vehicle_sensor(0.5, 0.0, 0.0);
  const Eigen::Vector2d p_sensor(1.0, 0.0);
  // Point 1.5 m ahead of the vehicle, vehicle facing +y in odom at (1, 2).
  const Eigen::Vector2d p_odom = (T_odom_vehicle * T_vehicle_sensor) * p_sensor;
  EXPECT_NEAR(p_odom.x(), 1.0, 1e-12);
  EXPECT_NEAR(p_odom.y(), 3.5, 1e-12);
  EXPECT_TRUE(p_odom.isApprox(T_odom_vehicle * (T_vehicle_sensor * p_sensor)));
}

TEST(Transform2, InverseUndoes) {
  const Transform2<frame::Odom, frame::Vehicle> T(0.3, -1.2, 2.9);
  const auto I = T * T.inverse();
  EXPECT_NEAR(I.x(), 0.0, 1e-12);
  EXPECT_NEAR(I.y(), 0.0, 1e-12);
  EXPECT_NEAR(I.yaw_rad, 0.0, 1e-12);
  const Eigen::Vector2d p(4.0, -5.0);
  EXPECT_TRUE((T.inverse() * (T * p)).isApprox(p));
}

template <class A, class B>
concept Composable = requires(A a, B b) { a * b; };

TEST(Transform, CompositionOnlyCompilesWhenInnerFramesAgree) {
  using T_odom_vehicle = Transform3<frame::Odom, frame::Vehicle>;
  using T_vehicle_sensor = Transform3<frame::Vehicle, frame::Sensor>;
  using T_odom_sensor = Transform3<frame::Odom, frame::Sensor>;
  static_assert(Composable<T_odom_vehicle, T_vehicle_sensor>);
  static_assert(!Composable<T_vehicle_sensor, T_odom_vehicle>);
  static_assert(std::is_same_v<decltype(T_odom_vehicle{} * T_vehicle_sensor{}), T_odom_sensor>);
  static_assert(std::is_same_v<decltype(T_vehicle_sensor{}.inverse()), Transform3<frame::Sensor, frame::Vehicle>>);
  static_assert(!Composable<Transform2<frame::Odom, frame::Vehicle>, Transform2<frame::Odom, frame::Vehicle>>);
  SUCCEED();
}

TEST(Transform3, MapsComposesAndInverts) {
  const Transform3<frame::Vehicle, frame::Sensor> T_vehicle_sensor(rotation_from_rpy(0.0, 0.0, kPi / 2),
                                                                    Eigen::Vector3d(0.3, 0.2, 0.8));
  const Eigen::Vector3d p_sensor(1.0, 0.0, 0.0);
  const Eigen::Vector3d p_vehicle = T_vehicle_sensor * p_sensor;
  EXPECT_TRUE(p_vehicle.isApprox(Eigen::Vector3d(0.3, 1.2, 0.8)));
  EXPECT_TRUE((T_vehicle_sensor.inverse() * p_vehicle).isApprox(p_sensor));
  const auto planar = T_vehicle_sensor.planar();
  EXPECT_NEAR(planar.yaw_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(planar.x(), 0.3, 1e-12);
  const auto lifted = lift(planar);
  EXPECT_TRUE((lifted * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(0.3, 1.2, 0.0)));
}

TEST(Rpy, RoundTripsAndFollowsUrdfConvention) {
  const Eigen::Vector3d rpy(0.3, -0.4, 2.0);
  const Eigen::Matrix3d r = rotation_from_rpy(rpy.x(), rpy.y(), rpy.z());
  EXPECT_TRUE(rpy_from_rotation(r).isApprox(rpy, 1e-12));
  // URDF: fixed-axis roll about x first, then pitch about y, then yaw about z.
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                                   Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                   Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(r.isApprox(expected, 1e-12));
  // A positive pitch turns the x axis towards the ground.
  EXPECT_LT((rotation_from_rpy(0.0, 0.2, 0.0) * Eigen::Vector3d::UnitX()).z(), 0.0);
}

}  // namespace
}  // namespace copilot
