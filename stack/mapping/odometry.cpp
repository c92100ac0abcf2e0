#include "stack/mapping/odometry.h"

#include <cassert>
#include <cmath>

namespace copilot {
namespace {

// The signed difference of two 24-bit wrapped readings (same as bus::tick_delta,
// kept here so mapping does not depend on the bus layer).
std::int32_t wrapped_delta(std::int32_t prev, std::int32_t cur) {
  constexpr std::int64_t kRange = std::int64_t{1} << 24;
  std::int64_t d = (static_cast<std::int64_t>(cur) - prev) % kRange;
  if (d >= kRange / 2) d -= kRange;
  if (d < -kRange / 2) d += kRange;
  return static_cast<std::int32_t>(d);
}

}  // namespace

DiffDriveOdometry::DiffDriveOdometry(OdometryParams params) : params_(params) {
  assert(params_.metres_per_tick > 0.0 && params_.wheel_separation_m > 0.0);
}

void DiffDriveOdometry::reset(const Transform2<frame::Odom, frame::Vehicle>& pose) {
  pose_ = pose;
  speeds_ = {};
  last_t_s_.reset();
  distance_m_ = 0.0;
}

bool DiffDriveOdometry::update(std::int32_t left_ticks, std::int32_t right_ticks, double t_s) {
  if (!last_t_s_) {
    last_left_ = left_ticks;
    last_right_ = right_ticks;
    last_t_s_ = t_s;
    return true;
  }
  const double dt = t_s - *last_t_s_;
  if (!(dt > 0.0)) return false;
  const double dl = params_.metres_per_tick * wrapped_delta(last_left_, left_ticks);
  const double dr = params_.metres_per_tick * wrapped_delta(last_right_, right_ticks);
  last_left_ = left_ticks;
  last_right_ = right_ticks;
  last_t_s_ = t_s;

  // Exact arc integration: the chair moves ds along an arc turning by dtheta.
  const double ds = 0.5 * (dl + dr);
  const double dtheta = (dr - dl) / params_.wheel_separation_m;
  const double mid = pose_.yaw_rad + 0.5 * dtheta;
  const double chord = std::abs(dtheta) < 1e-9 ? ds : ds * std::sin(0.5 * dtheta) / (0.5 * dtheta);
  pose_.translation_m += chord * Eigen::Vector2d(std::cos(mid), std::sin(mid));
  pose_.yaw_rad = wrap_angle(pose_.yaw_rad + dtheta);
  distance_m_ += std::abs(ds);

  if (dt > params_.max_gap_s) {
    speeds_ = {};
    return true;
  }
  const double a = params_.speed_filter_s > 0.0 ? 1.0 - std::exp(-dt / params_.speed_filter_s) : 1.0;
  speeds_.left_mps += a * (dl / dt - speeds_.left_mps);
  speeds_.right_mps += a * (dr / dt - speeds_.right_mps);
  return true;
}

}  // namespace copilot
