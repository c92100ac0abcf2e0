#include "worlds/generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>

#include "stack/core/rng.h"

namespace copilot::worlds {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Rounded so that the YAML text (printed to 6 significant digits) reads back to the same double.
double mm(double v) { return std::round(v * 1000.0) / 1000.0; }
double tenth(double v) { return std::round(v * 10.0) / 10.0; }

class Draw {
 public:
  Draw(std::uint64_t seed, Profile p, int index)
      : rng_(rng_for(seed, std::string("generate/") + name(p) + "/" + std::to_string(index))) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  template <class T, std::size_t N>
  T pick(const T (&options)[N]) {
    return options[static_cast<std::size_t>(integer(0, static_cast<int>(N) - 1))];
  }
  std::uint64_t bits() { return rng_(); }

 private:
  Rng rng_;
};

// The paper's Fig. 9 door widths: most near the ADA minimum, a tail to 1.62 m.
double paper_width(Draw& d) {
  const double u = d.uniform(0.0, 1.0);
  if (u < 0.6) return d.uniform(0.82, 0.95);
  if (u < 0.85) return d.uniform(0.95, 1.15);
  return d.uniform(1.15, 1.62);
}

// The frame opening that gives clear width `clear` with the scenario's door.
void set_opening_for_clear_width(Scenario& s, double clear) {
  s.doorway.width_m = mm(clear);
  for (int i = 0; i < 30; ++i) {  // clear_width_m() is monotonic in width_m: fixed-point iteration
    const double err = clear - s.clear_width_m();
    if (std::abs(err) < 5e-4) break;
    s.doorway.width_m = mm(s.doorway.width_m + err);
  }
  // The frame is whole millimetres, so the clear width can end up to 0.5 mm under the target: a
  // target at or over the ADA minimum must not come out impassable.
  while (clear >= kAdaMinWidth_m && s.clear_width_m() < kAdaMinWidth_m) s.doorway.width_m = mm(s.doorway.width_m + 1e-3);
}

// How near the wall the chair may start: a leaf swung out towards it stands up to
// its own width in front of the wall, and the chair (0.99 m long) must start clear of it.
double nearest_start(const Scenario& s, double dist_lo) {
  const bool leaf_out = (s.door.type == DoorType::kHinged || s.door.type == DoorType::kDouble) && s.door.swing == Swing::kOut;
  if (!leaf_out) return dist_lo;
  const double leaf = s.door.type == DoorType::kDouble ? 0.5 * s.doorway.width_m : s.doorway.width_m;
  return std::max(dist_lo, leaf + 0.8);
}

void random_start(Draw& d, Scenario& s, double dist_lo, double dist_hi, double lateral, double yaw_deg) {
  dist_lo = nearest_start(s, dist_lo);
  dist_hi = std::max(dist_hi, dist_lo + 0.5);
  s.chair.x_m = mm(-d.uniform(dist_lo, dist_hi));
  s.chair.y_m = mm(d.uniform(-lateral, lateral));
  s.chair.yaw_deg = tenth(d.uniform(-yaw_deg, yaw_deg));
}

// The chair's start footprint, grown by `margin_m` (a circle bound: the chair is 0.99 x 0.61).
bool near_start(const Scenario& s, const Eigen::Vector2d& p, double margin_m) {
  return (p - Eigen::Vector2d(s.chair.x_m, s.chair.y_m)).norm() < 0.6 + margin_m;
}

void add_clutter_along_wall(Draw& d, Scenario& s, int count, double min_abs_y, double max_abs_y, double x_lo,
                            double x_hi) {
  static constexpr ClutterKind kKinds[] = {ClutterKind::kBox, ClutterKind::kFileCabinet, ClutterKind::kTable,
                                           ClutterKind::kChair, ClutterKind::kBin};
  static constexpr Material kMats[] = {Material::kMatte, Material::kMatte, Material::kDark, Material::kSpecular};
  for (int i = 0, tries = 0; i < count && tries < 50; ++tries) {
    Clutter c;
    c.kind = d.pick(kKinds);
    const double side = d.chance(0.5) ? 1.0 : -1.0;
    c.pose = {mm(d.uniform(x_lo, x_hi)), mm(side * d.uniform(min_abs_y, max_abs_y)), tenth(d.uniform(-30.0, 30.0))};
    if (c.kind == ClutterKind::kBox) c.size_m = {mm(d.uniform(0.3, 0.8)), mm(d.uniform(0.3, 0.8)), mm(d.uniform(0.3, 1.2))};
    c.material = d.pick(kMats);
    if (near_start(s, c.pose.head<2>(), 0.8)) continue;
    s.clutter.push_back(c);
    ++i;
  }
}

Scenario paper(Draw& d, Scenario s) {
  s.wall.thickness_m = mm(d.uniform(0.10, 0.20));
  s.door.type = d.chance(0.5) ? DoorType::kNone : DoorType::kHinged;
  s.door.hinge = d.chance(0.5) ? HingeSide::kLeft : HingeSide::kRight;
  s.door.swing = d.chance(0.7) ? Swing::kIn : Swing::kOut;
  s.door.open_angle_deg = tenth(d.uniform(90.0, 110.0));
  set_opening_for_clear_width(s, paper_width(d));
  s.beyond.type = d.chance(0.7) ? Beyond::kRoom : Beyond::kCorridor;
  s.beyond.depth_m = mm(s.beyond.type == Beyond::kRoom ? d.uniform(3.0, 5.0) : d.uniform(1.5, 2.5));
  s.beyond.width_m = mm(d.uniform(3.5, 6.0));
  random_start(d, s, 1.5, 3.5, 1.0, 45.0);
  add_clutter_along_wall(d, s, d.integer(0, 2), 0.5 * s.doorway.width_m + 1.3, 3.5, -1.2, -0.4);
  return s;
}

Scenario hard(Draw& d, Scenario s) {
  static constexpr DoorType kDoors[] = {DoorType::kNone, DoorType::kHinged, DoorType::kHinged, DoorType::kDouble,
                                        DoorType::kSliding};
  static constexpr Material kMats[] = {Material::kMatte, Material::kDark, Material::kSpecular};
  s.wall.thickness_m = mm(d.uniform(0.15, 0.45));
  s.wall.material = d.pick(kMats);
  s.doorway.material = d.pick(kMats);
  s.door.type = d.pick(kDoors);
  s.door.hinge = d.chance(0.5) ? HingeSide::kLeft : HingeSide::kRight;
  s.door.swing = d.chance(0.5) ? Swing::kIn : Swing::kOut;
  s.door.open_angle_deg = tenth(d.uniform(60.0, 120.0));
  s.door.open_fraction = mm(d.uniform(0.9, 1.0));
  s.door.glass_leaf = d.chance(0.3);
  s.door.material = d.pick(kMats);
  if (s.door.type != DoorType::kSliding && d.chance(0.3)) s.door.sidelight_width_m = mm(d.uniform(0.3, 0.6));
  // A real frame (0.86-1.25 m single, up to 1.6 m double) with the leaf where
  // it is: if that leaves less than the ADA minimum, open the leaf further.
  s.doorway.width_m = mm(s.door.type == DoorType::kDouble ? d.uniform(1.2, 1.6) : d.uniform(0.86, 1.25));
  while (s.clear_width_m() < kAdaMinWidth_m && s.door.open_angle_deg < 180.0) {
    s.door.open_angle_deg = std::min(180.0, s.door.open_angle_deg + 5.0);
  }
  if (s.clear_width_m() < kAdaMinWidth_m) set_opening_for_clear_width(s, kAdaMinWidth_m + d.uniform(0.0, 0.1));
  s.beyond.type = d.chance(0.6) ? Beyond::kRoom : Beyond::kCorridor;
  s.beyond.depth_m = mm(s.beyond.type == Beyond::kRoom ? d.uniform(2.5, 4.5) : d.uniform(1.4, 2.2));
  s.beyond.width_m = mm(d.uniform(3.0, 5.0));
  random_start(d, s, 1.5, 3.5, 1.0, 45.0);
  // Clutter near the door, either side of the approach, in front and beyond.
  const double side_clear = 0.5 * s.doorway.width_m + 0.35;
  add_clutter_along_wall(d, s, d.integer(1, 3), side_clear, side_clear + 1.2, -1.3, -0.45);
  if (s.beyond.type == Beyond::kRoom && d.chance(0.5)) {
    add_clutter_along_wall(d, s, 1, side_clear + 0.2, 0.5 * s.beyond.width_m - 0.4, s.wall.thickness_m + 0.8,
                           s.wall.thickness_m + s.beyond.depth_m - 0.6);
  }
  if (d.chance(0.5)) {
    Pedestrian p;
    p.speed_mps = mm(d.uniform(0.8, 1.4));
    p.start_time_s = tenth(d.uniform(2.0, 8.0));
    const bool beyond_wall = d.chance(0.5);
    const double x = beyond_wall ? s.wall.thickness_m + d.uniform(1.2, 2.0) : -d.uniform(0.8, 1.4);
    const double dir = d.chance(0.5) ? 1.0 : -1.0;
    p.path_m = {{mm(x), mm(-dir * 3.0)}, {mm(x), mm(dir * 3.0)}};
    s.pedestrians.push_back(p);
  }
  const double u = d.uniform(0.0, 1.0);
  s.user.profile = u < 0.7 ? UserProfile::kJoystick : (u < 0.9 ? UserProfile::kHeadArray : UserProfile::kOverride);
  if (s.user.profile == UserProfile::kOverride) s.user.override_after_s = tenth(d.uniform(0.5, 3.0));
  s.time_limit_s = 90.0;
  return s;
}

Scenario negatives(Draw& d, Scenario s) {
  const double u = d.uniform(0.0, 1.0);
  if (u < 0.4) {
    s.layout = Layout::kDoorway;
    s.wall.thickness_m = mm(d.uniform(0.10, 0.25));
    s.door.type = d.chance(0.6) ? DoorType::kNone : DoorType::kHinged;
    s.door.hinge = d.chance(0.5) ? HingeSide::kLeft : HingeSide::kRight;
    s.door.open_angle_deg = tenth(d.uniform(85.0, 110.0));
    set_opening_for_clear_width(s, d.uniform(0.55, 0.80));
    s.beyond.type = Beyond::kRoom;
    s.beyond.depth_m = mm(d.uniform(3.0, 5.0));
  } else if (u < 0.6) {
    s.layout = Layout::kCabinetGap;
    s.gap_m = mm(d.uniform(0.45, 0.80));
  } else if (u < 0.8) {
    s.layout = Layout::kTable;
    s.gap_m = mm(d.uniform(0.85, 1.5));  // between the legs: wide, but under a table top
  } else {
    s.layout = Layout::kCorridor;
    s.gap_m = mm(d.uniform(1.0, 2.0));
  }
  random_start(d, s, 1.5, 3.5, 1.0, 45.0);
  s.time_limit_s = 30.0;
  return s;
}

}  // namespace

std::optional<Profile> profile_from_name(std::string_view n) {
  if (n == "paper") return Profile::kPaper;
  if (n == "hard") return Profile::kHard;
  if (n == "negatives") return Profile::kNegatives;
  return std::nullopt;
}

const char* name(Profile p) {
  switch (p) {
    case Profile::kPaper: return "paper";
    case Profile::kHard: return "hard";
    case Profile::kNegatives: return "negatives";
  }
  return "?";
}

Scenario generate_scenario(Profile profile, std::uint64_t seed, int index) {
  Draw d(seed, profile, index);
  Scenario s;
  char nm[64];
  std::snprintf(nm, sizeof nm, "%s_%05d", name(profile), index);
  s.name = nm;
  s.seed = d.bits() >> 16;  // the episode's own seed (sensor noise, user, faults), small enough to read
  switch (profile) {
    case Profile::kPaper: return paper(d, s);
    case Profile::kHard: return hard(d, s);
    case Profile::kNegatives: return negatives(d, s);
  }
  return s;
}

std::vector<std::string> write_scenarios(Profile profile, int count, std::uint64_t seed, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the folder: " + ec.message());
  std::vector<std::string> paths;
  for (int i = 0; i < count; ++i) {
    const Scenario s = generate_scenario(profile, seed, i);
    const std::string path = out_dir + "/" + s.name + ".yaml";
    std::ofstream out(path, std::ios::binary);
    out << to_yaml(s);
    if (!out) throw std::runtime_error(path + ": cannot write the scenario");
    paths.push_back(path);
  }
  return paths;
}

}  // namespace copilot::worlds
