#pragma once
// The door tracker: associates per-frame door detections in the odometry
// frame, filters the door's pose, and declares it available only after
// consistent detections (CoPilot §4.3.3: a door is offered to the user once it
// has been seen consistently, not on one frame).

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "stack/core/pose.h"
#include "stack/perception/door_validation.h"

namespace copilot {

class ParamReader;

struct DoorTrackerParams {
  double gate_m{0.25};          // a detection within this of the track's centre is the same door ...
  double gate_yaw_rad{0.26};    // ... and within this of its yaw (15 deg)
  // ... and within this of its width. A door's width does not change: a detection that differs
  // by more (a jamb lost behind a leaf that returns nothing, the opening run on to the wall
  // beyond it) keeps an offered door's track alive but does not move it; before the door is
  // offered it starts the track afresh.
  double gate_width_m{0.15};
  int min_hits{8};              // detections (no 10 misses in a row between them) before the door is available
  int max_misses{10};           // frames without a detection before the track is dropped
  double gain{0.3};             // weight of a new detection in the filtered pose (0..1]
};
void load(ParamReader& r, DoorTrackerParams& p);

struct TrackedDoor {
  std::uint32_t id{0};
  Eigen::Vector2d centre_odom_m{Eigen::Vector2d::Zero()};
  double yaw_odom_rad{0.0};  // of the door normal
  double width_m{0.0};
  int hits{0};
  int misses{0};
  bool available{false};
};

class DoorTracker {
 public:
  explicit DoorTracker(DoorTrackerParams params = {}) : params_(params) {}

  // One frame: the chair's odometry pose and this frame's door (or none).
  void update(const Transform2<frame::Odom, frame::Vehicle>& T_odom_vehicle, const std::optional<DoorDetection>& door);
  // Forget the track (e.g. after a traversal).
  void reset() { track_.reset(); }

  const std::optional<TrackedDoor>& track() const { return track_; }
  bool available() const { return track_ && track_->available; }

 private:
  DoorTrackerParams params_;
  std::optional<TrackedDoor> track_;
  std::uint32_t next_id_{1};
};

}  // namespace copilot
