#include "stack/perception/door_tracker.h"

#include <cmath>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, DoorTrackerParams& p) {
  r.field("gate_m", p.gate_m);
  r.field("gate_yaw_rad", p.gate_yaw_rad);
  r.field("gate_width_m", p.gate_width_m);
  r.field("min_hits", p.min_hits);
  r.field("max_misses", p.max_misses);
  r.field("gain", p.gain);
  r.ensure(p.gate_m > 0.0 && p.gate_yaw_rad > 0.0 && p.gate_width_m > 0.0, "gate_m",
           "gate_m, gate_yaw_rad and gate_width_m must be positive");
  r.ensure(p.min_hits >= 1, "min_hits", "must be at least 1");
  r.ensure(p.max_misses >= 1, "max_misses", "must be at least 1");
  r.ensure(p.gain > 0.0 && p.gain <= 1.0, "gain", "must be in (0, 1]");
}

void DoorTracker::update(const Transform2<frame::Odom, frame::Vehicle>& T, const std::optional<DoorDetection>& door) {
  if (!door) {
    if (track_ && ++track_->misses > params_.max_misses) track_.reset();
    return;
  }
  const Eigen::Vector2d centre = T * door->centre_m;
  const double yaw = wrap_angle(door->yaw_rad + T.yaw_rad);
  const auto start_track = [&] { track_ = TrackedDoor{next_id_++, centre, yaw, door->width_m, 1, 0, params_.min_hits <= 1}; };
  const bool same = track_ && (centre - track_->centre_odom_m).norm() < params_.gate_m &&
                    std::abs(wrap_angle(yaw - track_->yaw_odom_rad)) < params_.gate_yaw_rad;
  if (!same) {
    if (track_ && track_->available) {
      // Another door while tracking an offered one: keep the offered door, count a miss.
      if (++track_->misses > params_.max_misses) track_.reset();
      return;
    }
    start_track();
    return;
  }
  TrackedDoor& t = *track_;
  if (std::abs(door->width_m - t.width_m) > params_.gate_width_m) {
    if (t.available) {
      t.misses = 0;  // the door is still there; this detection's pose is not trusted
    } else {
      start_track();
    }
    return;
  }
  const double g = params_.gain;
  t.centre_odom_m += g * (centre - t.centre_odom_m);
  t.yaw_odom_rad = wrap_angle(t.yaw_odom_rad + g * wrap_angle(yaw - t.yaw_odom_rad));
  t.width_m += g * (door->width_m - t.width_m);
  ++t.hits;
  t.misses = 0;
  t.available = t.available || t.hits >= params_.min_hits;
}

}  // namespace copilot
