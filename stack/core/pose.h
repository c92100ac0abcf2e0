#pragma once
// Pose types over Eigen: planar (x, y, yaw) and spatial (rotation + translation),
// tagged with the frames they map between (see frames.h).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

#include "stack/core/frames.h"

namespace copilot {

// Wraps an angle to (-pi, pi].
inline double wrap_angle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

// A planar rigid transform T_to_from: p_to = R(yaw) p_from + t.
template <class To, class From>
struct Transform2 {
  Eigen::Vector2d translation_m{Eigen::Vector2d::Zero()};
  double yaw_rad{0.0};

  Transform2() = default;
  Transform2(double x_m, double y_m, double yaw) : translation_m(x_m, y_m), yaw_rad(yaw) {}
  Transform2(const Eigen::Vector2d& t, double yaw) : translation_m(t), yaw_rad(yaw) {}

  static Transform2 identity() { return {}; }

  double x() const { return translation_m.x(); }
  double y() const { return translation_m.y(); }
  Eigen::Matrix2d rotation() const { return Eigen::Rotation2Dd(yaw_rad).toRotationMatrix(); }

  // Maps a point given in From to To.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p_from) const {
    return rotation() * p_from + translation_m;
  }
  // Rotates a direction given in From into To (no translation).
  Eigen::Vector2d rotate(const Eigen::Vector2d& v_from) const { return rotation() * v_from; }

  template <class Inner>
  Transform2<To, Inner> operator*(const Transform2<From, Inner>& rhs) const {
    return {rotation() * rhs.translation_m + translation_m, wrap_angle(yaw_rad + rhs.yaw_rad)};
  }

  Transform2<From, To> inverse() const {
    const Eigen::Matrix2d r_t = rotation().transpose();
    return {-(r_t * translation_m), wrap_angle(-yaw_rad)};
  }
};

// A spatial rigid transform T_to_from over Eigen::Isometry3d.
template <class To, class From>
struct Transform3 {
  Eigen::Isometry3d iso{Eigen::Isometry3d::Identity()};

  Transform3() = default;
  explicit Transform3(const Eigen::Isometry3d& m) : iso(m) {}
  Transform3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_m) {
    iso.linear() = rotation;
    iso.translation() = translation_m;
  }

  static Transform3 identity() { return {}; }

  Eigen::Matrix3d rotation() const { return iso.linear(); }
  Eigen::Vector3d translation() const { return iso.translation(); }

  Eigen::Vector3d operator*(const Eigen::Vector3d& p_from) const { return iso * p_from; }
  Eigen::Vector3d rotate(const Eigen::Vector3d& v_from) const { return iso.linear() * v_from; }

  template <class Inner>
  Transform3<To, Inner> operator*(const Transform3<From, Inner>& rhs) const {
    return Transform3<To, Inner>(iso * rhs.iso);
  }

  Transform3<From, To> inverse() const { return Transform3<From, To>(iso.inverse(Eigen::Isometry)); }

  // The planar part: translation (x, y) and the yaw of the x axis about z.
  Transform2<To, From> planar() const {
    const Eigen::Vector3d x_axis = iso.linear().col(0);
    return {iso.translation().head<2>(), std::atan2(x_axis.y(), x_axis.x())};
  }
};

// Lifts a planar transform to 3D (rotation about z, zero height).
template <class To, class From>
Transform3<To, From> lift(const Transform2<To, From>& t) {
  return Transform3<To, From>(Eigen::AngleAxisd(t.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                              Eigen::Vector3d(t.x(), t.y(), 0.0));
}

// Rotation from URDF-style fixed-axis roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(double roll_rad, double pitch_rad, double yaw_rad);
// The inverse of rotation_from_rpy, returning (roll, pitch, yaw).
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& r);

// The rotation of an optical frame (z forward, x right, y down) looking along a
// body frame's +x (x forward, y left, z up): optical z -> x, x -> -y, y -> -z.
inline Eigen::Matrix3d rotation_body_optical() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

// The poses the stack uses most, named for what they map.
using Pose2Odom = Transform2<frame::Odom, frame::Vehicle>;             // T_odom_vehicle
using SensorMountTransform = Transform3<frame::Vehicle, frame::Sensor>;  // T_vehicle_sensor

}  // namespace copilot
