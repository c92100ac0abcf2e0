#pragma once
// One simulated depth sensor on the chair: renders its view from its URDF pose
// at the chair's current pose (camera and projector passes) and applies the
// structured-light model, giving the frame the stack receives.

#include <cstdint>
#include <string>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/structured_light_model.h"
#include "stack/core/chair_model.h"
#include "stack/core/depth_image.h"

namespace copilot::sim {

class SimulatedDepthSensor {
 public:
  // The renderer must outlive this sensor; several sensors may share one.
  SimulatedDepthSensor(DepthRenderer& renderer, const SensorMount& mount, const StructuredLightParams& params,
                       std::uint64_t seed);

  // Renders at chair pose T_world_vehicle and time t_s; frame_index seeds the noise.
  void capture(const Transform3<frame::World, frame::Vehicle>& T_world_vehicle, double t_s, std::uint64_t frame_index,
               DepthImage& out);
  // The same from an arbitrary optical-frame pose (calibration rigs).
  void capture_at(const Transform3<frame::World, frame::Sensor>& T_world_sensor, double t_s, std::uint64_t frame_index,
                  DepthImage& out);

  const SensorMount& mount() const { return mount_; }
  const StructuredLightSensor& model() const { return model_; }
  const RenderedView& last_view() const { return view_; }

 private:
  DepthRenderer& renderer_;
  SensorMount mount_;
  DepthIntrinsics render_intrinsics_;  // the mount's, or scaled down in fast mode
  StructuredLightSensor model_;
  RenderedView view_;
  DepthImage scaled_;                  // fast mode: the frame before replication to native size
};

// The sensor on `chair` whose link is `name`, or whose link starts with it ("left").
// Throws std::invalid_argument listing the sensors if none matches.
const SensorMount& find_sensor(const ChairModel& chair, const std::string& name);

// How many quarter turns clockwise make a mounted sensor's image upright (world up at the top).
int upright_quarter_turns(const SensorMount& mount);
// A colourised preview of a depth frame (near red .. far blue, no return black) as an 8-bit BGR PNG,
// turned by quarter_turns clockwise (so a portrait-mounted sensor's picture stands upright).
void write_depth_preview(const DepthImage& image, double max_depth_m, const std::string& path, int quarter_turns = 0);

}  // namespace copilot::sim
