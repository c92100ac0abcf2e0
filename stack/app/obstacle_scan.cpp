#include "stack/app/obstacle_scan.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, ObstacleScanParams& p) {
  r.field("min_height_m", p.min_height_m);
  r.field("max_height_m", p.max_height_m);
  r.field("min_pixels", p.min_pixels);
  r.field("depth_window_m", p.depth_window_m);
  r.field("max_range_m", p.max_range_m);
  r.field("column_step", p.column_step);
  r.ensure(p.max_height_m > p.min_height_m, "max_height_m", "must be above min_height_m");
  r.ensure(p.min_pixels >= 1 && p.column_step >= 1, "min_pixels", "min_pixels and column_step must be >= 1");
  r.ensure(p.max_range_m > 0.0 && p.depth_window_m > 0.0, "max_range_m", "max_range_m and depth_window_m must be positive");
}

void obstacle_scan(const FusedDepth& d, double floor_z_F, const ObstacleScanParams& p, ObstacleScan& out) {
  out.rays.clear();
  const Eigen::Vector2d centre = d.origin_vehicle_m.head<2>();
  const auto origin_of = [&](int u, int v) -> Eigen::Vector2d {
    const std::size_t i = static_cast<std::size_t>(v * d.width + u);
    if (i < d.sensor.size() && d.sensor[i] < d.sensor_origins_vehicle_m.size()) return d.sensor_origins_vehicle_m[d.sensor[i]].head<2>();
    return centre;
  };
  // Per column, in-band returns counted in bins of depth_window_m; the nearest pair of
  // neighbouring bins holding min_pixels of them is the obstacle (O(n), no sort).
  const double bin = p.depth_window_m;
  const int bins = static_cast<int>(std::ceil(p.max_range_m / bin)) + 2;
  std::vector<int> count(static_cast<std::size_t>(bins));
  std::vector<float> nearest(static_cast<std::size_t>(bins));
  std::vector<int> nearest_row(static_cast<std::size_t>(bins));
  std::vector<int> any_count(static_cast<std::size_t>(bins));  // every return, floor included
  std::vector<float> farthest_in(static_cast<std::size_t>(bins));
  std::vector<int> farthest_row_in(static_cast<std::size_t>(bins));
  const std::vector<float> rise = d.rise_per_row();  // a division per row, not per pixel
  const auto max_range = static_cast<float>(p.max_range_m);
  const auto inv_bin = static_cast<float>(1.0 / bin);
  const auto band_lo = static_cast<float>(floor_z_F + p.min_height_m), band_hi = static_cast<float>(floor_z_F + p.max_height_m);
  for (int u = 0; u < d.width; u += p.column_step) {
    std::fill(count.begin(), count.end(), 0);
    std::fill(any_count.begin(), any_count.end(), 0);
    const float* x_col = d.x_m.data() + u;
    for (int v = 0; v < d.height; ++v) {
      const float x = x_col[static_cast<std::ptrdiff_t>(v) * d.width];
      if (x <= 0.0f || x > max_range) continue;
      const auto b = static_cast<std::size_t>(x * inv_bin);
      if (any_count[b]++ == 0 || x > farthest_in[b]) {
        farthest_in[b] = x;
        farthest_row_in[b] = v;
      }
      const float z = rise[static_cast<std::size_t>(v)] * x;
      if (z < band_lo || z > band_hi) continue;
      if (count[b]++ == 0 || x < nearest[b]) {
        nearest[b] = x;
        nearest_row[b] = v;
      }
    }
    ScanRay ray;
    bool have = false;
    for (std::size_t b = 0; b + 1 < count.size(); ++b) {
      if (count[b] + count[b + 1] >= p.min_pixels && count[b] > 0) {
        const double x = nearest[b];
        ray.origin_m = origin_of(u, nearest_row[b]);
        ray.end_m = centre + Eigen::Vector2d(x, d.y_at(u, x));
        ray.hit = true;
        have = true;
        break;
      }
    }
    if (!have) {
      // Seen free only as far as min_pixels returns agree: a lone far pixel (an edge's lateral
      // jitter or a flying pixel past a surface that returns nothing, like a leaf's face at a
      // grazing angle) does not clear what stands in front of it.
      for (std::size_t b = count.size() - 1; b-- > 0;) {
        if (any_count[b] + any_count[b + 1] < p.min_pixels) continue;  // min_pixels >= 1: a bin holds one
        const std::size_t f = any_count[b + 1] > 0 ? b + 1 : b;
        ray.origin_m = origin_of(u, farthest_row_in[f]);
        ray.end_m = centre + Eigen::Vector2d(farthest_in[f], d.y_at(u, farthest_in[f]));
        ray.hit = false;
        have = true;
        break;
      }
    }
    if (have) out.rays.push_back(ray);
  }
}

}  // namespace copilot
