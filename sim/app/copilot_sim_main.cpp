// copilot-sim: the simulated world. Generate scenarios, draw them, drive the
// chair through them with scripted motor demands.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <stdexcept>

#include "sim/drive_episode.h"
#include "sim/top_down_view.h"
#include "stack/core/chair_model.h"
#include "stack/core/yaml_params.h"
#include "worlds/generator.h"
#include "worlds/world_geometry.h"

namespace {

using namespace copilot;

std::ofstream open_out(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  return out;
}

int cmd_generate(const std::string& profile_name, int count, std::uint64_t seed, const std::string& out_dir) {
  const auto profile = worlds::profile_from_name(profile_name);
  if (!profile) {
    throw std::runtime_error("--profile '" + profile_name + "': unknown (expected one of " +
                             std::string(worlds::kProfileNames) + ")");
  }
  const auto paths = worlds::write_scenarios(*profile, count, seed, out_dir);
  // Summary of what was generated.
  std::vector<double> widths;
  int with_door = 0, pedestrians = 0, clutter = 0;
  for (int i = 0; i < count; ++i) {
    const worlds::Scenario s = worlds::generate_scenario(*profile, seed, i);
    widths.push_back(s.clear_width_m());
    with_door += s.door.type != worlds::DoorType::kNone ? 1 : 0;
    pedestrians += static_cast<int>(s.pedestrians.size());
    clutter += static_cast<int>(s.clutter.size());
  }
  std::sort(widths.begin(), widths.end());
  std::printf("wrote %d '%s' scenarios (seed %llu) to %s\n", count, profile_name.c_str(),
              static_cast<unsigned long long>(seed), out_dir.c_str());
  if (count > 0) {
    std::printf("  clear width: min %.3f m, median %.3f m, max %.3f m\n", widths.front(), widths[widths.size() / 2],
                widths.back());
    std::printf("  %d with a door leaf, %d clutter items, %d pedestrians\n", with_door, clutter, pedestrians);
    std::printf("  first: %s\n", paths.front().c_str());
  }
  return 0;
}

int cmd_draw(const std::string& scenario_path, const std::string& out, const std::string& urdf, double px_per_m) {
  const worlds::Scenario s = worlds::load_scenario(scenario_path);
  const ChairModel chair = load_chair_model(urdf);
  const worlds::WorldGeometry g = worlds::build_world(s);
  sim::TopDownView view(sim::TopDownView::region_for(s, g), px_per_m);
  view.draw_world(s, g);
  const double yaw = s.chair.yaw_deg * std::numbers::pi / 180.0;
  view.draw_polygon(sim::footprint_at(chair.footprint, s.chair.x_m, s.chair.y_m, yaw), {255, 160, 0}, {200, 90, 0}, 0.6);
  view.draw_arrow({s.chair.x_m, s.chair.y_m},
                  Eigen::Vector2d(s.chair.x_m, s.chair.y_m) + 0.7 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)),
                  {200, 90, 0});
  view.caption("orange: chair at start; green: the clear opening; grid 1 m");
  view.caption("parts: grey matte, black dark, blue specular, cyan glass; faint: overhead");
  view.write_png(out);
  std::printf("%s: %s, clear width %.3f m, %zu parts -> %s\n", scenario_path.c_str(), worlds::name(s.layout),
              s.clear_width_m(), g.parts.size(), out.c_str());
  return 0;
}

int cmd_drive(const std::string& scenario_path, const std::string& script_path, const std::string& urdf,
              const std::string& out_dir, double duration) {
  const worlds::Scenario s = worlds::load_scenario(scenario_path);
  const sim::DemandScript script = sim::load_demand_script(script_path);
  const ChairModel chair = load_chair_model(urdf);
  std::ofstream bus_log;
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw std::runtime_error(out_dir + ": cannot create the folder: " + ec.message());
    bus_log = open_out(out_dir + "/bus.log");
  }
  sim::DriveOptions options;
  options.duration_s = duration;
  options.bus_log = out_dir.empty() ? nullptr : &bus_log;
  const sim::DriveResult r = sim::run_drive(s, chair, script, options);

  std::printf("%8s %8s %8s %8s %8s %6s\n", "t_s", "x_m", "y_m", "yaw_deg", "v_mps", "brake");
  for (std::size_t i = 0; i < r.trajectory.size(); i += 50) {
    const auto& t = r.trajectory[i];
    std::printf("%8.2f %8.3f %8.3f %8.2f %8.3f %6d\n", t.t_s, t.x_m, t.y_m, t.yaw_rad * 180.0 / std::numbers::pi,
                t.speed_mps, t.braking ? 1 : 0);
  }
  double path = 0.0;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    path += std::hypot(r.trajectory[i].x_m - r.trajectory[i - 1].x_m, r.trajectory[i].y_m - r.trajectory[i - 1].y_m);
  }
  std::printf("drove %.2f m in %.2f s; %zu contact(s)%s\n", path, r.trajectory.back().t_s, r.contacts.size(),
              r.contacts.empty() ? "" : " - COLLISION");
  for (const auto& c : r.contacts) {
    std::printf("  t=%.3f s  %s touched %s at (%.3f, %.3f, %.3f) m\n", c.t_s, c.chair_body.c_str(), c.other.c_str(),
                c.position_m.x(), c.position_m.y(), c.position_m.z());
  }
  if (!out_dir.empty()) {
    std::ofstream tr = open_out(out_dir + "/trajectory.csv");
    sim::write_trajectory_csv(tr, r.trajectory);
    std::ofstream cs = open_out(out_dir + "/contacts.csv");
    cs << "t_s,chair_body,other,x_m,y_m,z_m,depth_m\n";
    for (const auto& c : r.contacts) {
      cs << c.t_s << "," << c.chair_body << "," << c.other << "," << c.position_m.x() << "," << c.position_m.y() << ","
         << c.position_m.z() << "," << c.depth_m << "\n";
    }
    const worlds::WorldGeometry g = worlds::build_world(s);
    sim::TopDownView view(sim::TopDownView::region_for(s, g), 80.0);
    view.draw_world(s, g);
    std::vector<Eigen::Vector2d> path_xy;
    for (const auto& t : r.trajectory) path_xy.emplace_back(t.x_m, t.y_m);
    for (std::size_t i = 0; i < r.trajectory.size(); i += 100) {
      const auto& t = r.trajectory[i];
      view.draw_polygon(sim::footprint_at(chair.footprint, t.x_m, t.y_m, t.yaw_rad), {255, 190, 80}, {220, 140, 40}, 0.15);
    }
    const auto& last = r.trajectory.back();
    view.draw_polygon(sim::footprint_at(chair.footprint, last.x_m, last.y_m, last.yaw_rad), {255, 160, 0}, {200, 90, 0}, 0.6);
    view.draw_path(path_xy, {220, 60, 30}, 2);
    for (const auto& c : r.contacts) view.draw_marker(c.position_m.head<2>(), {230, 0, 0}, c.other);
    view.caption("driven path (red), chair every 1 s, contacts (red dots)");
    view.write_png(out_dir + "/drive.png");
    std::printf("records: %s/{trajectory.csv, contacts.csv, bus.log, drive.png}\n", out_dir.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"copilot-sim: the CoPilot testbed's simulated world"};
  app.require_subcommand(1);
  std::string urdf = COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf";

  std::string profile = "paper";
  int count = 10;
  std::uint64_t seed = 1;
  std::string out_dir;
  auto* gen = app.add_subcommand("generate", "write N procedurally generated scenario files (same bytes for the same arguments)");
  gen->add_option("--profile", profile, "paper, hard or negatives")->capture_default_str();
  gen->add_option("--count", count, "how many")->capture_default_str()->check(CLI::Range(0, 1000000));
  gen->add_option("--seed", seed, "generator seed")->capture_default_str();
  gen->add_option("--out", out_dir, "output folder")->required();

  std::string scenario;
  std::string png;
  double px_per_m = 80.0;
  auto* draw = app.add_subcommand("draw", "a top-down picture of a scenario: world, chair at start, the door's clear opening");
  draw->add_option("scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  draw->add_option("--out", png, "PNG to write")->required();
  draw->add_option("--px-per-m", px_per_m, "scale")->capture_default_str()->check(CLI::Range(10.0, 400.0));
  draw->add_option("--urdf", urdf, "chair URDF")->capture_default_str()->check(CLI::ExistingFile);

  std::string script;
  std::string record;
  double duration = -1.0;
  auto* drive = app.add_subcommand("drive", "drive the chair with scripted MOTOR_DEMAND frames; print the trajectory and collisions");
  drive->add_option("scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  drive->add_option("--script", script, "CSV t_s,left,right[,send]; each row holds until the next")
      ->required()->check(CLI::ExistingFile);
  drive->add_option("--out", record, "write trajectory.csv, contacts.csv, bus.log (candump -L) and drive.png here");
  drive->add_option("--duration", duration, "simulated seconds (default: the script's end + 2 s)")
      ->check(CLI::Range(0.0, 3600.0));
  drive->add_option("--urdf", urdf, "chair URDF")->capture_default_str()->check(CLI::ExistingFile);

  CLI11_PARSE(app, argc, argv);
  try {
    if (*gen) return cmd_generate(profile, count, seed, out_dir);
    if (*draw) return cmd_draw(scenario, png, urdf, px_per_m);
    if (*drive) return cmd_drive(scenario, script, urdf, record, duration);
  } catch (const std::exception& e) {
    std::cerr << "copilot-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
