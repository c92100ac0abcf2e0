#pragma once
// Obstacles drawn straight into a costmap for planner tests: every cell that a
// polygon overlaps is occupied; touches() tells whether a placed footprint meets one.

#include <vector>

#include "stack/core/polygon.h"
#include "stack/mapping/costmap.h"

namespace copilot::testing {

struct CostmapScene {
  std::vector<Polygon2> parts;

  void draw(RollingCostmap& map) const {
    const double r = map.params().resolution_m;
    for (int iy = 0; iy < map.cells(); ++iy) {
      for (int ix = 0; ix < map.cells(); ++ix) {
        const Eigen::Vector2d c = map.origin_m() + r * Eigen::Vector2d(ix + 0.5, iy + 0.5);
        const Polygon2 cell = Polygon2::rectangle(c - Eigen::Vector2d::Constant(0.5 * r), c + Eigen::Vector2d::Constant(0.5 * r));
        for (const auto& p : parts) {
          if (p.intersects(cell)) map.set_occupied(c, true);
        }
      }
    }
    map.refresh();
  }
  bool touches(const Polygon2& footprint) const {
    for (const auto& p : parts) {
      if (p.intersects(footprint)) return true;
    }
    return false;
  }
};

}  // namespace copilot::testing
