#pragma once
// The one source of world geometry: every static part of a scenario as a box
// or an upright cylinder with a material. Bullet's collision shapes and the
// depth renderer's meshes are both built from this list.

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "stack/core/polygon.h"
#include "worlds/scenario.h"

namespace copilot::worlds {

struct Part {
  enum class Shape { kBox, kCylinder };
  std::string name;  // "wall_left", "door_leaf_0", "clutter_2_leg_1", ...
  Shape shape{Shape::kBox};
  Eigen::Vector3d size_m{Eigen::Vector3d::Zero()};  // box: full extents; cylinder: (radius, radius, height)
  Eigen::Isometry3d T_world_part{Eigen::Isometry3d::Identity()};  // the part's centre
  Material material{Material::kMatte};
  bool is_floor{false};

  // The part's outline on the ground (a rectangle or a 24-gon).
  Polygon2 footprint() const;
  double bottom_z_m() const { return T_world_part.translation().z() - 0.5 * size_m.z(); }
  double top_z_m() const { return T_world_part.translation().z() + 0.5 * size_m.z(); }
};

struct WorldGeometry {
  std::vector<Part> parts;   // floor first
  Polygon2 clear_opening;    // doorway layout: the passable opening through the wall (x from 0 to thickness)
  AxisBox2 bounds;           // of every part but the floor
};

// Builds the static world of a scenario (pedestrians are not parts: see pedestrian_position).
WorldGeometry build_world(const Scenario& s);

// Where a pedestrian stands at time t on its schedule: at the first waypoint
// until start_time_s, then walking the path at speed_mps, then standing at its
// end. (In a closed-loop run pedestrians also wait for the chair: PhysicsWorld.)
Eigen::Vector2d pedestrian_position(const Pedestrian& p, double t_s);
// The point walked_m along the path from its first waypoint (its end beyond).
Eigen::Vector2d pedestrian_position_along(const Pedestrian& p, double walked_m);

}  // namespace copilot::worlds
