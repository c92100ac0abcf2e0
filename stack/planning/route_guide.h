#pragma once
// A way round what stands between the chair and the door: a navigation function
// on the costmap (the cost of the shortest 8-connected way from each cell to the
// goal G, as in Brock & Khatib's global dynamic window), and a carrot on the
// route it descends. Copilot has the local planner steer by it (a detour) while
// something stands on the straight way to the centreline's carrot before the
// door, e.g. a leaf swung towards the chair on its side of the opening: the arcs
// towards the centreline's carrot would run the chair's nose to the leaf's end,
// and the way on runs round it.

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "stack/mapping/costmap.h"

namespace copilot {

class ParamReader;

struct RouteGuideParams {
  bool enabled{true};            // false: no detours, the planner stops where the centreline terms leave it no trajectory
  double clearance_m{0.28};      // the route's centre keeps this far from obstacles (the chair's half width, less half a cell)
  double penalty{3.0};           // step cost x (1 + penalty x exp(-(d - clearance) / decay)): the route keeps off walls ...
  double decay_m{0.15};          // ... and runs down the middle of an opening
  double carrot_max_m{1.2};      // the carrot: the farthest route point in clear sight of the chair, at most this far along it
  // Copilot detours while the straight way from the chair to the centreline's carrot passes
  // nearer an obstacle than clearance_m, up to this far before the door line (nearer it, the
  // wall beside the opening is that near: a wall 0.20 m thick, its casing and the cells' 5 cm).
  double before_sill_m{0.6};
};
void load(ParamReader& r, RouteGuideParams& p);

class RouteGuide {
 public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  // The navigation function towards goal (odom frame) on costmap's grid, and the carrot seen
  // from `from` (the chair's position). False if goal is off the grid or from cannot reach it.
  bool build(const RollingCostmap& costmap, const Eigen::Vector2d& goal, const Eigen::Vector2d& from,
             const RouteGuideParams& params);
  bool valid() const { return valid_; }
  // The navigation function at p, interpolated between cell centres (kUnreachable off the grid,
  // where no way leads to the goal, or where the search did not go).
  double cost_to_go(const Eigen::Vector2d& p) const;
  const Eigen::Vector2d& carrot() const { return carrot_; }
  const std::vector<Eigen::Vector2d>& route() const { return route_; }  // from `from` towards the goal (for drawing)

 private:
  int n_{0};
  double resolution_m_{0.05};
  Eigen::Vector2d origin_m_{Eigen::Vector2d::Zero()};
  std::vector<float> cost_;    // per cell; infinity: unreachable, inside the clearance, or not searched (far past the chair)
  std::vector<float> factor_;  // per cell: the step-length factor, computed as the search reaches it
  std::vector<std::pair<float, std::size_t>> open_;  // the search's open set (a heap), kept between builds
  std::vector<Eigen::Vector2d> route_;
  Eigen::Vector2d carrot_{Eigen::Vector2d::Zero()};
  bool valid_{false};
};

}  // namespace copilot
