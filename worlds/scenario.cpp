#include "worlds/scenario.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "stack/core/yaml_params.h"

namespace copilot::worlds {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

template <class E, std::size_t N>
const char* lookup_name(E value, const std::pair<const char*, E> (&table)[N]) {
  for (const auto& [n, v] : table) {
    if (v == value) return n;
  }
  return "?";
}

const std::pair<const char*, Material> kMaterials[] = {
    {"matte", Material::kMatte}, {"dark", Material::kDark}, {"specular", Material::kSpecular}, {"glass", Material::kGlass}};
const std::pair<const char*, Layout> kLayouts[] = {{"doorway", Layout::kDoorway},
                                                   {"cabinet_gap", Layout::kCabinetGap},
                                                   {"table", Layout::kTable},
                                                   {"corridor", Layout::kCorridor}};
const std::pair<const char*, DoorType> kDoorTypes[] = {
    {"none", DoorType::kNone}, {"hinged", DoorType::kHinged}, {"double", DoorType::kDouble}, {"sliding", DoorType::kSliding}};
const std::pair<const char*, HingeSide> kHinges[] = {{"left", HingeSide::kLeft}, {"right", HingeSide::kRight}};
const std::pair<const char*, Swing> kSwings[] = {{"in", Swing::kIn}, {"out", Swing::kOut}};
const std::pair<const char*, Beyond> kBeyonds[] = {
    {"open", Beyond::kOpen}, {"room", Beyond::kRoom}, {"corridor", Beyond::kCorridor}, {"obstruction", Beyond::kObstruction}};
const std::pair<const char*, ClutterKind> kClutter[] = {{"box", ClutterKind::kBox},
                                                       {"file_cabinet", ClutterKind::kFileCabinet},
                                                       {"table", ClutterKind::kTable},
                                                       {"chair", ClutterKind::kChair},
                                                       {"bin", ClutterKind::kBin}};
const std::pair<const char*, UserProfile> kProfiles[] = {
    {"joystick", UserProfile::kJoystick}, {"head_array", UserProfile::kHeadArray}, {"override", UserProfile::kOverride}};

void check_nonneg(ParamReader& r, std::string_view key, double v) { r.ensure(v >= 0.0, key, "must be >= 0"); }
void check_pos(ParamReader& r, std::string_view key, double v) { r.ensure(v > 0.0, key, "must be positive"); }
void check_prob(ParamReader& r, std::string_view key, double v) {
  r.ensure(v >= 0.0 && v <= 1.0, key, "must be in [0, 1]");
}

}  // namespace

const char* name(Material m) { return lookup_name(m, kMaterials); }
const char* name(Layout l) { return lookup_name(l, kLayouts); }
const char* name(DoorType d) { return lookup_name(d, kDoorTypes); }
const char* name(Beyond b) { return lookup_name(b, kBeyonds); }
const char* name(ClutterKind c) { return lookup_name(c, kClutter); }
const char* name(UserProfile u) { return lookup_name(u, kProfiles); }

void load(ParamReader& r, Wall& w) {
  r.field("thickness_m", w.thickness_m);
  r.field("length_m", w.length_m);
  r.field("height_m", w.height_m);
  r.choice("material", w.material, kMaterials);
  check_pos(r, "thickness_m", w.thickness_m);
  check_pos(r, "length_m", w.length_m);
  check_pos(r, "height_m", w.height_m);
}

void load(ParamReader& r, Doorway& d) {
  r.field("width_m", d.width_m, Presence::kRequired);
  r.field("header_height_m", d.header_height_m);
  r.field("frame_width_m", d.frame_width_m);
  r.field("frame_protrusion_m", d.frame_protrusion_m);
  r.field("stop_depth_m", d.stop_depth_m);
  r.field("stop_thickness_m", d.stop_thickness_m);
  r.choice("material", d.material, kMaterials);
  r.ensure(d.width_m > 0.2 && d.width_m < 4.0, "width_m", "must be in (0.2, 4) m");
  r.ensure(d.header_height_m > 1.0, "header_height_m", "must exceed 1 m");
  check_nonneg(r, "frame_width_m", d.frame_width_m);
  check_nonneg(r, "frame_protrusion_m", d.frame_protrusion_m);
  check_nonneg(r, "stop_depth_m", d.stop_depth_m);
  check_nonneg(r, "stop_thickness_m", d.stop_thickness_m);
}

void load(ParamReader& r, Door& d) {
  r.choice("type", d.type, kDoorTypes);
  r.choice("hinge", d.hinge, kHinges);
  r.choice("swing", d.swing, kSwings);
  r.field("open_angle_deg", d.open_angle_deg);
  r.field("open_fraction", d.open_fraction);
  r.field("leaf_thickness_m", d.leaf_thickness_m);
  r.field("glass_leaf", d.glass_leaf);
  r.field("sidelight_width_m", d.sidelight_width_m);
  r.field("glass_sidelight", d.glass_sidelight);
  r.choice("material", d.material, kMaterials);
  r.ensure(d.open_angle_deg >= 0.0 && d.open_angle_deg <= 180.0, "open_angle_deg", "must be in [0, 180]");
  check_prob(r, "open_fraction", d.open_fraction);
  check_pos(r, "leaf_thickness_m", d.leaf_thickness_m);
  check_nonneg(r, "sidelight_width_m", d.sidelight_width_m);
}

void load(ParamReader& r, BeyondSpace& b) {
  r.choice("type", b.type, kBeyonds);
  r.field("depth_m", b.depth_m);
  r.field("width_m", b.width_m);
  r.field("obstruction_xy_m", b.obstruction_xy_m);
  r.field("obstruction_size_m", b.obstruction_size_m);
  r.choice("material", b.material, kMaterials);
  check_pos(r, "depth_m", b.depth_m);
  check_pos(r, "width_m", b.width_m);
  r.ensure((b.obstruction_size_m.array() > 0.0).all(), "obstruction_size_m", "must be positive");
}

void load(ParamReader& r, Clutter& c) {
  r.choice("type", c.kind, kClutter);
  r.field("pose", c.pose, Presence::kRequired);
  r.field("size_m", c.size_m);
  r.choice("material", c.material, kMaterials);
  r.ensure((c.size_m.array() >= 0.0).all(), "size_m", "must be >= 0 (0 takes the preset's size)");
  r.ensure(c.kind != ClutterKind::kBox || (c.size_m.array() > 0.0).all(), "size_m", "a box needs a positive size");
}

void load(ParamReader& r, Pedestrian& p) {
  r.field("radius_m", p.radius_m);
  r.field("height_m", p.height_m);
  r.field("speed_mps", p.speed_mps);
  r.field("start_time_s", p.start_time_s);
  r.field("path_m", p.path_m, Presence::kRequired);
  check_pos(r, "radius_m", p.radius_m);
  check_pos(r, "height_m", p.height_m);
  check_pos(r, "speed_mps", p.speed_mps);
  check_nonneg(r, "start_time_s", p.start_time_s);
  r.ensure(p.path_m.size() >= 2, "path_m", "needs at least two waypoints");
}

void load(ParamReader& r, ChairStart& c) {
  r.field("x_m", c.x_m, Presence::kRequired);
  r.field("y_m", c.y_m, Presence::kRequired);
  r.field("yaw_deg", c.yaw_deg, Presence::kRequired);
  r.ensure(c.yaw_deg >= -180.0 && c.yaw_deg <= 180.0, "yaw_deg", "must be in [-180, 180]");
}

void load(ParamReader& r, UserParams& u) {
  r.choice("profile", u.profile, kProfiles);
  r.field("reaction_time_s", u.reaction_time_s);
  r.field("heading_noise_deg", u.heading_noise_deg);
  r.field("hesitation_probability", u.hesitation_probability);
  r.field("override_after_s", u.override_after_s);
  check_nonneg(r, "reaction_time_s", u.reaction_time_s);
  check_nonneg(r, "heading_noise_deg", u.heading_noise_deg);
  check_prob(r, "hesitation_probability", u.hesitation_probability);
}

void load(ParamReader& r, CanFaultParams& c) {
  r.field("latency_s", c.latency_s);
  r.field("jitter_s", c.jitter_s);
  r.field("drop_probability", c.drop_probability);
  r.field("corrupt_probability", c.corrupt_probability);
  check_nonneg(r, "latency_s", c.latency_s);
  check_nonneg(r, "jitter_s", c.jitter_s);
  check_prob(r, "drop_probability", c.drop_probability);
  check_prob(r, "corrupt_probability", c.corrupt_probability);
}

void load(ParamReader& r, FaultParams& f) {
  r.field("depth_drop_probability", f.depth_drop_probability);
  r.field("depth_latency_s", f.depth_latency_s);
  r.section("can", f.can);
  r.field("encoder_noise_ticks", f.encoder_noise_ticks);
  r.field("wheel_slip", f.wheel_slip);
  check_prob(r, "depth_drop_probability", f.depth_drop_probability);
  check_nonneg(r, "depth_latency_s", f.depth_latency_s);
  check_nonneg(r, "encoder_noise_ticks", f.encoder_noise_ticks);
  check_prob(r, "wheel_slip", f.wheel_slip);
}

void load(ParamReader& r, Scenario& s) {
  r.field("name", s.name);
  r.field("seed", s.seed, Presence::kRequired);
  r.choice("layout", s.layout, kLayouts);
  r.field("time_limit_s", s.time_limit_s);
  r.section("wall", s.wall);
  r.section("doorway", s.doorway, s.layout == Layout::kDoorway ? Presence::kRequired : Presence::kOptional);
  r.section("door", s.door);
  r.section("beyond", s.beyond);
  r.choice("glass_returns", s.glass_returns, {{"behind", GlassReturns::kBehind}, {"none", GlassReturns::kNone}});
  r.field("gap_m", s.gap_m);
  r.list("clutter", s.clutter);
  r.list("pedestrians", s.pedestrians);
  r.section("chair", s.chair, Presence::kRequired);
  r.section("user", s.user);
  r.section("faults", s.faults);
  check_pos(r, "time_limit_s", s.time_limit_s);
  check_pos(r, "gap_m", s.gap_m);
  r.ensure(s.door.type == DoorType::kNone || s.layout == Layout::kDoorway, "door",
           "a door needs layout: doorway");
  if (s.layout == Layout::kDoorway) {
    r.ensure(s.doorway.width_m + 2 * s.doorway.frame_width_m + s.door.sidelight_width_m < s.wall.length_m, "wall",
             "length_m must exceed the doorway, its frame and any sidelight");
    r.ensure(s.doorway.header_height_m < s.wall.height_m, "doorway", "header_height_m must be below the wall's height");
  }
}

double Scenario::clear_width_m() const {
  switch (layout) {
    case Layout::kCabinetGap:
    case Layout::kCorridor:
      return gap_m;
    case Layout::kTable:
      return 0.0;  // under a table top: never passable for a seated user
    case Layout::kDoorway:
      break;
  }
  const double w = doorway.width_m;
  const double t = door.leaf_thickness_m;
  const auto hinged_intrusion = [&](double leaf_w) {
    // A leaf of width leaf_w hinged at one side of the opening, open by angle a:
    // at >= 90 deg it stands out by its thickness; less open, its free edge
    // reaches leaf_w cos(a) (+ t sin a) into the opening.
    const double a = std::clamp(door.open_angle_deg, 0.0, 180.0) * kDeg;
    if (a >= std::numbers::pi / 2) return t * std::sin(a);
    return std::min(leaf_w, leaf_w * std::cos(a) + t * std::sin(a));
  };
  switch (door.type) {
    case DoorType::kNone: return w;
    case DoorType::kHinged: return std::max(0.0, w - hinged_intrusion(w));
    case DoorType::kDouble: return std::max(0.0, w - 2.0 * hinged_intrusion(0.5 * w));
    case DoorType::kSliding: return w * door.open_fraction;
  }
  return w;
}

Scenario parse_scenario(const std::string& text, const std::string& name) {
  return load_params_string<Scenario>(text, name);
}

Scenario load_scenario(const std::string& path) { return load_params_file<Scenario>(path); }

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string vec(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}
const char* yes(bool b) { return b ? "true" : "false"; }

}  // namespace

std::string to_yaml(const Scenario& s) {
  std::ostringstream o;
  o << "# CoPilot testbed scenario (worlds/README.md). World frame: origin at the doorway centre on the\n"
       "# approach face of the wall, x through the door, y left, z up.\n";
  if (!s.name.empty()) o << "name: " << s.name << "\n";
  o << "seed: " << s.seed << "\n";
  o << "layout: " << name(s.layout) << "\n";
  o << "time_limit_s: " << num(s.time_limit_s) << "\n";
  o << "glass_returns: " << (s.glass_returns == GlassReturns::kBehind ? "behind" : "none") << "\n";
  if (s.layout == Layout::kDoorway) {
    o << "wall:\n  thickness_m: " << num(s.wall.thickness_m) << "\n  length_m: " << num(s.wall.length_m)
      << "\n  height_m: " << num(s.wall.height_m) << "\n  material: " << name(s.wall.material) << "\n";
    const Doorway& d = s.doorway;
    o << "doorway:\n  width_m: " << num(d.width_m) << "\n  header_height_m: " << num(d.header_height_m)
      << "\n  frame_width_m: " << num(d.frame_width_m) << "\n  frame_protrusion_m: " << num(d.frame_protrusion_m)
      << "\n  stop_depth_m: " << num(d.stop_depth_m) << "\n  stop_thickness_m: " << num(d.stop_thickness_m)
      << "\n  material: " << name(d.material) << "\n";
    const Door& r = s.door;
    o << "door:\n  type: " << name(r.type) << "\n  hinge: " << (r.hinge == HingeSide::kLeft ? "left" : "right")
      << "\n  swing: " << (r.swing == Swing::kIn ? "in" : "out") << "\n  open_angle_deg: " << num(r.open_angle_deg)
      << "\n  open_fraction: " << num(r.open_fraction) << "\n  leaf_thickness_m: " << num(r.leaf_thickness_m)
      << "\n  glass_leaf: " << yes(r.glass_leaf) << "\n  sidelight_width_m: " << num(r.sidelight_width_m)
      << "\n  glass_sidelight: " << yes(r.glass_sidelight) << "\n  material: " << name(r.material) << "\n";
    const BeyondSpace& b = s.beyond;
    o << "beyond:\n  type: " << name(b.type) << "\n  depth_m: " << num(b.depth_m) << "\n  width_m: " << num(b.width_m)
      << "\n  obstruction_xy_m: " << vec(b.obstruction_xy_m) << "\n  obstruction_size_m: " << vec(b.obstruction_size_m)
      << "\n  material: " << name(b.material) << "\n";
  } else {
    o << "gap_m: " << num(s.gap_m) << "\n";
  }
  if (!s.clutter.empty()) {
    o << "clutter:\n";
    for (const auto& c : s.clutter) {
      o << "  - {type: " << name(c.kind) << ", pose: " << vec(c.pose) << ", size_m: " << vec(c.size_m)
        << ", material: " << name(c.material) << "}\n";
    }
  }
  if (!s.pedestrians.empty()) {
    o << "pedestrians:\n";
    for (const auto& p : s.pedestrians) {
      o << "  - radius_m: " << num(p.radius_m) << "\n    height_m: " << num(p.height_m)
        << "\n    speed_mps: " << num(p.speed_mps) << "\n    start_time_s: " << num(p.start_time_s)
        << "\n    path_m: [";
      for (std::size_t i = 0; i < p.path_m.size(); ++i) o << (i ? ", " : "") << vec(p.path_m[i]);
      o << "]\n";
    }
  }
  o << "chair:\n  x_m: " << num(s.chair.x_m) << "\n  y_m: " << num(s.chair.y_m) << "\n  yaw_deg: "
    << num(s.chair.yaw_deg) << "\n";
  const UserParams& u = s.user;
  o << "user:\n  profile: " << name(u.profile) << "\n  reaction_time_s: " << num(u.reaction_time_s)
    << "\n  heading_noise_deg: " << num(u.heading_noise_deg) << "\n  hesitation_probability: "
    << num(u.hesitation_probability) << "\n  override_after_s: " << num(u.override_after_s) << "\n";
  const FaultParams& f = s.faults;
  o << "faults:\n  depth_drop_probability: " << num(f.depth_drop_probability) << "\n  depth_latency_s: "
    << num(f.depth_latency_s) << "\n  can: {latency_s: " << num(f.can.latency_s) << ", jitter_s: "
    << num(f.can.jitter_s) << ", drop_probability: " << num(f.can.drop_probability)
    << ", corrupt_probability: " << num(f.can.corrupt_probability) << "}\n  encoder_noise_ticks: "
    << num(f.encoder_noise_ticks) << "\n  wheel_slip: " << num(f.wheel_slip) << "\n";
  return o.str();
}

}  // namespace copilot::worlds
