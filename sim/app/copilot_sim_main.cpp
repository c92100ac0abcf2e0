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

#include "sim/calibration_rig.h"
#include "sim/closed_loop.h"
#include "sim/drive_episode.h"
#include "sim/eval_detection.h"
#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/io/depth_png.h"
#include "stack/perception/depth_lut.h"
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

sim::StructuredLightParams sensor_params(const std::string& preset, const std::string& config_path,
                                        const std::string& distortion) {
  sim::StructuredLightParams p = sim::structured_light_preset(preset);
  if (!config_path.empty()) {
    ParamReader r = ParamReader::from_file(config_path);
    load(r, p);
    r.finish();
  }
  if (distortion == "none") p.distortion = sim::DistortionModel::kNone;
  if (distortion == "redwood") p.distortion = sim::DistortionModel::kRedwood;
  if (distortion == "synthetic") p.distortion = sim::DistortionModel::kSynthetic;
  return p;
}

void print_frame_stats(const DepthImage& d) {
  std::size_t valid = 0;
  std::uint16_t lo = 65535, hi = 0;
  for (const auto v : d.mm) {
    if (v == 0) continue;
    ++valid;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  std::printf("  %dx%d, %.1f %% returns, depth %.3f .. %.3f m\n", d.width, d.height,
              100.0 * static_cast<double>(valid) / static_cast<double>(d.mm.size()), valid ? lo / 1000.0 : 0.0,
              valid ? hi / 1000.0 : 0.0);
}

int cmd_render(const std::string& scenario_path, const std::string& sensor_name, double t_s, const std::string& out_dir,
               const std::string& urdf, const sim::StructuredLightParams& params, std::uint64_t frame) {
  const worlds::Scenario s = worlds::load_scenario(scenario_path);
  const ChairModel chair = load_chair_model(urdf);
  const SensorMount& mount = sim::find_sensor(chair, sensor_name);
  const worlds::WorldGeometry g = worlds::build_world(s);
  sim::RendererOptions ro;
  ro.glass_visible = s.glass_returns == worlds::GlassReturns::kNone;
  sim::DepthRenderer renderer(s, g, &chair, ro);
  std::printf("renderer: %s\n", renderer.description().c_str());
  sim::SimulatedDepthSensor sensor(renderer, mount, params, s.seed);
  Transform3<frame::World, frame::Vehicle> T_world_vehicle(
      rotation_from_rpy(0.0, 0.0, s.chair.yaw_deg * std::numbers::pi / 180.0), Eigen::Vector3d(s.chair.x_m, s.chair.y_m, 0.0));
  DepthImage d;
  sensor.capture(T_world_vehicle, t_s, frame, d);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the folder: " + ec.message());
  char stem[128];
  std::snprintf(stem, sizeof stem, "%s/%s_t%.3f", out_dir.c_str(), mount.link.c_str(), t_s);
  write_depth_png(d, std::string(stem) + ".png");
  sim::write_depth_preview(d, params.max_range_m, std::string(stem) + "_preview.png", sim::upright_quarter_turns(mount));
  std::printf("%s, sensor %s (%s preset), t = %.3f s:\n", scenario_path.c_str(), mount.link.c_str(),
              params.preset.c_str(), t_s);
  print_frame_stats(d);
  std::printf("  wrote %s.png (16-bit mm, 0 = no return, the sensor's native image) and %s_preview.png (upright)\n",
              stem, stem);
  return 0;
}

int cmd_wall_capture(const std::string& sensor_name, const std::vector<double>& depths, double tilt_deg, int frames,
                     const std::string& out_dir, const std::string& urdf, const sim::StructuredLightParams& params,
                     std::uint64_t seed) {
  const ChairModel chair = load_chair_model(urdf);
  const SensorMount& mount = sim::find_sensor(chair, sensor_name);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error(out_dir + ": cannot create the folder: " + ec.message());
  std::ofstream index = open_out(out_dir + "/captures.yaml");
  index << "# Simulated captures of a flat matte wall (copilot-sim wall-capture): distance_m is the\n"
           "# tape-measured perpendicular distance from the optical centre to the wall.\n";
  index << "sensor: " << mount.link << "\nserial: \"" << mount.intrinsics.serial << "\"\nwidth_px: "
        << mount.intrinsics.width_px << "\nheight_px: " << mount.intrinsics.height_px << "\npreset: " << params.preset
        << "\ncaptures:\n";
  for (std::size_t k = 0; k < depths.size(); ++k) {
    const double d = depths[k];
    const std::vector<DepthImage> wall = sim::capture_wall(mount, params, seed, d, tilt_deg, frames, k * 1000);
    for (int f = 0; f < frames; ++f) {
      const DepthImage& img = wall[static_cast<std::size_t>(f)];
      char name[96];
      std::snprintf(name, sizeof name, "wall_%.2fm_tilt%+.1f_%02d.png", d, tilt_deg, f);
      write_depth_png(img, out_dir + "/" + name);
      index << "  - {file: " << name << ", distance_m: " << d << ", tilt_deg: " << tilt_deg << ", frame: " << f << "}\n";
      if (f == 0) {
        std::printf("wall at %.2f m, tilt %+.1f deg:", d, tilt_deg);
        print_frame_stats(img);
      }
    }
  }
  std::printf("wrote %zu captures x %d frames and captures.yaml to %s\n", depths.size(), frames, out_dir.c_str());
  return 0;
}

int cmd_eval_detection(const std::string& dir, const std::string& detector, const std::string& json_path,
                       const std::string& pictures_dir, const std::string& urdf, const sim::StructuredLightParams& params,
                       double wall_beside_m, const std::string& calibration, const std::string& stack_config) {
  sim::EvalDetectionParams ep;
  if (!stack_config.empty()) {
    const CopilotConfig c = load_copilot_config(stack_config);
    ep.histogram = c.histogram;
    ep.validation = c.validation;
  }
  ep.wall_beside_m = wall_beside_m;
  ep.detector = sim::parse_detector(detector, "--detector");
  if (!pictures_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(pictures_dir, ec);
    if (ec) throw std::runtime_error("--pictures " + pictures_dir + ": cannot create the folder: " + ec.message());
    ep.pictures_dir = pictures_dir;
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir + ": no scenario files (*.yaml)");
  std::vector<worlds::Scenario> scenarios;
  for (const auto& f : files) scenarios.push_back(worlds::load_scenario(f));
  const ChairModel chair = load_chair_model(urdf);
  ep.sensor = params;
  if (calibration == "sim") ep.luts = sim::calibrate_simulated_chair(chair, params);
  const auto results = sim::evaluate_detection(scenarios, chair, ep);
  const sim::EvalSummary s = sim::summarize(results);
  std::printf("%zu scenarios from %s, %d poses, detector %s, sensor %s (%s), stack parameters %s\n", scenarios.size(),
              dir.c_str(), s.poses, sim::name(ep.detector), params.preset.c_str(),
              ep.luts.empty() ? "raw depth" : "units calibrated on the simulated rig",
              stack_config.empty() ? "built in" : stack_config.c_str());
  std::printf("  recall, door in view at %.0f-%.0f m: %d / %d = %.1f %%\n", ep.min_distance_m, ep.max_distance_m, s.true_positives,
              s.positives_in_range, 100.0 * s.recall());
  std::printf("    (in view: both jamb edges and %.0f cm of wall beside each, --wall-beside)\n", 100.0 * ep.wall_beside_m);
  std::printf("    found with the width within %.0f cm too: %d / %d = %.1f %%\n", 100.0 * sim::kWidthWithin_m,
              s.true_positives_within_width, s.positives_in_range, 100.0 * s.recall_within_width());
  std::printf("  false positives:          %d (wrong opening or no door there)\n", s.false_positives);
  std::printf("  impassable scenes offered: %d of %d poses\n", s.negatives_offered, s.negatives);
  std::printf("  median |error|: width %.1f cm, centre %.1f cm, yaw %.1f deg\n", 100 * s.median_width_error_m,
              100 * s.median_centre_error_m, s.median_yaw_error_rad * 180.0 / std::numbers::pi);
  if (!json_path.empty()) {
    std::ofstream out = open_out(json_path);
    sim::write_eval_json(out, s, results);
    std::printf("  per pose: %s\n", json_path.c_str());
  }
  return 0;
}

int cmd_run(const std::string& scenario_path, const std::string& urdf, const std::string& config, const std::string& record,
            const sim::StructuredLightParams& sensor, const std::string& bridge, const std::string& trajectory_out,
            const std::string& calibration, const std::vector<std::string>& lut_paths) {
  const worlds::Scenario s = worlds::load_scenario(scenario_path);
  const ChairModel chair = load_chair_model(urdf);
  sim::EpisodeParams p;
  p.sensor = sensor;
  if (!bridge.empty() && !lut_paths.empty()) {
    throw std::runtime_error("--lut with --bridge: the stack is the copilot process; give it the LUTs (copilot --lut)");
  }
  if (!lut_paths.empty()) {
    if (lut_paths.size() != chair.sensors.size()) {
      throw std::runtime_error("--lut: give one per sensor (" + std::to_string(chair.sensors.size()) + ") or none");
    }
    for (const auto& path : lut_paths) p.luts.emplace_back(load_depth_lut(path));
  } else if (calibration == "sim" && bridge.empty()) {
    std::printf("calibrating the simulated units on the rig (flat walls at 0.5 ... 3.0 m) ...\n");
    std::fflush(stdout);
    p.luts = sim::calibrate_simulated_chair(chair, sensor);
  }
  if (!config.empty()) p.stack = load_copilot_config(config);
  p.record_dir = record;
  p.bridge_socket = bridge;
  if (!bridge.empty()) std::printf("waiting for copilot at bridge://%s ...\n", bridge.c_str()), std::fflush(stdout);
  const sim::EpisodeResult r = sim::run_episode(s, chair, p);
  if (!trajectory_out.empty()) {
    std::ofstream out = open_out(trajectory_out);
    sim::write_trajectory_csv(out, r.trajectory);
  }
  std::printf("%s: %s (%s)\n", r.scenario.c_str(), sim::name(r.outcome), r.detail.c_str());
  std::printf("  %.1f s simulated in %.1f s (%.1fx real time); path %.2f m", r.sim_time_s, r.wall_time_s,
              r.sim_time_s / std::max(r.wall_time_s, 1e-9), r.path_length_m);
  if (r.lined_up) std::printf(", no icon where the user waited: it lined up with the door");
  if (r.backed_off) std::printf(", the chair stuck: the user backed it off %d time%s", r.backed_off, r.backed_off == 1 ? "" : "s");
  if (r.offered) std::printf(", door offered at %.2f m", r.detection_distance_m);
  if (r.time_to_traverse_s >= 0) std::printf(", traversal %.1f s", r.time_to_traverse_s);
  if (r.door_width_m > 0) std::printf(", door seen at (%.2f, %.2f) %.2f m wide", r.door_x_m, r.door_y_m, r.door_width_m);
  if (r.min_clearance_m >= 0) std::printf(", min clearance %.1f cm", 100 * r.min_clearance_m);
  std::printf("\n  time per stage: depth %.2f s, stack %.2f s, physics %.2f s, other %.2f s\n", r.times.depth_s, r.times.stack_s,
              r.times.physics_s, r.times.other_s);
  if (!record.empty()) std::printf("  record: %s (trajectory.csv, bus.log, fused_*.png, top_down.png, result.json)\n", record.c_str());
  return r.outcome == sim::Outcome::kSuccess ? 0 : 3;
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

  std::string sensor = "left";
  double time_s = 0.0;
  std::string preset = "carmine-1.09";
  double wall_beside_m = sim::EvalDetectionParams{}.wall_beside_m;
  std::string sensor_config;
  std::string distortion;
  std::uint64_t frame = 0;
  const auto add_sensor_options = [&](CLI::App* c) {
    c->add_option("--sensor", sensor, "sensor link name, or its start (left, right)")->capture_default_str();
    c->add_option("--preset", preset, "sensor model: ideal, quadratic, carmine-1.09")->capture_default_str();
    c->add_option("--sensor-config", sensor_config, "YAML overriding the preset's fields (sim/sensor/structured_light_model.h)")
        ->check(CLI::ExistingFile);
    c->add_option("--distortion", distortion, "override the distortion: none, redwood, synthetic")
        ->check(CLI::IsMember({"none", "redwood", "synthetic"}));
    c->add_option("--urdf", urdf, "chair URDF")->capture_default_str()->check(CLI::ExistingFile);
  };
  auto* render = app.add_subcommand("render", "render one sensor's depth frame at the chair's start pose: 16-bit PNG + preview");
  render->add_option("scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  render->add_option("--time", time_s, "simulated time (moves pedestrians)")->capture_default_str()->check(CLI::Range(0.0, 3600.0));
  render->add_option("--frame", frame, "frame index (seeds the noise)")->capture_default_str();
  render->add_option("--out", out_dir, "output folder")->required();
  add_sensor_options(render);

  std::vector<double> depths{0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  double tilt_deg = 0.0;
  int frames = 1;
  std::uint64_t capture_seed = 1;
  auto* wall = app.add_subcommand("wall-capture", "simulate calibration captures of a flat wall at tape-measured distances");
  wall->add_option("--depths", depths, "distances to the wall (m), comma separated")->delimiter(',')->capture_default_str()
      ->check(CLI::Range(0.2, 10.0));
  wall->add_option("--tilt-deg", tilt_deg, "sensor yaw relative to the wall normal")->capture_default_str()->check(CLI::Range(-60.0, 60.0));
  wall->add_option("--frames", frames, "frames per distance")->capture_default_str()->check(CLI::Range(1, 1000));
  wall->add_option("--seed", capture_seed, "noise seed")->capture_default_str();
  wall->add_option("--out", out_dir, "output folder")->required();
  add_sensor_options(wall);

  std::string calibration = "sim";
  std::string scenarios_dir;
  std::string detector = "histogram";
  std::string json_path, pictures_dir;
  auto* eval = app.add_subcommand("eval-detection", "score the stack's door detection on rendered scenarios: recall, false positives, errors");
  eval->add_option("--scenarios", scenarios_dir, "folder of scenario YAMLs (copilot-sim generate)")->required()->check(CLI::ExistingDirectory);
  eval->add_option("--detector", detector, "boundary detector: histogram (occupancy histogram, §4.3.2) or features (depth edges + Harris, §4.3.1)")->capture_default_str();
  eval->add_option("--json", json_path, "write the summary and every pose's result as JSON");
  eval->add_option("--pictures", pictures_dir, "draw every missed or wrong pose, and every door found more than 5 cm off in width or centre or 5 deg in yaw, here (PNG): from above (world, chair, column boundaries, openings and why each was rejected) and the fused image");
  eval->add_option("--preset", preset, "sensor model: ideal, quadratic, carmine-1.09")->capture_default_str();
  eval->add_option("--wall-beside", wall_beside_m, "a door counts towards recall when each jamb edge and the wall this far (m) beyond it are in view (0: the edges alone)")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  eval->add_option("--calibration", calibration, "the perception's depth LUTs: sim (calibrate each simulated unit on the rig first) or none (raw depth)")
      ->capture_default_str()->check(CLI::IsMember({"sim", "none"}));
  eval->add_option("--urdf", urdf, "chair URDF")->capture_default_str()->check(CLI::ExistingFile);
  std::string eval_config;
  eval->add_option("--config", eval_config, "stack parameters (copilot --config): its histogram and validation sections score in place of the built-in defaults")
      ->check(CLI::ExistingFile);

  std::string stack_config;
  auto* run = app.add_subcommand("run", "one closed-loop episode: the stack drives the simulated chair, a simulated user on the bus");
  run->add_option("scenario", scenario, "scenario YAML")->required()->check(CLI::ExistingFile);
  run->add_option("--record", record, "keep a replayable record here: trajectory, bus log, depth snapshots, top-down picture");
  run->add_option("--config", stack_config, "stack parameters (default: the built-in defaults, as config/copilot.yaml)")->check(CLI::ExistingFile);
  run->add_option("--preset", preset, "sensor model: ideal, quadratic, carmine-1.09")->capture_default_str();
  bool fast_depth = false;
  std::string bridge, trajectory_out;
  run->add_option("--bridge", bridge, "run the stack out of process: wait for `copilot --depth bridge://SOCKET --depth bridge://SOCKET --can bridge://SOCKET`");
  run->add_option("--trajectory", trajectory_out, "write the ground-truth trajectory CSV here");
  std::vector<std::string> run_luts;
  run->add_option("--calibration", calibration, "the stack's depth LUTs: sim (calibrate each simulated unit on the rig first, as a real chair's are) or none (raw depth, the distortion uncorrected)")
      ->capture_default_str()->check(CLI::IsMember({"sim", "none"}));
  run->add_option("--lut", run_luts, "per-sensor depth LUT files (copilot-calibrate intrinsic), in sensor order, in place of --calibration")
      ->check(CLI::ExistingFile);
  run->add_flag("--fast-depth", fast_depth, "render and model depth at half resolution, replicated to VGA (the stack fuses every 2nd pixel)");
  run->add_option("--urdf", urdf, "chair URDF")->capture_default_str()->check(CLI::ExistingFile);
  run->footer("Exit status: 0 success, 3 any other outcome, 1 an error.");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*run) {
      sim::StructuredLightParams sp = sensor_params(preset, "", "");
      if (fast_depth) sp.resolution_scale = 0.5;
      return cmd_run(scenario, urdf, stack_config, record, sp, bridge, trajectory_out, calibration, run_luts);
    }
    if (*gen) return cmd_generate(profile, count, seed, out_dir);
    if (*draw) return cmd_draw(scenario, png, urdf, px_per_m);
    if (*drive) return cmd_drive(scenario, script, urdf, record, duration);
    if (*eval) return cmd_eval_detection(scenarios_dir, detector, json_path, pictures_dir, urdf, sensor_params(preset, "", ""), wall_beside_m,
                                          calibration, eval_config);
    if (*render) return cmd_render(scenario, sensor, time_s, out_dir, urdf, sensor_params(preset, sensor_config, distortion), frame);
    if (*wall) {
      return cmd_wall_capture(sensor, depths, tilt_deg, frames, out_dir, urdf, sensor_params(preset, sensor_config, distortion),
                              capture_seed);
    }
  } catch (const std::exception& e) {
    std::cerr << "copilot-sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
