#pragma once
// Wheel odometry from ENCODERS readings (differential-drive kinematics): the
// chair's pose in the odometry frame, its body velocity and each wheel's speed.

#include <cstdint>
#include <optional>

#include "stack/core/pose.h"

namespace copilot {

struct OdometryParams {
  double metres_per_tick{0.0};     // wheel travel per encoder tick (ChairModel::metres_per_tick())
  double wheel_separation_m{0.0};  // between the drive wheels' contact points
  double speed_filter_s{0.03};     // time constant of the first-order filter on wheel speeds
  double max_gap_s{0.5};           // readings farther apart than this restart the speed estimate
};

struct WheelSpeeds {
  double left_mps{0.0};
  double right_mps{0.0};
};

// Integrates cumulative (24-bit wrapped) tick readings. The first reading only
// sets the reference; each later one moves the pose by the arc the wheels drove.
class DiffDriveOdometry {
 public:
  explicit DiffDriveOdometry(OdometryParams params);

  // One ENCODERS reading taken at t_s (monotonic). Readings with t_s not after
  // the previous one are ignored (returns false).
  bool update(std::int32_t left_ticks, std::int32_t right_ticks, double t_s);
  void reset(const Transform2<frame::Odom, frame::Vehicle>& pose = {});

  const Transform2<frame::Odom, frame::Vehicle>& pose() const { return pose_; }
  const WheelSpeeds& wheel_speeds() const { return speeds_; }
  double speed_mps() const { return 0.5 * (speeds_.left_mps + speeds_.right_mps); }
  double yaw_rate_rps() const { return (speeds_.right_mps - speeds_.left_mps) / params_.wheel_separation_m; }
  double distance_m() const { return distance_m_; }  // path length driven (centre of the axle)
  std::optional<double> last_stamp_s() const { return last_t_s_; }
  const OdometryParams& params() const { return params_; }

 private:
  OdometryParams params_;
  Transform2<frame::Odom, frame::Vehicle> pose_;
  WheelSpeeds speeds_;
  std::int32_t last_left_{0}, last_right_{0};
  std::optional<double> last_t_s_;
  double distance_m_{0.0};
};

}  // namespace copilot
