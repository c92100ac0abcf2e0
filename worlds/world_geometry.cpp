#include "worlds/world_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace copilot::worlds {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Isometry3d pose_at(const Eigen::Vector3d& centre, double yaw_rad = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(centre);
  T.rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return T;
}

class Builder {
 public:
  explicit Builder(WorldGeometry& g) : g_(g) {}

  // An axis-aligned box from corner lo to corner hi (skipped if degenerate).
  void box(const std::string& name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Material m) {
    const Eigen::Vector3d size = hi - lo;
    if ((size.array() <= 1e-6).any()) return;
    g_.parts.push_back({name, Part::Shape::kBox, size, pose_at(0.5 * (lo + hi)), m, false});
  }
  // A box of the given size centred at (x, y, z) and turned by yaw about z.
  void box_at(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double yaw_rad,
              Material m) {
    g_.parts.push_back({name, Part::Shape::kBox, size, pose_at(centre, yaw_rad), m, false});
  }
  void cylinder(const std::string& name, const Eigen::Vector2d& xy, double radius, double height, Material m) {
    g_.parts.push_back({name, Part::Shape::kCylinder, {radius, radius, height},
                        pose_at({xy.x(), xy.y(), 0.5 * height}), m, false});
  }

 private:
  WorldGeometry& g_;
};

// Places one leaf of a hinged door. The pivot is on the leaf's swing-side face
// at the jamb; d points from the hinge to the free edge, n across the leaf's thickness.
void hinged_leaf(Builder& b, const std::string& name, const Scenario& s, double side, double leaf_w_m) {
  const Doorway& dw = s.doorway;
  const Door& d = s.door;
  const double t = d.leaf_thickness_m;
  const double a = d.open_angle_deg * kDeg;
  const double sx = d.swing == Swing::kIn ? 1.0 : -1.0;
  const double stop_near = 0.5 * (s.wall.thickness_m - dw.stop_thickness_m);
  const double stop_far = stop_near + dw.stop_thickness_m;
  const Eigen::Vector2d pivot(d.swing == Swing::kIn ? stop_far + t : stop_near - t, side * 0.5 * dw.width_m);
  const Eigen::Vector2d dir(sx * std::sin(a), -side * std::cos(a));
  const Eigen::Vector2d across(-sx * std::cos(a), -side * std::sin(a));
  const Eigen::Vector2d c = pivot + 0.5 * leaf_w_m * dir + 0.5 * t * across;
  const double h = dw.header_height_m - 0.015;
  b.box_at(name, {c.x(), c.y(), 0.01 + 0.5 * h}, {leaf_w_m, t, h}, std::atan2(dir.y(), dir.x()),
           d.glass_leaf ? Material::kGlass : d.material);
}

void doorway_layout(Builder& b, const Scenario& s, WorldGeometry& g) {
  const Wall& w = s.wall;
  const Doorway& dw = s.doorway;
  const Door& door = s.door;
  const double T = w.thickness_m;
  const double H = w.height_m;
  const double half = 0.5 * dw.width_m;          // to the face of the stop
  const double jamb = half + dw.stop_depth_m;    // to the face of the jamb
  const double hdr = dw.header_height_m;
  const double fw = dw.frame_width_m;
  const double fp = dw.frame_protrusion_m;
  const double side_h = door.hinge == HingeSide::kLeft ? 1.0 : -1.0;
  const bool sidelight = door.sidelight_width_m > 0.0;

  // Wall segments either side; a sidelight (on the hinge side) sits in the wall beside the opening.
  for (double side : {1.0, -1.0}) {
    const std::string tag = side > 0 ? "left" : "right";
    double start = jamb;
    if (sidelight && side == side_h) {
      const double y0 = jamb + fw;
      const double y1 = y0 + door.sidelight_width_m;
      const auto ys = [&](double a, double c) { return std::pair{std::min(side * a, side * c), std::max(side * a, side * c)}; };
      const auto [m0, m1] = ys(jamb, y0);
      b.box("sidelight_mullion", {0.0, m0, 0.0}, {T, m1, H}, dw.material);
      const auto [p0, p1] = ys(y0, y1);
      b.box("sidelight_pane", {0.5 * T - 0.005, p0, 0.1}, {0.5 * T + 0.005, p1, hdr},
            door.glass_sidelight ? Material::kGlass : door.material);
      b.box("sidelight_sill", {0.0, p0, 0.0}, {T, p1, 0.1}, w.material);
      b.box("sidelight_head", {0.0, p0, hdr}, {T, p1, H}, w.material);
      start = y1;
    }
    const double lo = side > 0 ? start : -0.5 * w.length_m;
    const double hi = side > 0 ? 0.5 * w.length_m : -start;
    b.box("wall_" + tag, {0.0, lo, 0.0}, {T, hi, H}, w.material);
    // Casing on both faces and the door stop along the jamb.
    const double c0 = side > 0 ? jamb : -jamb - fw;
    const double c1 = side > 0 ? jamb + fw : -jamb;
    b.box("casing_near_" + tag, {-fp, c0, 0.0}, {0.0, c1, hdr + fw}, dw.material);
    b.box("casing_far_" + tag, {T, c0, 0.0}, {T + fp, c1, hdr + fw}, dw.material);
    const double s0 = side > 0 ? half : -jamb;
    const double s1 = side > 0 ? jamb : -half;
    const double x0 = 0.5 * (T - dw.stop_thickness_m);
    b.box("stop_" + tag, {x0, s0, 0.0}, {x0 + dw.stop_thickness_m, s1, hdr}, dw.material);
  }
  b.box("header", {0.0, -jamb, hdr}, {T, jamb, H}, w.material);
  b.box("casing_near_head", {-fp, -jamb - fw, hdr}, {0.0, jamb + fw, hdr + fw}, dw.material);
  b.box("casing_far_head", {T, -jamb - fw, hdr}, {T + fp, jamb + fw, hdr + fw}, dw.material);

  switch (door.type) {
    case DoorType::kNone: break;
    case DoorType::kHinged: hinged_leaf(b, "door_leaf_0", s, side_h, dw.width_m); break;
    case DoorType::kDouble:
      hinged_leaf(b, "door_leaf_0", s, 1.0, 0.5 * dw.width_m);
      hinged_leaf(b, "door_leaf_1", s, -1.0, 0.5 * dw.width_m);
      break;
    case DoorType::kSliding: {
      const double t = door.leaf_thickness_m;
      const double yc = side_h * door.open_fraction * dw.width_m;
      b.box("door_leaf_0", {-fp - 0.02 - t, yc - half - 0.03, 0.01}, {-fp - 0.02, yc + half + 0.03, hdr},
            door.glass_leaf ? Material::kGlass : door.material);
      break;
    }
  }

  const BeyondSpace& by = s.beyond;
  switch (by.type) {
    case Beyond::kOpen: break;
    case Beyond::kRoom: {
      const double x_back = T + by.depth_m;
      const double hw = 0.5 * by.width_m;
      b.box("room_back_wall", {x_back, -hw - 0.1, 0.0}, {x_back + 0.1, hw + 0.1, H}, by.material);
      b.box("room_wall_left", {T, hw, 0.0}, {x_back, hw + 0.1, H}, by.material);
      b.box("room_wall_right", {T, -hw - 0.1, 0.0}, {x_back, -hw, H}, by.material);
      break;
    }
    case Beyond::kCorridor: {
      const double x_far = T + by.depth_m;
      b.box("corridor_far_wall", {x_far, -0.5 * w.length_m, 0.0}, {x_far + 0.1, 0.5 * w.length_m, H}, by.material);
      break;
    }
    case Beyond::kObstruction: {
      const Eigen::Vector3d& sz = by.obstruction_size_m;
      b.box_at("obstruction", {by.obstruction_xy_m.x(), by.obstruction_xy_m.y(), 0.5 * sz.z()}, sz, 0.0, by.material);
      break;
    }
  }
  const double clear = s.clear_width_m();
  g.clear_opening = Polygon2::rectangle({0.0, -0.5 * clear}, {T, 0.5 * clear});
  if (door.type == DoorType::kHinged) {
    // A single leaf narrows the opening from its hinge side.
    const double off = side_h * 0.5 * (dw.width_m - clear);
    g.clear_opening = Polygon2::rectangle({0.0, -0.5 * clear - off}, {T, 0.5 * clear - off});
  } else if (door.type == DoorType::kSliding) {
    const double off = side_h * 0.5 * (dw.width_m - clear);
    g.clear_opening = Polygon2::rectangle({0.0, -0.5 * clear - off}, {T, 0.5 * clear - off});
  }
}

void clutter_part(Builder& b, const Clutter& c, std::size_t index) {
  const std::string base = "clutter_" + std::to_string(index) + "_" + name(c.kind);
  const double yaw = c.pose.z() * kDeg;
  const Eigen::Vector2d xy = c.pose.head<2>();
  const Eigen::Rotation2Dd R(yaw);
  const auto at = [&](double lx, double ly) { return Eigen::Vector2d(xy + R * Eigen::Vector2d(lx, ly)); };
  const auto sized = [&](Eigen::Vector3d preset) {
    for (int i = 0; i < 3; ++i) {
      if (c.size_m[i] > 0.0) preset[i] = c.size_m[i];
    }
    return preset;
  };
  switch (c.kind) {
    case ClutterKind::kBox:
    case ClutterKind::kFileCabinet: {
      const Eigen::Vector3d sz = c.kind == ClutterKind::kBox ? c.size_m : sized({0.62, 0.46, 1.32});
      b.box_at(base, {xy.x(), xy.y(), 0.5 * sz.z()}, sz, yaw, c.material);
      break;
    }
    case ClutterKind::kTable:
    case ClutterKind::kChair: {
      const bool table = c.kind == ClutterKind::kTable;
      const Eigen::Vector3d sz = sized(table ? Eigen::Vector3d(0.75, 1.4, 0.74) : Eigen::Vector3d(0.45, 0.45, 0.46));
      const double top_t = table ? 0.03 : 0.04;
      const double leg = table ? 0.05 : 0.035;
      b.box_at(base + "_top", {xy.x(), xy.y(), sz.z() - 0.5 * top_t}, {sz.x(), sz.y(), top_t}, yaw, c.material);
      int k = 0;
      for (double sx : {-1.0, 1.0}) {
        for (double sy : {-1.0, 1.0}) {
          const Eigen::Vector2d p = at(sx * (0.5 * sz.x() - leg), sy * (0.5 * sz.y() - leg));
          b.box_at(base + "_leg_" + std::to_string(k++), {p.x(), p.y(), 0.5 * (sz.z() - top_t)},
                   {leg, leg, sz.z() - top_t}, yaw, c.material);
        }
      }
      if (!table) {  // backrest along the chair's -x edge
        const Eigen::Vector2d p = at(-0.5 * sz.x() + 0.02, 0.0);
        b.box_at(base + "_back", {p.x(), p.y(), sz.z() + 0.225}, {0.04, sz.y(), 0.45}, yaw, c.material);
      }
      break;
    }
    case ClutterKind::kBin: {
      const double d = c.size_m.x() > 0.0 ? c.size_m.x() : 0.36;
      const double h = c.size_m.z() > 0.0 ? c.size_m.z() : 0.45;
      b.cylinder(base, xy, 0.5 * d, h, c.material);
      break;
    }
  }
}

}  // namespace

Polygon2 Part::footprint() const {
  const Eigen::Vector2d c = T_world_part.translation().head<2>();
  const Eigen::Vector3d x_axis = T_world_part.linear().col(0);
  const Eigen::Rotation2Dd R(std::atan2(x_axis.y(), x_axis.x()));
  std::vector<Eigen::Vector2d> v;
  if (shape == Shape::kCylinder) {
    for (int i = 0; i < 24; ++i) {
      const double a = 2.0 * std::numbers::pi * i / 24;
      v.push_back(c + size_m.x() * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  } else {
    const double hx = 0.5 * size_m.x();
    const double hy = 0.5 * size_m.y();
    for (const auto& corner : {Eigen::Vector2d(-hx, -hy), Eigen::Vector2d(hx, -hy), Eigen::Vector2d(hx, hy),
                               Eigen::Vector2d(-hx, hy)}) {
      v.push_back(c + R * corner);
    }
  }
  return Polygon2(std::move(v));
}

WorldGeometry build_world(const Scenario& s) {
  WorldGeometry g;
  Builder b(g);
  g.parts.push_back({"floor", Part::Shape::kBox, {30.0, 30.0, 0.1}, pose_at({0.0, 0.0, -0.05}), Material::kMatte, true});
  switch (s.layout) {
    case Layout::kDoorway: doorway_layout(b, s, g); break;
    case Layout::kCabinetGap:
      for (double side : {1.0, -1.0}) {
        b.box_at(side > 0 ? "cabinet_left" : "cabinet_right", {0.31, side * (0.5 * s.gap_m + 0.23), 0.66},
                 {0.62, 0.46, 1.32}, 0.0, Material::kMatte);
      }
      g.clear_opening = Polygon2::rectangle({0.0, -0.5 * s.gap_m}, {0.62, 0.5 * s.gap_m});
      break;
    case Layout::kTable:
      clutter_part(b, Clutter{ClutterKind::kTable, {0.4, 0.0, 0.0}, {0.75, s.gap_m + 0.1, 0.74}, Material::kMatte},
                   99);
      break;
    case Layout::kCorridor:
      for (double side : {1.0, -1.0}) {
        const double y = side * (0.5 * s.gap_m + 0.05);
        b.box_at(side > 0 ? "corridor_wall_left" : "corridor_wall_right", {3.0, y, 1.2}, {6.0, 0.1, 2.4}, 0.0,
                 Material::kMatte);
      }
      break;
  }
  for (std::size_t i = 0; i < s.clutter.size(); ++i) clutter_part(b, s.clutter[i], i);

  bool first = true;
  for (const auto& p : g.parts) {
    if (p.is_floor) continue;
    const AxisBox2 pb = p.footprint().bounds();
    if (first) {
      g.bounds = pb;
      first = false;
    } else {
      g.bounds.min_m = g.bounds.min_m.cwiseMin(pb.min_m);
      g.bounds.max_m = g.bounds.max_m.cwiseMax(pb.max_m);
    }
  }
  return g;
}

Eigen::Vector2d pedestrian_position(const Pedestrian& p, double t_s) {
  return pedestrian_position_along(p, std::max(0.0, t_s - p.start_time_s) * p.speed_mps);
}

Eigen::Vector2d pedestrian_position_along(const Pedestrian& p, double walked_m) {
  if (p.path_m.empty()) return Eigen::Vector2d::Zero();
  double remaining = std::max(0.0, walked_m);
  for (std::size_t i = 1; i < p.path_m.size(); ++i) {
    const Eigen::Vector2d seg = p.path_m[i] - p.path_m[i - 1];
    const double len = seg.norm();
    if (remaining <= len && len > 0.0) return p.path_m[i - 1] + seg * (remaining / len);
    remaining -= len;
  }
  return p.path_m.back();
}

}  // namespace copilot::worlds
