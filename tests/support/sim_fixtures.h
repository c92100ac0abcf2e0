#pragma once
// Shared test fixtures: the project's chair model, loaded once, and both chair
// sensors' rendered frames of a scenario.

#include <cstdint>
#include <numbers>
#include <vector>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/core/chair_model.h"
#include "worlds/world_geometry.h"

namespace copilot::testing {

inline const ChairModel& test_chair() {
  static const ChairModel m = load_chair_model(COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf");
  return m;
}

// The scenario's chair start pose.
inline Transform3<frame::World, frame::Vehicle> start_pose(const worlds::Scenario& s) {
  return {rotation_from_rpy(0, 0, s.chair.yaw_deg * std::numbers::pi / 180.0), Eigen::Vector3d(s.chair.x_m, s.chair.y_m, 0.0)};
}

// A 90 cm doorway into a room, the chair 2 m in front of it and facing it.
inline worlds::Scenario doorway_two_metres_ahead(std::uint64_t seed) {
  worlds::Scenario s;
  s.seed = seed;
  s.layout = worlds::Layout::kDoorway;
  s.doorway.width_m = 0.9;
  s.beyond.type = worlds::Beyond::kRoom;
  s.chair = {-2.0, 0.0, 0.0};
  return s;
}

// The scenario mirrored left for right about the door's axis (world y = 0): the chair, the clutter,
// the pedestrians' paths, the obstruction beyond and the hinge. The chair and its sensors are
// symmetric, so what one jamb saw the other sees.
inline worlds::Scenario mirrored(worlds::Scenario s) {
  s.chair.y_m = -s.chair.y_m;
  s.chair.yaw_deg = -s.chair.yaw_deg;
  s.door.hinge = s.door.hinge == worlds::HingeSide::kLeft ? worlds::HingeSide::kRight : worlds::HingeSide::kLeft;
  s.beyond.obstruction_xy_m.y() = -s.beyond.obstruction_xy_m.y();
  for (auto& c : s.clutter) {
    c.pose.y() = -c.pose.y();
    c.pose.z() = -c.pose.z();
  }
  for (auto& p : s.pedestrians)
    for (auto& w : p.path_m) w.y() = -w.y();
  return s;
}

// One frame per chair sensor (URDF order) of scenario s from chair pose T.
inline std::vector<DepthImage> render_sensors(const worlds::Scenario& s, const Transform3<frame::World, frame::Vehicle>& T,
                                              const char* preset = "carmine-1.09", std::uint64_t frame = 0) {
  const worlds::WorldGeometry g = worlds::build_world(s);
  sim::RendererOptions ro;
  ro.glass_visible = s.glass_returns == worlds::GlassReturns::kNone;
  sim::DepthRenderer renderer(s, g, &test_chair(), ro);
  std::vector<DepthImage> frames(test_chair().sensors.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    sim::SimulatedDepthSensor sensor(renderer, test_chair().sensors[k], sim::structured_light_preset(preset), s.seed);
    sensor.capture(T, 0.0, frame, frames[k]);
  }
  return frames;
}

}  // namespace copilot::testing
