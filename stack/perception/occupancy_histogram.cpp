#include "stack/perception/occupancy_histogram.h"

#include <algorithm>
#include <cmath>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, HistogramParams& p) {
  r.field("floor_height_m", p.floor_height_m);
  r.field("ceiling_height_m", p.ceiling_height_m);
  r.field("depth_tolerance_m", p.depth_tolerance_m);
  r.field("depth_tolerance_k", p.depth_tolerance_k);
  r.field("min_height_m", p.min_height_m);
  r.field("max_range_m", p.max_range_m);
  r.field("jump_m", p.jump_m);
  r.field("jamb_columns", p.jamb_columns);
  r.field("jamb_skip_columns", p.jamb_skip_columns);
  r.field("wall_run_m", p.wall_run_m);
  r.field("passage_from_m", p.passage_from_m);
  r.field("passage_depth_m", p.passage_depth_m);
  r.ensure(p.passage_from_m < p.passage_depth_m, "passage_depth_m", "must exceed passage_from_m");
  r.ensure(p.jamb_skip_columns >= 0 && p.jamb_skip_columns <= 50, "jamb_skip_columns", "must be in 0..50");
  r.ensure(p.jamb_columns >= 1 && p.jamb_columns <= 50, "jamb_columns", "must be in 1..50");
  r.ensure(p.floor_height_m < p.ceiling_height_m, "ceiling_height_m", "must exceed floor_height_m");
  r.ensure(p.min_height_m > 0.0, "min_height_m", "must be positive");
  r.ensure(p.jump_m > 0.0, "jump_m", "must be positive");
}

void occupancy_histogram(const FusedDepth& d, const HistogramParams& p, double floor_z_F,
                         std::vector<ColumnBoundary>& out) {
  out.assign(static_cast<std::size_t>(d.width), ColumnBoundary{});
  std::vector<float> column;
  column.reserve(static_cast<std::size_t>(d.height));
  for (int u = 0; u < d.width; ++u) {
    column.clear();
    for (int v = 0; v < d.height; ++v) {
      const float x = d.at(u, v);
      if (x <= 0.0f || x > p.max_range_m) continue;
      const double h = d.z_at(v, x) - floor_z_F;
      if (h < p.floor_height_m || h > p.ceiling_height_m) continue;
      column.push_back(x);
    }
    if (column.empty()) continue;
    // eq. (5): the median depth, the pixels near it, their accumulated height.
    auto mid = column.begin() + static_cast<std::ptrdiff_t>(column.size() / 2);
    std::nth_element(column.begin(), mid, column.end());
    const double median = *mid;
    const double tol = p.depth_tolerance_m + p.depth_tolerance_k * median;
    double height = 0.0;
    for (const float x : column) {
      if (std::abs(x - median) < tol) height += x / d.fy_px;  // one pixel's metric height at its depth
    }
    if (height < p.min_height_m) continue;
    ColumnBoundary& b = out[static_cast<std::size_t>(u)];
    b.valid = true;
    b.x_m = median;
    b.slope = d.y_at(u, 1.0);
    b.y_m = b.slope * median;
    b.height_m = height;
  }
}

void narrow_to_clear_opening(DoorwayGap& g, const std::vector<ColumnBoundary>& c, double from_m, double depth_m) {
  const Eigen::Vector2d L = g.left_m;
  const Eigen::Vector2d across = g.right_m - L;
  const double width = across.norm();
  if (width <= 0.0) return;
  const Eigen::Vector2d along = across / width;
  Eigen::Vector2d normal(-along.y(), along.x());  // perpendicular to the door line ...
  if (normal.x() < 0.0) normal = -normal;         // ... pointing away from the chair
  double left_t = 0.0, right_t = 1.0;
  int left_col = g.left_column, right_col = g.right_column;
  for (int u = g.left_column + 1; u < g.right_column; ++u) {
    const ColumnBoundary& b = c[static_cast<std::size_t>(u)];
    if (!b.valid) continue;
    const Eigen::Vector2d p = Eigen::Vector2d(b.x_m, b.y_m) - L;
    const double s = p.dot(normal);
    if (s < from_m || s > depth_m) continue;
    const double t = p.dot(along) / width;
    if (t < 0.5 && t > left_t) {
      left_t = t;
      left_col = u;
    } else if (t >= 0.5 && t < right_t) {
      right_t = t;
      right_col = u;
    }
  }
  g.left_m = L + left_t * across;
  g.right_m = L + right_t * across;
  g.left_column = std::max(left_col, g.left_column);
  g.right_column = std::min(right_col, g.right_column);
}

Eigen::Vector2d wall_direction(const std::vector<ColumnBoundary>& c, int edge, int step, const Eigen::Vector2d& from,
                               double run_m) {
  Eigen::Vector2d dir = Eigen::Vector2d::Zero();
  for (long k = static_cast<long>(edge) + step; k >= 0 && k < static_cast<long>(c.size()); k += step) {
    const ColumnBoundary& b = c[static_cast<std::size_t>(k)];
    if (!b.valid) continue;
    const Eigen::Vector2d d = Eigen::Vector2d(b.x_m, b.y_m) - from;
    if (d.norm() > run_m) break;
    if (d.norm() > 0.5 * run_m) dir = d.normalized();
  }
  return dir;
}

std::vector<DoorwayGap> find_gaps(const std::vector<ColumnBoundary>& c, const HistogramParams& p) {
  // A jamb pair of an ADA door at up to 45 deg lies within this depth of each other.
  constexpr double kMaxJambDepthDifference_m = 1.3;
  std::vector<DoorwayGap> gaps;
  const auto n = c.size();
  for (std::size_t left = 0; left + 1 < n; ++left) {
    const ColumnBoundary& bl = c[left];
    if (!bl.valid) continue;
    // An opening starts where the next column sees nothing standing, or something far behind.
    if (c[left + 1].valid && c[left + 1].x_m < bl.x_m + p.jump_m) continue;
    // It ends at the first column that steps near again, near enough to be the other jamb.
    double inside = 1e9;  // depth of what was last seen through the opening
    std::size_t right = left + 1;
    for (; right < n; ++right) {
      const ColumnBoundary& b = c[right];
      if (!b.valid) continue;
      if (b.x_m + p.jump_m < inside && b.x_m < bl.x_m + kMaxJambDepthDifference_m) break;
      inside = b.x_m;
    }
    if (right >= n) break;  // the opening runs off the image: its other side is not seen
    // Each jamb: the median depth of the valid columns beside the opening, on the edge column's ray.
    const auto jamb = [&](std::size_t edge, int step) {
      std::vector<double> xs;
      const long first = static_cast<long>(edge) + step * p.jamb_skip_columns;
      for (long k = first; k >= 0 && k < static_cast<long>(n) && xs.size() < static_cast<std::size_t>(p.jamb_columns);
           k += step) {
        const ColumnBoundary& b = c[static_cast<std::size_t>(k)];
        if (b.valid && std::abs(b.x_m - c[edge].x_m) < p.jump_m) xs.push_back(b.x_m);
      }
      if (xs.empty()) xs.push_back(c[edge].x_m);
      // The nearest face beside the opening (casing or wall), not the reveal behind it: a low percentile.
      std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 5), xs.end());
      const double x = xs[xs.size() / 5];
      return Eigen::Vector2d(x, c[edge].y_m);
    };
    DoorwayGap gap{static_cast<int>(left), static_cast<int>(right), jamb(left, -1), jamb(right, +1)};
    gap.left_wall_dir = wall_direction(c, static_cast<int>(left), -1, gap.left_m, p.wall_run_m);
    gap.right_wall_dir = wall_direction(c, static_cast<int>(right), +1, gap.right_m, p.wall_run_m);
    narrow_to_clear_opening(gap, c, p.passage_from_m, p.passage_depth_m);
    gaps.push_back(gap);
    left = right - 1;
  }
  return gaps;
}

}  // namespace copilot
