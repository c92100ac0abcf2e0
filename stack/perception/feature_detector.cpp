#include "stack/perception/feature_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, FeatureParams& p) {
  r.field("floor_height_m", p.floor_height_m);
  r.field("ceiling_height_m", p.ceiling_height_m);
  r.field("max_range_m", p.max_range_m);
  r.field("discontinuity_m", p.discontinuity_m);
  r.field("discontinuity_k", p.discontinuity_k);
  r.field("bridge_px", p.bridge_px);
  r.field("depth_tolerance_m", p.depth_tolerance_m);
  r.field("depth_tolerance_k", p.depth_tolerance_k);
  r.field("min_surface_height_m", p.min_surface_height_m);
  r.field("min_visible_fraction", p.min_visible_fraction);
  r.field("min_edge_height_m", p.min_edge_height_m);
  r.field("weak_edge_fraction", p.weak_edge_fraction);
  r.field("jump_m", p.jump_m);
  r.field("surface_closes", p.surface_closes);
  r.field("jamb_columns", p.jamb_columns);
  r.field("wall_run_m", p.wall_run_m);
  r.field("passage_from_m", p.passage_from_m);
  r.field("passage_depth_m", p.passage_depth_m);
  r.field("front_from_m", p.front_from_m);
  r.section("door_line", p.door_line);
  r.section("sparse_surface", p.sparse_surface);
  r.field("cell_m", p.cell_m);
  r.field("grid_depth_m", p.grid_depth_m);
  r.field("grid_half_width_m", p.grid_half_width_m);
  r.field("cell_full_height_m", p.cell_full_height_m);
  r.field("harris_block_size", p.harris_block_size);
  r.field("harris_aperture", p.harris_aperture);
  r.field("harris_k", p.harris_k);
  r.field("min_corner_response", p.min_corner_response);
  r.field("corner_match_m", p.corner_match_m);
  r.ensure(p.floor_height_m < p.ceiling_height_m, "ceiling_height_m", "must exceed floor_height_m");
  r.ensure(p.max_range_m > 0.0, "max_range_m", "must be positive");
  r.ensure(p.discontinuity_m > 0.0 && p.discontinuity_k >= 0.0, "discontinuity_m",
           "must be positive (and discontinuity_k not negative)");
  r.ensure(p.bridge_px >= 0 && p.bridge_px <= 20, "bridge_px", "must be in 0..20");
  r.ensure(p.min_surface_height_m > 0.0, "min_surface_height_m", "must be positive");
  r.ensure(p.min_visible_fraction > 0.0 && p.min_visible_fraction <= 1.0, "min_visible_fraction", "must be in (0, 1]");
  r.ensure(p.min_edge_height_m > 0.0, "min_edge_height_m", "must be positive");
  r.ensure(p.weak_edge_fraction > 0.0 && p.weak_edge_fraction <= 1.0, "weak_edge_fraction", "must be in (0, 1]");
  r.ensure(p.jump_m > 0.0, "jump_m", "must be positive");
  r.ensure(p.passage_from_m < p.passage_depth_m, "passage_depth_m", "must exceed passage_from_m");
  r.ensure(p.jamb_columns >= 1 && p.jamb_columns <= 50, "jamb_columns", "must be in 1..50");
  r.ensure(p.cell_m >= 0.01 && p.cell_m <= 0.5, "cell_m", "must be in [0.01, 0.5]");
  r.ensure(p.grid_depth_m > p.cell_m && p.grid_half_width_m > p.cell_m, "grid_depth_m",
           "grid_depth_m and grid_half_width_m must exceed cell_m");
  r.ensure(p.grid_depth_m / p.cell_m * 2.0 * p.grid_half_width_m / p.cell_m <= 4e6, "cell_m",
           "makes H(x, y) larger than 4 million cells");
  r.ensure(p.cell_full_height_m > 0.0, "cell_full_height_m", "must be positive");
  r.ensure(p.harris_block_size >= 2 && p.harris_block_size <= 15, "harris_block_size", "must be in 2..15");
  r.ensure(p.harris_aperture == 1 || p.harris_aperture == 3 || p.harris_aperture == 5 || p.harris_aperture == 7,
           "harris_aperture", "must be 1, 3, 5 or 7");
}

namespace {

// The Harris response of an ideal corner of full cells, for normalising.
double reference_response(const FeatureParams& p) {
  const int n = 4 * p.harris_block_size + 2 * p.harris_aperture + 3;
  cv::Mat img = cv::Mat::zeros(n, n, CV_32F);
  img.row(n / 2).colRange(n / 2, n).setTo(1.0f);
  img.col(n / 2).rowRange(n / 2, n).setTo(1.0f);
  cv::Mat r;
  cv::cornerHarris(img, r, p.harris_block_size, p.harris_aperture, p.harris_k);
  double max = 0.0;
  cv::minMaxLoc(r, nullptr, &max);
  return max > 0.0 ? max : 1.0;
}

}  // namespace

FeatureDetector::FeatureDetector(const FeatureParams& params)
    : params_(params), reference_(reference_response(params)) {}

const FeatureBoundaries& FeatureDetector::detect(const FusedDepth& d, double floor_z_F) {
  column_surfaces(d, floor_z_F);
  edge_sums(d, floor_z_F);
  harris_corners(d, floor_z_F);
  pair_gaps(d);
  return out_;
}

void FeatureDetector::column_surfaces(const FusedDepth& d, double floor_z_F) {
  const FeatureParams& p = params_;
  const auto W = static_cast<std::size_t>(d.width);
  out_.columns.assign(W, ColumnBoundary{});
  median_.assign(W, 0.0f);
  tol_.assign(W, 0.0f);
  sparse_.assign(W, false);
  scratch_.reserve(static_cast<std::size_t>(d.height));
  for (int u = 0; u < d.width; ++u) {
    scratch_.clear();
    for (int v = 0; v < d.height; ++v) {
      const float x = d.at(u, v);
      if (x <= 0.0f || x > p.max_range_m) continue;
      const double h = d.z_at(v, x) - floor_z_F;
      if (h < p.floor_height_m || h > p.ceiling_height_m) continue;
      scratch_.push_back(x);
    }
    if (scratch_.empty()) continue;
    auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(scratch_.size() / 2);
    std::nth_element(scratch_.begin(), mid, scratch_.end());
    const float median = *mid;
    const auto tol = static_cast<float>(p.depth_tolerance_m + p.depth_tolerance_k * median);
    double height = 0.0;
    std::size_t at_median = 0;
    for (const float x : scratch_) {
      if (std::abs(x - median) < tol) {
        height += x / d.fy_px;
        ++at_median;
      }
    }
    const auto k = static_cast<std::size_t>(u);
    median_[k] = median;
    tol_[k] = tol;
    // Near the chair I_D's rows cover less of the floor-to-ceiling band (as the histogram's columns).
    const double top = std::min(p.ceiling_height_m, d.z_at(0, median) - floor_z_F);
    const double bottom = std::max(p.floor_height_m, d.z_at(d.height - 1, median) - floor_z_F);
    if (height < std::min(p.min_surface_height_m, p.min_visible_fraction * (top - bottom))) {
      sparse_[k] = coherent_returns(at_median, scratch_.size(), p.sparse_surface);
      continue;
    }
    ColumnBoundary& b = out_.columns[k];
    b.valid = true;
    b.x_m = median;
    b.slope = d.y_at(u, 1.0);
    b.y_m = b.slope * median;
    b.height_m = height;
  }
  if (p.sparse_surface.min_returns > 0) add_sparse_runs(d, median_, sparse_, p.jump_m, p.sparse_surface, out_.columns);
}

void FeatureDetector::edge_sums(const FusedDepth& d, double floor_z_F) {
  // eq. (4): E(u) = sum over rows of [|dI_D/du| > threshold] * [I_D(u, v) at the column's median] * height(u, v),
  // kept apart by the side the far depth lies on.
  const FeatureParams& p = params_;
  const int W = d.width;
  out_.left_edge_m.assign(static_cast<std::size_t>(W), 0.0);
  out_.right_edge_m.assign(static_cast<std::size_t>(W), 0.0);
  constexpr float kFar = std::numeric_limits<float>::max();
  const auto range = static_cast<float>(p.max_range_m);
  const auto value = [&](float x) { return x > range ? kFar : x; };
  for (int v = 0; v < d.height; ++v) {
    const float* row = &d.x_m[static_cast<std::size_t>(v * W)];
    // In-band test per pixel: h = -(v - cy) / fy * x - floor_z within [floor, ceiling].
    const double ratio = -(v - d.cy_px) / d.fy_px;
    for (int u = 0; u < W; ++u) {
      const float x = row[u];
      if (x <= 0.0f || x > range) continue;
      const auto k = static_cast<std::size_t>(u);
      if (median_[k] == 0.0f || std::abs(x - median_[k]) >= tol_[k]) continue;  // the median-depth mask
      const double h = ratio * x - floor_z_F;
      if (h < p.floor_height_m || h > p.ceiling_height_m) continue;
      const float threshold = static_cast<float>(p.discontinuity_m + p.discontinuity_k * x);
      const double weight = x / d.fy_px;
      // The next return to each side, across up to bridge_px pixels without one; none at all
      // (with room to look) is far: nothing within range stands there.
      for (const int step : {+1, -1}) {
        float other = 0.0f;
        int j = u + step;
        for (int n = 0; n <= p.bridge_px && j >= 0 && j < W; ++n, j += step) {
          if (row[j] > 0.0f) {
            other = value(row[j]);
            break;
          }
        }
        if (other == 0.0f) {
          if (j < 0 || j >= W) continue;  // ran off the image: unknown
          other = kFar;
        }
        if (other - x > threshold) (step > 0 ? out_.left_edge_m : out_.right_edge_m)[k] += weight;
      }
    }
  }
}

void FeatureDetector::harris_corners(const FusedDepth& d, double floor_z_F) {
  const FeatureParams& p = params_;
  const int nx = static_cast<int>(std::ceil(p.grid_depth_m / p.cell_m));
  const int ny = static_cast<int>(std::ceil(2.0 * p.grid_half_width_m / p.cell_m));
  grid_.assign(static_cast<std::size_t>(nx * ny), 0.0f);
  const double inv_cell = 1.0 / p.cell_m;
  for (int v = 0; v < d.height; ++v) {
    const double ratio = -(v - d.cy_px) / d.fy_px;
    for (int u = 0; u < d.width; ++u) {
      const float x = d.at(u, v);
      if (x <= 0.0f || x >= p.grid_depth_m) continue;
      const double h = ratio * x - floor_z_F;
      if (h < p.floor_height_m || h > p.ceiling_height_m) continue;
      const int ix = static_cast<int>(x * inv_cell);
      const double y = d.y_at(u, x) + p.grid_half_width_m;
      if (y < 0.0) continue;
      const int iy = static_cast<int>(y * inv_cell);
      if (iy >= ny) continue;
      grid_[static_cast<std::size_t>(ix * ny + iy)] += static_cast<float>(x / d.fy_px);
    }
  }
  const auto full = static_cast<float>(p.cell_full_height_m);
  for (float& g : grid_) g = std::min(g / full, 1.0f);
  const double reference = reference_;
  response_.resize(grid_.size());
  const cv::Mat src(nx, ny, CV_32F, grid_.data());
  cv::Mat dst(nx, ny, CV_32F, response_.data());
  cv::cornerHarris(src, dst, p.harris_block_size, p.harris_aperture, p.harris_k);
  out_.corners.clear();
  const auto min_r = static_cast<float>(p.min_corner_response * reference);
  for (int ix = 1; ix + 1 < nx; ++ix) {
    for (int iy = 1; iy + 1 < ny; ++iy) {
      const float r = response_[static_cast<std::size_t>(ix * ny + iy)];
      if (r < min_r) continue;
      bool peak = true;
      for (int a = -1; a <= 1 && peak; ++a) {
        for (int b = -1; b <= 1; ++b) {
          const float o = response_[static_cast<std::size_t>((ix + a) * ny + iy + b)];
          if ((a || b) && (o > r || (o == r && (a < 0 || (a == 0 && b < 0))))) {
            peak = false;
            break;
          }
        }
      }
      if (!peak) continue;
      GroundCorner c;
      c.xy_m = {(ix + 0.5) * p.cell_m, (iy + 0.5) * p.cell_m - p.grid_half_width_m};
      c.column = d.column_of(c.xy_m.x(), c.xy_m.y());
      c.response = r / reference;
      out_.corners.push_back(c);
    }
  }
}

void FeatureDetector::pair_gaps(const FusedDepth& d) {
  const FeatureParams& p = params_;
  const auto& cols = out_.columns;
  const int W = d.width;
  struct Jamb {
    int column;          // the near column at the edge
    double edge_column;  // sub-pixel edge position (between the near and the far column)
    Eigen::Vector2d xy;  // F ground plane: depth of the face beside it, lateral position of the edge
    bool confirmed;
  };
  const auto confirmed = [&](const Eigen::Vector2d& xy) {
    for (const GroundCorner& c : out_.corners) {
      if ((c.xy_m - xy).norm() < p.corner_match_m) return true;
    }
    return false;
  };
  // Runs of columns over the weak threshold; each run is one edge, at its height-weighted centroid.
  const auto jambs = [&](const std::vector<double>& e, int side) {  // side +1: opening to the right
    std::vector<Jamb> found;
    const double weak = p.weak_edge_fraction * p.min_edge_height_m;
    for (int u = 0; u < W;) {
      if (e[static_cast<std::size_t>(u)] < weak) {
        ++u;
        continue;
      }
      int end = u;
      double sum = 0.0, moment = 0.0, peak = 0.0;
      int peak_u = u;
      for (; end < W && e[static_cast<std::size_t>(end)] >= weak; ++end) {
        const double w = e[static_cast<std::size_t>(end)];
        sum += w;
        moment += w * end;
        if (w > peak) {
          peak = w;
          peak_u = end;
        }
      }
      u = end;
      const double edge_x = median_[static_cast<std::size_t>(peak_u)];
      if (edge_x <= 0.0) continue;
      const double edge_u = moment / sum + 0.5 * side;
      // The face beside the opening: a low percentile of the surfaces beside the edge (seen at an
      // angle the reveal shows at the edge, behind the wall face that is the door plane).
      std::vector<double> xs;
      for (int k = peak_u; k >= 0 && k < W && xs.size() < static_cast<std::size_t>(p.jamb_columns); k -= side) {
        const ColumnBoundary& c = cols[static_cast<std::size_t>(k)];
        if (c.valid && std::abs(c.x_m - edge_x) < p.jump_m) xs.push_back(c.x_m);
      }
      if (xs.empty()) xs.push_back(edge_x);
      std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 5), xs.end());
      const double edge_y = -(edge_u - d.cx_px) / d.fx_px * edge_x;
      Jamb j{peak_u, edge_u, Eigen::Vector2d(xs[xs.size() / 5], edge_y), false};
      j.confirmed = confirmed(Eigen::Vector2d(edge_x, edge_y)) || confirmed(j.xy);
      if (peak < p.min_edge_height_m && !j.confirmed) continue;
      // A jamb is the edge of a surface: its column holds one. Flying pixels beside a jamb (depths
      // mixed between it and what lies past it) step to nothing on either side, and their edge sums
      // pass the threshold though they are too few to be a surface.
      if (!cols[static_cast<std::size_t>(peak_u)].valid) continue;
      found.push_back(j);
    }
    return found;
  };
  const std::vector<Jamb> lefts = jambs(out_.left_edge_m, +1);
  const std::vector<Jamb> rights = jambs(out_.right_edge_m, -1);
  out_.gaps.clear();
  out_.confirmed_jambs.clear();
  // A jamb pair of an ADA door at up to 45 deg lies within this depth of each other.
  constexpr double kMaxJambDepthDifference_m = 1.3;
  const auto add_gap = [&](const Jamb& l, const Jamb& r) {
    DoorwayGap g;
    g.left_column = l.column;
    g.right_column = r.column;
    g.left_m = l.xy;
    g.right_m = r.xy;
    refine_to_door_line(g, cols, p.door_line);
    g.left_wall_dir = wall_direction(cols, g.left_column, -1, g.left_m, p.wall_run_m, &g.left_wall_end);
    g.right_wall_dir = wall_direction(cols, g.right_column, +1, g.right_m, p.wall_run_m, &g.right_wall_end);
    narrow_to_clear_opening(g, cols, p.passage_from_m, p.passage_depth_m, p.front_from_m);
    // A surface jamb beside a jamb already used (flying pixels make a second edge) settles on its gap.
    const bool repeated = std::any_of(out_.gaps.begin(), out_.gaps.end(), [&](const DoorwayGap& o) {
      return o.left_column == g.left_column && o.right_column == g.right_column;
    });
    if (repeated) return;
    out_.gaps.push_back(g);
    out_.confirmed_jambs.push_back((l.confirmed ? 1 : 0) + (r.confirmed ? 1 : 0));
  };
  // The other side of an opening whose edge the gradient missed: a leaf swung in along a jamb
  // continues the wall's face, receding with no depth step, and a leaf swung towards the chair and
  // seen at a grazing angle returns one pixel in a few, its ragged edge summing to too little in any
  // one column. There the opening ends at the first column past the open ones that holds a surface
  // no more than jump_m behind the door line and no nearer than a jamb pair may differ (a leaf swung
  // towards the chair stands in front of the door line); VALIDATE-DOORS judges the pair.
  const auto surface_jamb = [&](const Jamb& from, int step) -> std::optional<Jamb> {
    // Within jump_m behind the door line: on along the wall beside the jamb where that wall is seen
    // (a door seen at an angle has its other jamb nearer or farther than this one), else square to
    // the view. Where the wall's line runs nearly along a column's ray, up to a jamb pair's difference.
    const Eigen::Vector2d across = -wall_direction(cols, from.column, -step, from.xy, p.wall_run_m);
    const double square = from.xy.x();
    const auto line_depth = [&](int k) {
      if (across.isZero()) return square;
      const double den = across.y() - d.y_at(k, 1.0) * across.x();
      const double x = std::abs(den) < 1e-6 ? -1.0 : (from.xy.x() * across.y() - from.xy.y() * across.x()) / den;
      if (x <= 0.0) return square + kMaxJambDepthDifference_m;
      return std::clamp(x, square - kMaxJambDepthDifference_m, square + kMaxJambDepthDifference_m);
    };
    const auto surface = [&](int k) {
      const ColumnBoundary& c = cols[static_cast<std::size_t>(k)];
      return c.valid && c.x_m <= line_depth(k) + p.jump_m;
    };
    // Past the jamb's own surface (its edge may be a column or two beside the peak), then the open columns.
    constexpr int kOwnSurfaceColumns = 3;
    int u = from.column + step;
    for (int n = 0; n < kOwnSurfaceColumns && u >= 0 && u < W && surface(u); ++n) u += step;
    const int open_from = u;
    while (u >= 0 && u < W && !surface(u)) u += step;
    if (u < 0 || u >= W || u == open_from) return std::nullopt;
    const ColumnBoundary& c = cols[static_cast<std::size_t>(u)];
    if (from.xy.x() - c.x_m > kMaxJambDepthDifference_m) return std::nullopt;
    return Jamb{u, u - 0.5 * step, Eigen::Vector2d(c.x_m, c.y_m), false};
  };
  right_used_.assign(rights.size(), false);
  for (const Jamb& l : lefts) {
    bool closed = false;
    for (std::size_t k = 0; k < rights.size(); ++k) {
      const Jamb& r = rights[k];
      if (r.column <= l.column + 1) continue;
      if (std::abs(r.xy.x() - l.xy.x()) > kMaxJambDepthDifference_m) continue;
      // Between them most columns see past both jambs (or nothing at all).
      const double behind = std::min(l.xy.x(), r.xy.x()) + p.jump_m;
      int open = 0, total = 0;
      for (int u = l.column + 1; u < r.column; ++u) {
        const ColumnBoundary& c = cols[static_cast<std::size_t>(u)];
        ++total;
        open += (!c.valid || c.x_m > behind) ? 1 : 0;
      }
      if (open * 2 < total) break;  // something stands between: not this pair, nor any farther right jamb
      add_gap(l, r);
      right_used_[k] = true;
      closed = true;
      // A jamb far behind the other may be what is seen through the opening past a leaf swung in
      // (its free end, the far wall): the opening may also end at the first surface near the door line.
      if (p.surface_closes && r.xy.x() > l.xy.x() + p.jump_m) {
        if (const auto s = surface_jamb(l, +1)) add_gap(l, *s);
      }
      if (p.surface_closes && l.xy.x() > r.xy.x() + p.jump_m) {
        if (const auto s = surface_jamb(r, -1)) add_gap(*s, r);
      }
      break;  // the first right jamb closes the opening
    }
    if (closed || !p.surface_closes) continue;
    if (const auto r = surface_jamb(l, +1)) add_gap(l, *r);
  }
  if (!p.surface_closes) return;
  for (std::size_t k = 0; k < rights.size(); ++k) {
    if (right_used_[k]) continue;
    if (const auto l = surface_jamb(rights[k], -1)) add_gap(*l, rights[k]);
  }
}

}  // namespace copilot
