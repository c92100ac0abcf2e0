#include "stack/perception/door_validation.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, DoorValidationParams& p) {
  r.field("min_width_m", p.min_width_m);
  r.field("max_width_m", p.max_width_m);
  r.field("max_yaw_rad", p.max_yaw_rad);
  r.field("free_depth_m", p.free_depth_m);
  r.field("min_free_fraction", p.min_free_fraction);
  r.field("floor_height_m", p.floor_height_m);
  r.field("ceiling_height_m", p.ceiling_height_m);
  r.field("min_obstacle_height_m", p.min_obstacle_height_m);
  r.field("obstacle_depth_m", p.obstacle_depth_m);
  r.field("thin_obstacle_fraction", p.thin_obstacle_fraction);
  r.field("edge_margin_fraction", p.edge_margin_fraction);
  r.field("thin_obstacle_lead_m", p.thin_obstacle_lead_m);
  r.field("max_wall_angle_rad", p.max_wall_angle_rad);
  r.field("edge_columns", p.edge_columns);
  r.field("corridor_margin_m", p.corridor_margin_m);
  r.field("unseen_edge_margin_m", p.unseen_edge_margin_m);
  r.field("unseen_edge_columns", p.unseen_edge_columns);
  r.field("unseen_edge_step_m", p.unseen_edge_step_m);
  r.field("view_edge_inside_m", p.view_edge_inside_m);
  r.field("low_jamb_skip_columns", p.low_jamb_skip_columns);
  r.field("low_jamb_columns", p.low_jamb_columns);
  r.field("low_jamb_depth_m", p.low_jamb_depth_m);
  r.field("low_jamb_behind_m", p.low_jamb_behind_m);
  r.field("low_jamb_rows", p.low_jamb_rows);
  r.field("low_jamb_max_height_m", p.low_jamb_max_height_m);
  r.field("wall_end_columns", p.wall_end_columns);
  r.field("wall_end_rows", p.wall_end_rows);
  r.field("wall_end_past_m", p.wall_end_past_m);
  r.field("fade_min_depth_m", p.fade_min_depth_m);
  r.field("fade_columns", p.fade_columns);
  r.field("fade_height_fraction", p.fade_height_fraction);
  r.field("fade_past_m", p.fade_past_m);
  r.ensure(p.fade_columns >= 0, "fade_columns", "must be >= 0 (0: no faded-wall test)");
  r.ensure(p.fade_height_fraction > 0.0 && p.fade_height_fraction <= 1.0, "fade_height_fraction", "must be in (0, 1]");
  r.ensure(p.fade_past_m >= 0.0, "fade_past_m", "must be >= 0");
  r.ensure(p.fade_min_depth_m >= 0.0, "fade_min_depth_m", "must be >= 0");
  r.ensure(p.unseen_edge_columns >= 1, "unseen_edge_columns", "must be >= 1 (the columns inside a jamb that must see nothing past it)");
  r.ensure(p.view_edge_inside_m >= 0.0 && p.view_edge_inside_m <= 0.5, "view_edge_inside_m", "must be in [0, 0.5] (0: no view-edge test)");
  r.ensure(p.wall_end_columns >= 0, "wall_end_columns", "must be >= 0 (0: no wall-end test)");
  r.ensure(p.wall_end_rows >= 1, "wall_end_rows", "must be >= 1");
  r.ensure(p.low_jamb_columns >= 0, "low_jamb_columns", "must be >= 0 (0: no low-jamb test)");
  r.ensure(p.low_jamb_skip_columns >= 0, "low_jamb_skip_columns", "must be >= 0");
  r.ensure(p.low_jamb_rows >= 1, "low_jamb_rows", "must be >= 1");
  r.ensure(p.low_jamb_depth_m > 0.0 && p.low_jamb_behind_m > p.low_jamb_depth_m, "low_jamb_behind_m",
           "must exceed low_jamb_depth_m > 0");
  r.ensure(p.min_width_m > 0.0 && p.min_width_m < p.max_width_m, "max_width_m", "must exceed min_width_m > 0");
  r.ensure(p.max_yaw_rad > 0.0 && p.max_yaw_rad < 1.58, "max_yaw_rad", "must be in (0, pi/2)");
  r.ensure(p.min_free_fraction >= 0.0 && p.min_free_fraction <= 1.0, "min_free_fraction", "must be in [0, 1]");
}

namespace {

// A door wall runs on past the wall run beside its jamb; a corridor's side wall, seen from in
// front of its mouth, ends there: its end face runs along a slanted "door line" for the wall's
// thickness, and past it the columns look beyond that line (at the floor and whatever stands
// behind). True where most of the wall_end_columns past `end` (by `step`) that show anything show
// wall_end_rows pixels wall_end_past_m or more beyond where their ray crosses the door line,
// extended from `jamb` along `outward`. Columns out of every sensor's view, or on a wall that
// returns nothing, show nothing beyond and are no evidence.
bool wall_ends(const FusedDepth& d, int end, int step, const Eigen::Vector2d& jamb, const Eigen::Vector2d& outward,
               const DoorValidationParams& p) {
  if (end < 0) return false;
  int judged = 0, past = 0;
  for (int k = 1; k <= p.wall_end_columns; ++k) {
    const int u = end + step * k;
    if (u < 0 || u >= d.width) break;
    // The ray x (1, s) meets jamb + t outward at t = (s jamb.x - jamb.y) / (outward.y - s outward.x).
    const double s = d.y_at(u, 1.0);
    const double den = outward.y() - s * outward.x();
    if (std::abs(den) < 1e-6) continue;
    const double t = (s * jamb.x() - jamb.y()) / den;
    const double x_line = jamb.x() + t * outward.x();
    if (t < 0.0 || x_line <= 0.0) continue;
    int seen = 0, beyond = 0;
    for (int v = 0; v < d.height; ++v) {
      const float x = d.at(u, v);
      if (x <= 0.0f) continue;
      ++seen;
      beyond += x > x_line + p.wall_end_past_m ? 1 : 0;
    }
    if (seen < p.wall_end_rows) continue;
    ++judged;
    past += beyond >= p.wall_end_rows ? 1 : 0;
  }
  return judged > 0 && 2 * past > judged;
}

// A doorway is an opening in a wall: beside at least one jamb the boundaries
// run along the door line, and the wall does not end there; a corridor's side
// walls do not, and free-standing posts (table legs) have no wall at all. Where
// one jamb lies at the image edge (nothing seen beside it), a door leaf swung
// towards the chair from the other jamb (against the door normal) shows the
// door instead.
bool walls_beside(const DoorwayGap& g, const Eigen::Vector2d& normal, const FusedDepth& d, const DoorValidationParams& p) {
  const Eigen::Vector2d line = (g.left_m - g.right_m).normalized();  // right jamb to left jamb
  const double min_cos = std::cos(p.max_wall_angle_rad);
  const bool left_at_edge = g.left_wall_dir.isZero() && g.left_column < p.edge_columns;
  const bool right_at_edge = g.right_wall_dir.isZero() && g.right_column >= d.width - p.edge_columns;
  struct Side {
    Eigen::Vector2d dir, along;  // the wall's run, and the line pointing away from the opening
    bool other_at_edge;
    int end, step;
    Eigen::Vector2d jamb;
  };
  int aligned = 0;
  for (const Side& s : {Side{g.left_wall_dir, line, right_at_edge, g.left_wall_end, -1, g.left_m},
                        Side{g.right_wall_dir, -line, left_at_edge, g.right_wall_end, +1, g.right_m}}) {
    if (s.dir.isZero()) continue;
    if (s.dir.dot(s.along) > min_cos) {
      aligned += wall_ends(d, s.end, s.step, s.jamb, s.along, p) ? 0 : 1;
    } else if (s.other_at_edge && -s.dir.dot(normal) > min_cos) {
      ++aligned;
    }
  }
  return aligned > 0;
}

// A surface nearer a sensor than its minimum range (along its optical axis) returns nothing, so a
// wall or cabinet face the chair stands close to ends, in I_D, where it crosses that range: its
// boundary stops there, with nothing seen past it, and no edge of the world. A jamb that lies at
// a sensor's minimum range with nothing farther seen in the columns just inside it is such an end.
bool unseen_edge(const DoorwayGap& g, const FusedDepth& d, const DoorValidationParams& p) {
  const std::size_t sensors =
      std::min({d.sensor_origins_vehicle_m.size(), d.sensor_axes_vehicle.size(), d.sensor_min_range_m.size()});
  const auto at_min_range_of = [&](const Eigen::Vector2d& jamb_F, std::size_t k) {
    const Eigen::Vector2d jamb = jamb_F + d.origin_vehicle_m.head<2>();
    const double z = (jamb - d.sensor_origins_vehicle_m[k].head<2>()).dot(d.sensor_axes_vehicle[k].head<2>());
    return z > 0.0 && z < d.sensor_min_range_m[k] + p.unseen_edge_margin_m;
  };
  // At the minimum range of the sensor that saw most of its column (the fused image keeps each
  // pixel's nearer point). Most jambs are far from every sensor's: their columns are not read.
  const auto at_min_range = [&](const Eigen::Vector2d& jamb_F, int u) {
    bool near = false;
    for (std::size_t k = 0; k < sensors; ++k) near = near || at_min_range_of(jamb_F, k);
    if (!near || u < 0 || u >= d.width) return false;
    std::array<int, 256> votes{};  // FusedDepth::sensor is one byte per pixel
    for (int v = 0; v < d.height; ++v) {
      const auto i = static_cast<std::size_t>(v * d.width + u);
      if (d.x_m[i] > 0.0f && i < d.sensor.size()) ++votes[d.sensor[i]];
    }
    const auto k = static_cast<std::size_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    return k < sensors && at_min_range_of(jamb_F, k);
  };
  // Columns [from, to) of I_D return nothing beyond the jamb (at forward distance x).
  const auto nothing_past = [&](int from, int to, double x) {
    for (int u = std::max(0, from); u < std::min(d.width, to); ++u)
      for (int v = 0; v < d.height; ++v)
        if (d.at(u, v) > x + p.unseen_edge_step_m) return false;
    return true;
  };
  const int k = p.unseen_edge_columns;
  return (at_min_range(g.left_m, g.left_column) && nothing_past(g.left_column + 1, g.left_column + 1 + k, g.left_m.x())) ||
         (at_min_range(g.right_m, g.right_column) && nothing_past(g.right_column - k, g.right_column, g.right_m.x()));
}

// Column u's returns in the obstacle band (floor_height_m to ceiling_height_m above the floor),
// into `band`: what the ray trace and the faded-wall test read.
void band_returns(const FusedDepth& d, int u, const DoorValidationParams& p, double floor_z_F, std::vector<float>& band) {
  band.clear();
  for (int v = 0; v < d.height; ++v) {
    const float x = d.at(u, v);
    if (x <= 0.0f) continue;
    const double h = d.z_at(v, x) - floor_z_F;
    if (h >= p.floor_height_m && h <= p.ceiling_height_m) band.push_back(x);
  }
}

// A wall receding from the chair fades out as it passes the sensors' range: its columns return
// less and less of its height (its top and bottom, farther, go first) and then nothing, with no
// edge of the world there. A jamb fade_min_depth_m or more off, on a wall that comes nearer
// outward from it, whose column shows under fade_height_fraction of the most height any of the
// fade_columns outward shows, with nothing seen fade_past_m or more past it just inside it (in the
// unseen_edge_columns: the fading wall itself may show a little farther), is such a fade, not an
// edge. "It" past the gate: the jamb column's own median depth. Near the 4 m range nothing can be
// seen 0.3 m past a jamb, so there the height ratio carries the verdict.
bool faded_wall(const DoorwayGap& g, const FusedDepth& d, const DoorValidationParams& p, double floor_z_F) {
  if (p.fade_columns <= 0) return false;
  // Column u's median in-band depth and the height of its pixels within obstacle_depth_m of it.
  std::vector<float> band;
  const auto look = [&](int u, double& x, double& height) {
    band_returns(d, u, p, floor_z_F, band);
    if (band.empty()) return false;
    std::nth_element(band.begin(), band.begin() + static_cast<std::ptrdiff_t>(band.size() / 2), band.end());
    x = band[band.size() / 2];
    height = 0.0;
    for (const float xv : band) height += std::abs(xv - x) < p.obstacle_depth_m ? xv / d.fy_px : 0.0;
    return true;
  };
  const auto faded = [&](int jamb_u, int outward, double jamb_x) {
    double x = 0.0, h = 0.0;
    if (jamb_x < p.fade_min_depth_m || jamb_u < 0 || jamb_u >= d.width || !look(jamb_u, x, h)) return false;
    double tallest = 0.0;
    int seen = 0, nearer = 0;
    for (int k = 1; k <= p.fade_columns; ++k) {
      const int u = jamb_u + outward * k;
      double xk = 0.0, hk = 0.0;
      if (u < 0 || u >= d.width || !look(u, xk, hk)) continue;
      ++seen;
      tallest = std::max(tallest, hk);
      nearer += xk < x ? 1 : 0;
    }
    if (seen == 0 || 2 * nearer <= seen || h >= p.fade_height_fraction * tallest) return false;
    for (int k = 1; k <= p.unseen_edge_columns; ++k) {  // nothing seen just inside well past the jamb
      const int u = jamb_u - outward * k;
      if (u < 0 || u >= d.width) break;
      for (int v = 0; v < d.height; ++v)
        if (d.at(u, v) > x + p.fade_past_m) return false;
    }
    return true;
  };
  return faded(g.left_column, -1, g.left_m.x()) || faded(g.right_column, 1, g.right_m.x());
}

// Close to the chair a band between the two sensors' views sees nothing, and a wall seen by one
// sensor starts in I_D at the edge of its view, with no edge of the world there: the wall may run
// on into the band, and the opening measures too wide (by up to 0.35 m at 1-1.5 m) or an
// impassable gap passes. A jamb is such a view edge where the opening just inside it is in no
// sensor's view at any height, while the wall just outside it is.
bool view_edge(const DoorwayGap& g, const FusedDepth& d, const DoorValidationParams& p) {
  if (p.view_edge_inside_m <= 0.0 || d.sensor_views.empty()) return false;
  // How many of the heights 0.3, 0.4 ... 1.5 m above the floor at F ground point xy some sensor sees.
  const auto heights_seen = [&](const Eigen::Vector2d& xy_F) {
    int n = 0;
    for (int i = 0; i <= 12; ++i) {
      const Eigen::Vector3d p_vehicle(xy_F.x() + d.origin_vehicle_m.x(), xy_F.y() + d.origin_vehicle_m.y(), 0.3 + 0.1 * i);
      n += std::any_of(d.sensor_views.begin(), d.sensor_views.end(), [&](const SensorView& v) { return v.sees(p_vehicle); }) ? 1 : 0;
    }
    return n;
  };
  const Eigen::Vector2d across = g.right_m - g.left_m;
  if (across.norm() < 1e-6) return false;
  const Eigen::Vector2d step = p.view_edge_inside_m * across.normalized();  // left jamb towards the right
  const auto at_edge = [&](const Eigen::Vector2d& jamb, const Eigen::Vector2d& inward) {
    return heights_seen(jamb + inward) == 0 && heights_seen(jamb - inward) > 0;
  };
  return at_edge(g.left_m, step) || at_edge(g.right_m, -step);
}

// Furniture is not a doorway: a wall's edge rises past the top of the view, so above a jamb's
// highest pixel nothing is seen behind it. A chair's back or a file cabinet standing in front of a
// wall ends at its top, and the wall shows above it, farther. Low where most of the columns just
// outside the opening show that. What is seen behind counts only where some sensor would have
// returned the jamb's surface, had it been there: a sensor beside F sees past the jamb what F's ray
// would meet on the wall, and where no sensor returns the wall (in the border of a sensor's image
// where the unit returns nothing, where the two views meet) that look past the jamb fills F's pixel.
bool low_jamb(const DoorwayGap& g, const FusedDepth& d, const DoorValidationParams& p, double floor_z_F) {
  // Clear of a sensor's border by this much more: its edge is ragged, and I_D places every other
  // pixel of a sensor's, so near that edge F's pixels are filled from the other sensor's looks too.
  constexpr double kBorderMargin_px = 8.0;
  const auto returned_at = [&](int u, int v, double jamb_x) {
    if (d.sensor_views.empty()) return true;  // no sensor known: F's own ray
    const Eigen::Vector3d q = d.origin_vehicle_m + Eigen::Vector3d(jamb_x, d.y_at(u, jamb_x), d.z_at(v, jamb_x));
    return std::any_of(d.sensor_views.begin(), d.sensor_views.end(),
                       [&](const SensorView& s) { return s.returns(q, kBorderMargin_px); });
  };
  // One column: 1 low, 0 not, -1 no verdict (too little at the jamb's depth above the floor: the
  // column looks through the opening, or between the sensors' views).
  const auto low_column = [&](int u, double jamb_x) {
    int top = -1, at_jamb = 0;  // the highest row at the jamb's depth, above the floor band
    for (int v = 0; v < d.height; ++v) {
      const float x = d.at(u, v);
      if (x <= 0.0f || std::abs(x - jamb_x) > p.low_jamb_depth_m || d.z_at(v, x) - floor_z_F < p.floor_height_m) continue;
      if (top < 0) top = v;
      ++at_jamb;
    }
    if (at_jamb < p.low_jamb_rows) return -1;
    if (d.z_at(top, jamb_x) - floor_z_F >= p.low_jamb_max_height_m) return 0;
    int behind = 0;
    for (int v = 0; v < top && behind < p.low_jamb_rows; ++v) {
      behind += d.at(u, v) >= jamb_x + p.low_jamb_behind_m && returned_at(u, v, jamb_x) ? 1 : 0;
    }
    return behind >= p.low_jamb_rows ? 1 : 0;
  };
  const auto low_side = [&](int first, int step, double jamb_x) {
    int low = 0, judged = 0;
    for (int k = 0; k < p.low_jamb_columns; ++k) {
      const int u = first + step * (p.low_jamb_skip_columns + k);
      if (u < 0 || u >= d.width) break;
      const int verdict = low_column(u, jamb_x);
      if (verdict < 0) continue;
      ++judged;
      low += verdict;
    }
    return judged > 0 && 2 * low > judged;
  };
  return low_side(g.left_column, -1, g.left_m.x()) || low_side(g.right_column, 1, g.right_m.x());
}

// One ray-traced column of an opening: did something stand in the passage, and
// where along the door line (0 at the left jamb, 1 at the right).
struct TracedColumn {
  int u;
  bool blocked;
  double along;
};

DoorCandidate validate_gap(const DoorwayGap& g, const FusedDepth& d, const DoorValidationParams& p, double floor_z_F,
                           std::vector<TracedColumn>& traced) {
  traced.clear();
  const Eigen::Vector2d origin = d.origin_vehicle_m.head<2>();
  DoorCandidate c;
  DoorDetection& door = c.door;
  door.left_m = g.left_m + origin;
  door.right_m = g.right_m + origin;
  const Eigen::Vector2d across = g.left_m - g.right_m;  // right jamb to left jamb
  door.width_m = across.norm();
  door.centre_m = 0.5 * (door.left_m + door.right_m);
  door.normal = Eigen::Vector2d(across.y(), -across.x()).normalized();  // rotate -90 deg: away from the chair
  if (door.normal.x() < 0.0) door.normal = -door.normal;
  door.yaw_rad = std::atan2(door.normal.y(), door.normal.x());
  if (door.width_m < p.min_width_m) {
    c.rejection = DoorRejection::kTooNarrow;
  } else if (door.width_m > p.max_width_m) {
    c.rejection = DoorRejection::kTooWide;
  } else if (std::abs(door.yaw_rad) > p.max_yaw_rad) {
    c.rejection = DoorRejection::kYaw;
  } else if (!walls_beside(g, door.normal, d, p)) {
    c.rejection = DoorRejection::kNoWall;
  } else if (unseen_edge(g, d, p)) {
    c.rejection = DoorRejection::kUnseenEdge;
  } else if (low_jamb(g, d, p, floor_z_F)) {
    c.rejection = DoorRejection::kLowJamb;
  } else if (view_edge(g, d, p)) {
    c.rejection = DoorRejection::kViewEdge;
  } else if (faded_wall(g, d, p, floor_z_F)) {
    c.rejection = DoorRejection::kFadedWall;
  } else {
    // Ray trace through the opening: every column between the jambs must see
    // nothing standing closer than one chair length past the sill line.
    // An obstacle is something with height: isolated flying pixels at the
    // jambs' edges (mixed depths between jamb and background) do not block.
    int free = 0, total = 0, thin = 0, middle = 0;
    const int span = g.right_column - g.left_column;
    const int margin = static_cast<int>(p.edge_margin_fraction * span);
    std::vector<float> band;
    band.reserve(static_cast<std::size_t>(d.height));
    for (int u = g.left_column + 1; u < g.right_column; ++u) {
      const double t = static_cast<double>(u - g.left_column) / (g.right_column - g.left_column);
      const Eigen::Vector2d sill = g.left_m + t * (g.right_m - g.left_m);  // F frame
      band_returns(d, u, p, floor_z_F, band);
      std::sort(band.begin(), band.end());
      double nearest = 1e9;
      for (std::size_t i = 0, j = 0; i < band.size(); ++i) {
        // Pixels within obstacle_depth_m behind band[i], and the height they stand.
        while (j < band.size() && band[j] < band[i] + p.obstacle_depth_m) ++j;
        double height = 0.0;
        for (std::size_t k = i; k < j; ++k) height += band[k] / d.fy_px;
        if (height >= p.min_obstacle_height_m) {
          nearest = band[i];
          break;
        }
      }
      // Past the sill by free_depth_m along the door normal, measured along the ray's forward axis.
      const double needed = sill.x() + p.free_depth_m * door.normal.x();
      double along = t;
      if (nearest <= needed) {
        // What stops the ray blocks the passage only if it stands in it, between the jambs: a reveal
        // or a leaf at its hinge, seen through the opening's edge columns, stands beside it.
        along = (Eigen::Vector2d(nearest, d.y_at(u, nearest)) - g.left_m).dot(g.right_m - g.left_m) /
                (door.width_m * door.width_m);
        if (along <= p.corridor_margin_m / door.width_m || along >= 1.0 - p.corridor_margin_m / door.width_m) continue;
      }
      ++total;
      free += nearest > needed ? 1 : 0;
      traced.push_back({u, nearest <= needed, along});
      if (u > g.left_column + margin && u < g.right_column - margin) {
        ++middle;
        int inside = 0;
        for (const float x : band) inside += (x > sill.x() - p.thin_obstacle_lead_m && x < needed) ? 1 : 0;
        thin += inside >= 1 ? 1 : 0;
      }
    }
    if (middle > 0 && thin >= p.thin_obstacle_fraction * middle) free = 0;
    if (total == 0 || free < p.min_free_fraction * total) c.rejection = DoorRejection::kBlocked;
  }
  return c;
}

}  // namespace

std::vector<DoorCandidate> validate_doors(const std::vector<DoorwayGap>& gaps, const FusedDepth& d,
                                          const DoorValidationParams& p, double floor_z_F) {
  std::vector<DoorCandidate> out;
  std::vector<TracedColumn> traced, retraced;
  for (const DoorwayGap& g : gaps) {
    DoorCandidate c = validate_gap(g, d, p, floor_z_F, traced);
    // What stops a ray inside the passage narrows the clear opening from its nearer jamb: a leaf
    // open short of square leans over the opening past the sill, and one swung towards the chair
    // and seen at a grazing angle leaves too few returns to be a column boundary, but enough to
    // stop the ray trace. The opening between the nearest such stops is validated again: a valid
    // one takes its width and centre from it, and one blocked only there is valid if that is.
    if ((c.rejection == DoorRejection::kNone || c.rejection == DoorRejection::kBlocked) && !traced.empty()) {
      std::size_t l = 0, r = traced.size();  // the narrowed opening's columns: traced[l, r)
      double left_t = 0.0, right_t = 1.0;
      for (std::size_t i = 0; i < traced.size(); ++i) {
        if (!traced[i].blocked) continue;
        if (traced[i].along < 0.5 && traced[i].along > left_t) {
          left_t = traced[i].along;
          l = std::max(l, i + 1);
        } else if (traced[i].along >= 0.5 && traced[i].along < right_t) {
          right_t = traced[i].along;
          r = std::min(r, i);
        }
      }
      if (right_t <= left_t || r <= l) {
        c.rejection = DoorRejection::kBlocked;  // stopped on both sides of the middle: nothing clear between
      } else if (l > 0 || r < traced.size()) {
        DoorwayGap narrowed = g;
        const Eigen::Vector2d across = g.right_m - g.left_m;
        narrowed.left_m = g.left_m + left_t * across;
        narrowed.right_m = g.left_m + right_t * across;
        if (l > 0) narrowed.left_column = traced[l - 1].u;
        if (r < traced.size()) narrowed.right_column = traced[r].u;
        DoorCandidate again = validate_gap(narrowed, d, p, floor_z_F, retraced);
        if (c.rejection == DoorRejection::kNone || again.rejection == DoorRejection::kNone) c = again;
      }
    }
    out.push_back(c);
  }
  return out;
}

std::optional<DoorDetection> nearest_door(const std::vector<DoorCandidate>& candidates) {
  std::optional<DoorDetection> best;
  for (const auto& c : candidates) {
    if (c.rejection != DoorRejection::kNone) continue;
    if (!best || c.door.centre_m.norm() < best->centre_m.norm()) best = c.door;
  }
  return best;
}

}  // namespace copilot
