#include "stack/planning/door_path.h"

#include <algorithm>
#include <cmath>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, DoorPathParams& p) {
  r.field("goal_past_sill_m", p.goal_past_sill_m);
  r.field("min_goal_past_sill_m", p.min_goal_past_sill_m);
  r.ensure(p.min_goal_past_sill_m > 0.0 && p.min_goal_past_sill_m <= p.goal_past_sill_m, "min_goal_past_sill_m",
           "must be in (0, goal_past_sill_m]");
  r.field("min_approach_m", p.min_approach_m);
  r.field("spacing_m", p.spacing_m);
  r.ensure(p.goal_past_sill_m > 0.0, "goal_past_sill_m", "must be positive");
  r.ensure(p.min_approach_m >= 0.0, "min_approach_m", "must not be negative");
  r.ensure(p.spacing_m > 0.0, "spacing_m", "must be positive");
}

double DoorPath::yaw_rad() const { return std::atan2(normal.y(), normal.x()); }
double DoorPath::lateral_m(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d left(-normal.y(), normal.x());
  return (p - centre_m).dot(left);
}
double DoorPath::remaining_m(const Eigen::Vector2d& p) const { return (goal_m - p).dot(normal); }
double DoorPath::past_sill_m(const Eigen::Vector2d& p) const { return (p - centre_m).dot(normal); }

DoorPath make_door_path(const Eigen::Vector2d& centre, double yaw, double width_m, const Eigen::Vector2d& p_chair,
                        const DoorPathParams& params) {
  DoorPath path;
  path.centre_m = centre;
  path.normal = Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  path.width_m = width_m;
  const double before = std::max(params.min_approach_m, -path.past_sill_m(p_chair) + 0.5);
  path.start_m = centre - before * path.normal;
  path.goal_m = centre + params.goal_past_sill_m * path.normal;
  const double length = before + params.goal_past_sill_m;
  const int n = std::max(1, static_cast<int>(std::ceil(length / params.spacing_m)));
  path.points.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) path.points.push_back(path.start_m + (length * i / n) * path.normal);
  return path;
}

}  // namespace copilot
