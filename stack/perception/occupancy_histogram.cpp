#include "stack/perception/occupancy_histogram.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "stack/core/yaml_params.h"

namespace copilot {

namespace {
// Walking away from a jamb along the boundaries beside it, a lone boundary past the run, once the
// walk has found kBeforeStray within it, is skipped; more than kMaxStrays in a row end the walk.
// Where a sensor beside F sees past a jamb's edge (or a reveal's far corner) and the near surface's
// own pixels are missing in F, one column shows the room behind, in the middle of the wall. Next to
// the jamb it does end the walk: there a column between two such looks is a stop or a reveal seen
// at an angle, and the opening starts there, not at the wall face past the look.
class JambWalk {
 public:
  enum class Step { kWithin, kStray, kEnd };
  // past_jamb: the walk starts past the jamb's own column (the stop or reveal), as the wall's
  // direction beside it is measured; there a look past the jamb's edge, first, is skipped too.
  explicit JambWalk(bool past_jamb = false) : past_jamb_(past_jamb) {}
  // The next valid boundary of the walk, within the run or past it.
  Step next(bool within_run) {
    const bool first = within_ == 0 && strays_ == 0;
    if (within_run) {
      strays_ = 0;
      ++within_;
      return Step::kWithin;
    }
    if (first && past_jamb_) {
      ++strays_;
      return Step::kStray;
    }
    return ++strays_ > kMaxStrays || within_ < kBeforeStray ? Step::kEnd : Step::kStray;
  }

 private:
  static constexpr int kMaxStrays = 1;
  static constexpr int kBeforeStray = 2;
  bool past_jamb_;
  int strays_{0}, within_{0};
};
}  // namespace

void load(ParamReader& r, DoorLineParams& p) {
  r.field("run_m", p.run_m);
  r.field("tolerance_m", p.tolerance_m);
  r.field("tolerance_k", p.tolerance_k);
  r.field("min_inliers", p.min_inliers);
  r.field("min_run_m", p.min_run_m);
  r.field("max_angle_rad", p.max_angle_rad);
  r.field("max_run_angle_rad", p.max_run_angle_rad);
  r.field("hinge_depth_m", p.hinge_depth_m);
  r.field("max_run_gap_m", p.max_run_gap_m);
  r.ensure(p.max_run_gap_m > 0.0, "max_run_gap_m", "must be positive");
  r.ensure(p.hinge_depth_m >= 0.0, "hinge_depth_m", "must not be negative");
  r.ensure(p.min_inliers >= 2, "min_inliers", "must be at least 2");
  r.ensure(p.tolerance_m > 0.0, "tolerance_m", "must be positive");
  r.ensure(p.tolerance_k >= 0.0, "tolerance_k", "must not be negative");
  r.ensure(p.run_m > 0.0 && p.min_run_m >= 0.0, "run_m", "run_m must be positive, min_run_m not negative");
  r.ensure(p.max_angle_rad > 0.0 && p.max_angle_rad < 1.5, "max_angle_rad", "must be in (0, 1.5)");
  r.ensure(p.max_run_angle_rad > 0.0 && p.max_run_angle_rad <= 1.5708, "max_run_angle_rad", "must be in (0, pi/2]");
}

void load(ParamReader& r, SparseSurfaceParams& p) {
  r.field("min_returns", p.min_returns);
  r.field("fraction", p.fraction);
  r.field("run_columns", p.run_columns);
  r.field("run_gap", p.run_gap);
  r.ensure(p.min_returns >= 0, "min_returns", "must not be negative (0: off)");
  r.ensure(p.fraction > 0.5 && p.fraction <= 1.0, "fraction", "must be in (0.5, 1]");
  r.ensure(p.run_columns >= 1 && p.run_columns <= 100, "run_columns", "must be in 1..100");
  r.ensure(p.run_gap >= 0 && p.run_gap <= 20, "run_gap", "must be in 0..20");
}

void add_sparse_runs(const FusedDepth& d, const std::vector<float>& median, const std::vector<bool>& coherent,
                     double jump_m, const SparseSurfaceParams& p, std::vector<ColumnBoundary>& columns) {
  // The run's members are marked as they join it (a coherent column too far from the last is no
  // member), and unmarked if the run ends short; a column that is a boundary already is left alone.
  const int W = d.width;
  const auto mark = [&](int k) {
    ColumnBoundary& b = columns[static_cast<std::size_t>(k)];
    if (b.valid) return;
    b.valid = true;
    b.x_m = median[static_cast<std::size_t>(k)];
    b.slope = d.y_at(k, 1.0);
    b.y_m = b.slope * b.x_m;
    b.height_m = 0.0;
    b.sparse = true;
  };
  for (int u = 0; u < W;) {
    if (!coherent[static_cast<std::size_t>(u)]) {
      ++u;
      continue;
    }
    mark(u);
    int last = u, members = 1, gap = 0;
    for (int k = u + 1; k < W && gap <= p.run_gap; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      if (coherent[kk] && std::abs(median[kk] - median[static_cast<std::size_t>(last)]) < jump_m) {
        mark(k);
        last = k;
        ++members;
        gap = 0;
      } else {
        ++gap;
      }
    }
    if (members < p.run_columns) {
      for (int k = u; k <= last; ++k) {
        ColumnBoundary& b = columns[static_cast<std::size_t>(k)];
        if (b.sparse) b = ColumnBoundary{};
      }
    }
    u = last + 1;
  }
}

void load(ParamReader& r, HistogramParams& p) {
  r.field("floor_height_m", p.floor_height_m);
  r.field("ceiling_height_m", p.ceiling_height_m);
  r.field("depth_tolerance_m", p.depth_tolerance_m);
  r.field("depth_tolerance_k", p.depth_tolerance_k);
  r.field("min_height_m", p.min_height_m);
  r.field("min_visible_fraction", p.min_visible_fraction);
  r.field("max_range_m", p.max_range_m);
  r.field("jump_m", p.jump_m);
  r.field("jamb_columns", p.jamb_columns);
  r.field("jamb_skip_columns", p.jamb_skip_columns);
  r.field("wall_run_m", p.wall_run_m);
  r.field("passage_from_m", p.passage_from_m);
  r.field("passage_depth_m", p.passage_depth_m);
  r.field("front_from_m", p.front_from_m);
  r.section("door_line", p.door_line);
  r.section("sparse_surface", p.sparse_surface);
  r.ensure(p.passage_from_m < p.passage_depth_m, "passage_depth_m", "must exceed passage_from_m");
  r.ensure(p.jamb_skip_columns >= 0 && p.jamb_skip_columns <= 50, "jamb_skip_columns", "must be in 0..50");
  r.ensure(p.jamb_columns >= 1 && p.jamb_columns <= 50, "jamb_columns", "must be in 1..50");
  r.ensure(p.floor_height_m < p.ceiling_height_m, "ceiling_height_m", "must exceed floor_height_m");
  r.ensure(p.min_height_m > 0.0, "min_height_m", "must be positive");
  r.ensure(p.min_visible_fraction > 0.0 && p.min_visible_fraction <= 1.0, "min_visible_fraction", "must be in (0, 1]");
  r.ensure(p.jump_m > 0.0, "jump_m", "must be positive");
}

void occupancy_histogram(const FusedDepth& d, const HistogramParams& p, double floor_z_F,
                         std::vector<ColumnBoundary>& out) {
  HistogramScratch scratch;
  occupancy_histogram(d, p, floor_z_F, out, scratch);
}

void occupancy_histogram(const FusedDepth& d, const HistogramParams& p, double floor_z_F,
                         std::vector<ColumnBoundary>& out, HistogramScratch& scratch) {
  out.assign(static_cast<std::size_t>(d.width), ColumnBoundary{});
  const int W = d.width, H = d.height;
  std::vector<float>& column = scratch.column;
  column.resize(static_cast<std::size_t>(H));
  const std::vector<float>& rise = scratch.rise;  // a division per row, not per pixel
  d.rise_per_row(scratch.rise);
  const auto max_range = static_cast<float>(p.max_range_m);
  const auto band_lo = static_cast<float>(floor_z_F + p.floor_height_m), band_hi = static_cast<float>(floor_z_F + p.ceiling_height_m);
  std::vector<float>& medians = scratch.median;
  medians.assign(static_cast<std::size_t>(W), 0.0f);
  std::vector<bool>& coherent = scratch.coherent;
  coherent.assign(static_cast<std::size_t>(W), false);
  for (int u = 0; u < W; ++u) {
    const float* __restrict x_col = d.x_m.data() + u;
    float* __restrict const kept = column.data();
    std::size_t n = 0;
    for (int v = 0; v < H; ++v) {  // branch-free: every pixel is written, the in-band ones kept
      const float x = x_col[static_cast<std::ptrdiff_t>(v) * W];
      const float z = rise[static_cast<std::size_t>(v)] * x;
      kept[n] = x;
      n += static_cast<std::size_t>((x > 0.0f) & (x <= max_range) & (z >= band_lo) & (z <= band_hi));
    }
    if (n == 0) continue;
    // eq. (5): the median depth, the pixels near it, their accumulated height.
    float* const mid = kept + n / 2;
    std::nth_element(kept, mid, kept + n);
    const double median = *mid;
    const double tol = p.depth_tolerance_m + p.depth_tolerance_k * median;
    double height = 0.0;
    std::size_t at_median = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (std::abs(kept[k] - median) < tol) {
        height += kept[k] / d.fy_px;  // one pixel's metric height at its depth
        ++at_median;
      }
    }
    // The floor-to-ceiling band I_D's rows cover at the median depth.
    const double top = std::min(p.ceiling_height_m, d.z_at(0, median) - floor_z_F);
    const double bottom = std::max(p.floor_height_m, d.z_at(d.height - 1, median) - floor_z_F);
    if (height < std::min(p.min_height_m, p.min_visible_fraction * (top - bottom))) {
      medians[static_cast<std::size_t>(u)] = static_cast<float>(median);
      coherent[static_cast<std::size_t>(u)] = coherent_returns(at_median, n, p.sparse_surface);
      continue;
    }
    ColumnBoundary& b = out[static_cast<std::size_t>(u)];
    b.valid = true;
    b.x_m = median;
    b.slope = d.y_at(u, 1.0);
    b.y_m = b.slope * median;
    b.height_m = height;
  }
  if (p.sparse_surface.min_returns > 0) add_sparse_runs(d, medians, coherent, p.jump_m, p.sparse_surface, out);
}

void narrow_to_clear_opening(DoorwayGap& g, const std::vector<ColumnBoundary>& c, double from_m, double depth_m,
                             double front_m) {
  constexpr double kRevealHeight_m = 1.0;  // a reveal stands floor to header; a flying pixel's column has little at its median
  constexpr double kRevealDepth_m = 0.5;   // the thickest wall (hard: 0.45 m)
  constexpr int kRevealColumns = 3;
  constexpr double kRevealReach_m = 0.10;  // along the door line from its jamb: a stop's depth, a column or two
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
    const bool passage = s >= from_m && s <= depth_m;
    const bool in_front = s <= -front_m && s >= -depth_m;
    if (!passage && !in_front) continue;
    // A surface, not a flying pixel at a jamb's edge: a neighbouring column sees it too.
    const auto near = [&](int k) {
      const ColumnBoundary& o = c[static_cast<std::size_t>(k)];
      return o.valid && (Eigen::Vector2d(o.x_m, o.y_m) - Eigen::Vector2d(b.x_m, b.y_m)).norm() < 0.05;
    };
    const double t = p.dot(along) / width;
    // Or it is the reveal seen at a slant from afar: solid, within a wall's thickness past the door
    // line, a few columns in from a jamb and beside it along the line; its neighbours lie a
    // column's width apart across and several centimetres apart in depth.
    const bool reveal = b.height_m >= kRevealHeight_m && s >= from_m && s <= kRevealDepth_m &&
                        ((u - g.left_column <= kRevealColumns && t * width <= kRevealReach_m) ||
                         (g.right_column - u <= kRevealColumns && (1.0 - t) * width <= kRevealReach_m));
    if (!near(u - 1) && !near(u + 1) && !reveal) continue;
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

bool refine_to_door_line(DoorwayGap& g, const std::vector<ColumnBoundary>& c, const DoorLineParams& p) {
  struct Sample {
    int column;
    int side;  // 0 left of the opening, 1 right
    Eigen::Vector2d xy;
  };
  std::vector<Sample> pts;
  const long n = static_cast<long>(c.size());
  const int edges[2] = {g.left_column, g.right_column};
  for (int side = 0; side < 2; ++side) {
    const int step = side == 0 ? -1 : +1;
    const Eigen::Vector2d from(c[static_cast<std::size_t>(edges[side])].x_m, c[static_cast<std::size_t>(edges[side])].y_m);
    JambWalk walk;
    for (long k = edges[side]; k >= 0 && k < n; k += step) {
      const ColumnBoundary& b = c[static_cast<std::size_t>(k)];
      if (!b.valid || b.sparse) continue;
      const Eigen::Vector2d xy(b.x_m, b.y_m);
      const JambWalk::Step s = walk.next((xy - from).norm() <= p.run_m);
      if (s == JambWalk::Step::kEnd) break;
      if (s == JambWalk::Step::kWithin) pts.push_back({static_cast<int>(k), side, xy});
    }
  }
  if (static_cast<int>(pts.size()) < p.min_inliers) return false;
  const double min_cos = std::cos(p.max_angle_rad);
  const double max_sin = std::sin(p.max_run_angle_rad);
  const auto tolerance = [&](const Eigen::Vector2d& xy) { return p.tolerance_m + p.tolerance_k * xy.x(); };
  // A line's support: on each side, the inliers of its longest run along the boundaries (two
  // outliers in a row end a run, and so do two inliers in a row more than max_run_gap_m apart), if
  // that run is at least min_run_m long and runs along the line (within max_run_angle_rad). A wall
  // is such a run; a line that merely crosses a leaf, clutter or a wall at an angle picks up a
  // band-width's worth of it, running across the line. `member` (optional) marks the supporting
  // points.
  const auto support = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& normal, std::vector<char>* member,
                           int* per_side = nullptr) {
    int total = 0;
    for (int side = 0; side < 2; ++side) {
      std::size_t run_begin = 0, run_last = 0, best_begin = 0, best_end = 0;
      int run = 0, best_run = 0, misses = 0;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Sample& s = pts[i];
        if (s.side != side) continue;
        if (std::abs((s.xy - a).dot(normal)) < tolerance(s.xy)) {
          if (run > 0 && (s.xy - pts[run_last].xy).norm() > p.max_run_gap_m) run = 0;  // across an opening
          if (run == 0) run_begin = i;
          run_last = i;
          ++run;
          misses = 0;
          const Eigen::Vector2d chord = s.xy - pts[run_begin].xy;
          if (run > best_run && chord.norm() >= p.min_run_m && std::abs(chord.dot(normal)) <= max_sin * chord.norm()) {
            best_run = run;
            best_begin = run_begin;
            best_end = i + 1;
          }
        } else if (++misses > 2) {
          run = 0;
          misses = 0;
        }
      }
      total += best_run;
      if (per_side) per_side[side] = best_run;
      if (member) {
        for (std::size_t i = best_begin; i < best_end; ++i) {
          (*member)[i] = std::abs((pts[i].xy - a).dot(normal)) < tolerance(pts[i].xy) ? 1 : 0;
        }
      }
    }
    return total;
  };
  // RANSAC over a fixed, spread set of pairs (deterministic: the same frame gives the same line).
  const std::size_t m = pts.size();
  std::uint32_t state = 0x9e3779b9u;
  const auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<std::size_t>(state >> 8) % m;
  };
  // The best line of each kind: supported on both sides [2], on the left only [0], the right only [1].
  int kind_best[3] = {0, 0, 0};
  Eigen::Vector2d kind_a[3], kind_normal[3];
  for (int trial = 0; trial < 64; ++trial) {
    const Eigen::Vector2d& a = pts[next()].xy;
    const Eigen::Vector2d& b = pts[next()].xy;
    const Eigen::Vector2d along = b - a;
    if (along.norm() < 0.2) continue;
    const Eigen::Vector2d normal = Eigen::Vector2d(-along.y(), along.x()).normalized();
    if (std::abs(normal.x()) < min_cos) continue;  // a leaf or a side wall seen along its length is no door line
    int per_side[2];
    const int score = support(a, normal, nullptr, per_side);
    const int kind = per_side[0] > 0 && per_side[1] > 0 ? 2 : per_side[0] > 0 ? 0 : 1;
    if (score > kind_best[kind]) {
      kind_best[kind] = score;
      kind_a[kind] = a;
      kind_normal[kind] = normal;
    }
  }
  // A line the wall beside both jambs lies on is the door line. Failing one, each side's best: the
  // one the other side's edge boundary lies nearer (a leaf swung out beside the opening, seen
  // face-on, has more points on it than the wall beside the other jamb, but the wall's line passes
  // through the leaf's hinge and the leaf's line far from the wall).
  int kind = 2;
  if (kind_best[2] < p.min_inliers) {
    const auto edge_off = [&](int k) {
      const ColumnBoundary& e = c[static_cast<std::size_t>(edges[1 - k])];
      return std::abs((Eigen::Vector2d(e.x_m, e.y_m) - kind_a[k]).dot(kind_normal[k]));
    };
    const bool left_ok = kind_best[0] >= p.min_inliers, right_ok = kind_best[1] >= p.min_inliers;
    if (!left_ok && !right_ok) return false;
    kind = left_ok && (!right_ok || edge_off(0) <= edge_off(1)) ? 0 : 1;
  }

  // Least squares on the supporting points, three times over: their centroid and principal direction.
  Eigen::Vector2d mean = kind_a[kind], normal = kind_normal[kind];
  std::vector<char> member(pts.size());
  for (int round = 0; round < 3; ++round) {
    std::fill(member.begin(), member.end(), 0);
    support(mean, normal, &member);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!member[i]) continue;
      sum += pts[i].xy;
      ++k;
    }
    if (k < p.min_inliers) return false;
    const Eigen::Vector2d centroid = sum / k;
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (member[i]) cov += (pts[i].xy - centroid) * (pts[i].xy - centroid).transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d along = eig.eigenvectors().col(1);
    mean = centroid;
    normal = Eigen::Vector2d(-along.y(), along.x());
    if (normal.x() < 0.0) normal = -normal;
  }
  if (normal.x() < min_cos) return false;  // too far from facing the chair: a side wall or a leaf, not the door's
  // Each side's jamb: its first inlier from the opening outward, or its edge column's boundary on the line.
  Eigen::Vector2d jamb[2];
  int column[2] = {g.left_column, g.right_column};
  bool found[2] = {false, false};
  const auto on_line_at = [&](const Eigen::Vector2d& xy) -> Eigen::Vector2d { return xy - (xy - mean).dot(normal) * normal; };
  for (int side = 0; side < 2; ++side) {
    for (const Sample& s : pts) {  // in walking order per side
      if (s.side != side || std::abs((s.xy - mean).dot(normal)) >= tolerance(s.xy)) continue;
      jamb[side] = on_line_at(s.xy);
      column[side] = s.column;
      found[side] = true;
      break;
    }
  }
  for (int side = 0; side < 2; ++side) {
    if (found[side]) continue;
    // The edge column's boundary, moved onto the line along its normal: a reveal seen at an angle, or
    // a leaf at its hinge, runs along the door normal from the jamb. Where the other jamb is on the
    // line, the boundary of this side that lies nearest it along the line: a leaf swung in past
    // square ends beyond its hinge, so its end would widen the opening by its overhang.
    const ColumnBoundary& e = c[static_cast<std::size_t>(column[side])];
    jamb[side] = on_line_at(Eigen::Vector2d(e.x_m, e.y_m));
    if (!found[1 - side]) continue;
    const Eigen::Vector2d outward = (jamb[side] - jamb[1 - side]).normalized();
    double nearest = (jamb[side] - jamb[1 - side]).dot(outward);
    const auto nearer = [&](const Eigen::Vector2d& xy) {
      const Eigen::Vector2d q = on_line_at(xy);
      const double t = (q - jamb[1 - side]).dot(outward);
      if (t > 0.0 && t < nearest) {
        nearest = t;
        jamb[side] = q;
      }
    };
    for (const Sample& s : pts) {
      if (s.side == side) nearer(s.xy);
    }
    // This side's boundaries out from the edge (a leaf seen at a slant, or along its length, whose
    // sparse boundaries take no part in the fit), fitted by a line: where it runs across the door
    // line (a leaf or a reveal along the normal), it meets the line where the leaf hangs, and the
    // opening starts there if that is nearer. A leaf swung in past square, seen from the other
    // side, leans away from the opening; its thickness hangs into it at the hinge, hidden behind
    // the jamb, and every boundary on its face projects wide of that (negatives_00409 of seed 51).
    const int step = side == 0 ? -1 : +1;
    const Eigen::Vector2d from(e.x_m, e.y_m);
    // The side's boundaries (the leaf's, or a reveal's), in walking order; twice over (their
    // centroid, then their scatter about it), with no buffer.
    const auto each = [&](const auto& use) {
      for (long k = column[side]; k >= 0 && k < n; k += step) {
        const ColumnBoundary& b = c[static_cast<std::size_t>(k)];
        if (!b.valid) continue;
        const Eigen::Vector2d xy(b.x_m, b.y_m);
        if ((xy - from).norm() > p.run_m) break;
        use(xy);
      }
    };
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    each([&](const Eigen::Vector2d& xy) {
      nearer(xy);
      sum += xy;
      ++count;
    });
    if (count < 5) continue;
    const Eigen::Vector2d centroid = sum / static_cast<double>(count);
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    each([&](const Eigen::Vector2d& xy) { cov += (xy - centroid) * (xy - centroid).transpose(); });
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d dir = eig.eigenvectors().col(1);
    const double across = dir.dot(normal);
    if (std::abs(across) < std::cos(0.25 * std::numbers::pi)) continue;  // more along the line than across it: no leaf at its hinge
    // Where the leaf hangs: on the door line (the near face) for one swung out, towards the chair;
    // hinge_depth_m behind it for one swung in, behind the wall (run on to the line, a leaf past
    // square would lean in by the wall's thickness times its overhang's slope).
    const double behind = (centroid - mean).dot(normal);
    nearer(centroid + (((behind > 0.0 ? p.hinge_depth_m : 0.0) - behind) / across) * dir);
  }
  const bool on_line = found[0] && found[1];
  g.left_m = jamb[0];
  g.right_m = jamb[1];
  g.left_column = column[0];
  g.right_column = column[1];
  return on_line;
}

Eigen::Vector2d wall_direction(const std::vector<ColumnBoundary>& c, int edge, int step, const Eigen::Vector2d& from,
                               double run_m, int* end_column) {
  // A wall beside the jamb covers many columns within the run; a few scattered boundaries are a
  // surface seen nearly edge-on (a corridor's side wall past a jamb placed off it, at a grazing
  // angle), whose chord from the jamb can point anywhere.
  constexpr int kMinBoundaries = 5;
  if (end_column) *end_column = -1;
  Eigen::Vector2d farthest = from;
  bool reached = false;  // a boundary past half the run
  int n = 0;
  JambWalk walk(true);
  for (long k = static_cast<long>(edge) + step; k >= 0 && k < static_cast<long>(c.size()); k += step) {
    const ColumnBoundary& b = c[static_cast<std::size_t>(k)];
    if (!b.valid || b.sparse) continue;
    const Eigen::Vector2d xy(b.x_m, b.y_m);
    const double r = (xy - from).norm();
    const JambWalk::Step s = walk.next(r <= run_m);
    if (s == JambWalk::Step::kEnd) break;
    if (s == JambWalk::Step::kStray) continue;
    ++n;
    if (r > 0.5 * run_m) {
      farthest = xy;
      reached = true;
    }
    if (end_column) *end_column = static_cast<int>(k);
  }
  if (n < kMinBoundaries || !reached) return Eigen::Vector2d::Zero();
  return (farthest - from).normalized();
}

std::vector<DoorwayGap> find_gaps(const std::vector<ColumnBoundary>& c, const HistogramParams& p) {
  // A jamb pair of an ADA door at up to 45 deg lies within this depth of each other.
  constexpr double kMaxJambDepthDifference_m = 1.3;
  constexpr double kMinFirstPassWidth_m = 0.5;  // no door is narrower (the ADA minimum is 0.82 m) ...
  constexpr double kMaxFirstPassWidth_m = 1.8;  // ... or wider (the ADA maximum is 1.62 m)
  std::vector<DoorwayGap> gaps;
  const auto n = c.size();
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
  // Adds the gap between columns left and right; its width once refined (0 if not added).
  const auto add = [&](std::size_t left, std::size_t right, bool need_wall_line) {
    DoorwayGap gap{static_cast<int>(left), static_cast<int>(right), jamb(left, -1), jamb(right, +1)};
    if (!refine_to_door_line(gap, c, p.door_line) && need_wall_line) return 0.0;
    gap.left_wall_dir = wall_direction(c, gap.left_column, -1, gap.left_m, p.wall_run_m, &gap.left_wall_end);
    gap.right_wall_dir = wall_direction(c, gap.right_column, +1, gap.right_m, p.wall_run_m, &gap.right_wall_end);
    narrow_to_clear_opening(gap, c, p.passage_from_m, p.passage_depth_m, p.front_from_m);
    // Gaps beside one door (holes in a leaf's sparse returns) can settle on the same jambs.
    const bool repeated = std::any_of(gaps.begin(), gaps.end(), [&](const DoorwayGap& o) {
      return o.left_column == gap.left_column && o.right_column == gap.right_column;
    });
    if (!repeated) gaps.push_back(gap);
    return (gap.left_m - gap.right_m).norm();
  };
  std::vector<std::size_t> stepped_left, stepped_right;  // the jambs of the openings found by the first pass
  for (std::size_t left = 0; left + 1 < n; ++left) {
    const ColumnBoundary& bl = c[left];
    if (!bl.valid) continue;
    // An opening starts where the next column sees nothing standing, or something far behind.
    if (c[left + 1].valid && c[left + 1].x_m < bl.x_m + p.jump_m) continue;
    // It ends at the first column that steps near again, near enough to be the other jamb: from
    // `from` on, with `inside` the depth last seen through the opening (n if none does).
    const auto steps_near = [&](std::size_t from, double inside) {
      for (; from < n; ++from) {
        const ColumnBoundary& b = c[from];
        if (!b.valid) continue;
        if (b.x_m + p.jump_m < inside && b.x_m < bl.x_m + kMaxJambDepthDifference_m) break;
        inside = b.x_m;
      }
      return from;
    };
    const std::size_t right = steps_near(left + 1, 1e9);
    if (right >= n) break;  // the opening runs off the image: its other side is not seen
    // A jamb whose first-pass opening is too narrow to be a door's (the end of what is seen through
    // the opening beside a leaf swung in, paired with the other jamb) may still be one side of a
    // door in the second pass; so may one whose opening is too wide (a leaf swung in along the
    // other jamb, seen from the side, recedes from it in steps too small for a jamb, and the
    // opening runs on along the wall past it to whatever stands nearer).
    if (const double w = add(left, right, false); w >= kMinFirstPassWidth_m && w <= kMaxFirstPassWidth_m) {
      stepped_left.push_back(left);
      stepped_right.push_back(right);
    }
    // Where that end lies deeper than the jamb it pairs with, it may be what is seen through the
    // opening past a leaf swung in (the far wall of a short room, whose returns begin beyond a
    // shadow or a stretch of no return): the opening may also end at the next column that steps
    // near again, the other jamb.
    if (c[right].x_m > bl.x_m + p.jump_m) {
      if (const std::size_t other = steps_near(right + 1, c[right].x_m); other < n) add(left, other, false);
    }
    left = right - 1;
  }
  // Openings with a depth step on one side only: a leaf swung in along the other
  // jamb that nearly meets the far side recedes smoothly from that jamb. From the
  // stepped jamb, walking across the opening, it ends at the first boundary a
  // jump nearer than the deepest seen through it (on the leaf); refine_to_door_line
  // then walks along the wall line to the jamb. Both directions; starts the first
  // pass used for an opening of a door's width (0.5-1.8 m) are skipped, and so is a gap whose jambs
  // do not both end on a wall line, or that settles on known jambs.
  const auto stepped = [](const std::vector<std::size_t>& v, std::size_t k) { return std::find(v.begin(), v.end(), k) != v.end(); };
  for (const int dir : {-1, +1}) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t s0 = dir > 0 ? i : n - 1 - i;  // the stepped jamb
      const long next = static_cast<long>(s0) + dir;
      if (!c[s0].valid || next < 0 || next >= static_cast<long>(n)) continue;
      const ColumnBoundary& bn = c[static_cast<std::size_t>(next)];
      if (bn.valid && bn.x_m < c[s0].x_m + p.jump_m) continue;
      if (stepped(dir > 0 ? stepped_left : stepped_right, s0)) continue;
      double deepest = -1e9;
      long end = -1;
      for (long k = next; k >= 0 && k < static_cast<long>(n); k += dir) {
        const ColumnBoundary& b = c[static_cast<std::size_t>(k)];
        if (!b.valid) continue;
        if (b.x_m + p.jump_m < deepest && b.x_m < c[s0].x_m + kMaxJambDepthDifference_m) {
          end = k;
          break;
        }
        deepest = std::max(deepest, b.x_m);
      }
      if (end < 0) continue;  // its other side is not seen
      const auto e = static_cast<std::size_t>(end);
      add(std::min(s0, e), std::max(s0, e), true);
    }
  }
  return gaps;
}

}  // namespace copilot
