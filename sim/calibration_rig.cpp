#include "sim/calibration_rig.h"

#include <cstdio>
#include <numbers>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/app/calibration.h"
#include "worlds/world_geometry.h"

namespace copilot::sim {

std::vector<DepthImage> capture_wall(const SensorMount& mount, const StructuredLightParams& params, std::uint64_t seed,
                                     double distance_m, double tilt_deg, int frames, std::uint64_t first_frame) {
  worlds::Scenario s;
  s.seed = seed;
  worlds::WorldGeometry g;
  g.parts.push_back({"floor", worlds::Part::Shape::kBox, {30, 30, 0.1}, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -0.05)),
                     worlds::Material::kMatte, true});
  g.parts.push_back({"wall", worlds::Part::Shape::kBox, {0.1, 12.0, 6.0},
                     Eigen::Isometry3d(Eigen::Translation3d(distance_m + 0.05, 0, 3.0)), worlds::Material::kMatte, false});
  DepthRenderer renderer(s, g, nullptr);
  SimulatedDepthSensor sensor(renderer, mount, params, seed);
  // The optical axis along world +x, turned by the tilt about the vertical.
  const Transform3<frame::World, frame::Sensor> T_world_sensor(
      rotation_from_rpy(0.0, 0.0, tilt_deg * std::numbers::pi / 180.0) * rotation_body_optical(), Eigen::Vector3d(0, 0, 1.5));
  std::vector<DepthImage> out(static_cast<std::size_t>(std::max(0, frames)));
  for (std::size_t f = 0; f < out.size(); ++f) sensor.capture_at(T_world_sensor, 0.0, first_frame + f, out[f]);
  return out;
}

DepthLut calibrate_simulated_unit(const SensorMount& mount, const StructuredLightParams& params, const CalibrationPlan& plan) {
  std::vector<DepthImage> frames;
  std::vector<CaptureEntry> entries;
  for (std::size_t k = 0; k < plan.distances_m.size(); ++k) {
    const double d = plan.distances_m[k];
    auto wall = capture_wall(mount, params, plan.seed, d, 0.0, plan.frames_per_wall, k * 1000);
    for (std::size_t f = 0; f < wall.size(); ++f) {
      char name[64];
      std::snprintf(name, sizeof name, "wall %.2f m, frame %zu", d, f);
      entries.push_back({name, d, 0.0, static_cast<int>(f)});
      frames.push_back(std::move(wall[f]));
    }
  }
  return fit_depth_lut(wall_captures(std::move(frames), entries, mount.intrinsics, {}, "rig of " + mount.link),
                       mount.intrinsics);
}

std::vector<std::optional<DepthLut>> calibrate_simulated_chair(const ChairModel& chair, const StructuredLightParams& params,
                                                               const CalibrationPlan& plan) {
  std::vector<std::optional<DepthLut>> luts;
  for (const auto& m : chair.sensors) luts.emplace_back(calibrate_simulated_unit(m, params, plan));
  return luts;
}

}  // namespace copilot::sim
