#pragma once
// The global path (CoPilot §5.2): a straight run down the door's centreline,
// from behind the chair's current position along the door normal to the goal G
// one chair length past the sill. Rebuilt whenever the door tracker refines the door.

#include <vector>

#include <Eigen/Core>

#include "stack/core/pose.h"

namespace copilot {

class ParamReader;

struct DoorPathParams {
  double goal_past_sill_m{0.99};  // G: this far past the door line along the normal (one chair length) ...
  double min_goal_past_sill_m{0.75}; // ... or, where the footprint would not fit there (a corridor beyond), less, to this
  double min_approach_m{1.0};     // the path starts at least this far before the door line
  double spacing_m{0.05};         // between the polyline's points (for drawing and logs)
};
void load(ParamReader& r, DoorPathParams& p);

struct DoorPath {
  Eigen::Vector2d centre_m{Eigen::Vector2d::Zero()};  // door centre on the sill line, odom frame
  Eigen::Vector2d normal{Eigen::Vector2d::UnitX()};   // through the door, away from the approach side
  double width_m{0.0};
  Eigen::Vector2d start_m{Eigen::Vector2d::Zero()};
  Eigen::Vector2d goal_m{Eigen::Vector2d::Zero()};
  std::vector<Eigen::Vector2d> points;               // start .. goal

  double yaw_rad() const;
  // Signed distance of p left of the centreline (looking along the normal).
  double lateral_m(const Eigen::Vector2d& p) const;
  // Distance still to go along the normal from p to G (negative past G).
  double remaining_m(const Eigen::Vector2d& p) const;
  // How far p is past the door line (negative before it).
  double past_sill_m(const Eigen::Vector2d& p) const;
};

// The centreline path for a door (odometry frame) seen from the chair at p_chair.
DoorPath make_door_path(const Eigen::Vector2d& centre_odom, double door_yaw_odom_rad, double width_m,
                        const Eigen::Vector2d& p_chair_odom, const DoorPathParams& params);

}  // namespace copilot
