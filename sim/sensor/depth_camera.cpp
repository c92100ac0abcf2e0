#include "sim/sensor/depth_camera.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

namespace copilot::sim {

SimulatedDepthSensor::SimulatedDepthSensor(DepthRenderer& renderer, const SensorMount& mount,
                                           const StructuredLightParams& params, std::uint64_t seed)
    : renderer_(renderer), mount_(mount), model_(mount.intrinsics, params, seed, mount.link) {}

void SimulatedDepthSensor::capture(const Transform3<frame::World, frame::Vehicle>& T_world_vehicle, double t_s,
                                   std::uint64_t frame_index, DepthImage& out) {
  renderer_.set_chair_pose(T_world_vehicle);
  capture_at(T_world_vehicle * mount_.T_vehicle_sensor, t_s, frame_index, out);
}

void SimulatedDepthSensor::capture_at(const Transform3<frame::World, frame::Sensor>& T_world_sensor, double t_s,
                                      std::uint64_t frame_index, DepthImage& out) {
  renderer_.set_time(t_s);
  const bool projector = model_.params().shadows;
  renderer_.render(T_world_sensor, mount_.intrinsics, Eigen::Vector3d(model_.params().projector_baseline_m, 0.0, 0.0),
                   projector, view_);
  model_.apply(view_, frame_index, t_s, out);
}

const SensorMount& find_sensor(const ChairModel& chair, const std::string& name) {
  for (const auto& s : chair.sensors) {
    if (s.link == name) return s;
  }
  const SensorMount* match = nullptr;
  for (const auto& s : chair.sensors) {
    if (s.link.rfind(name, 0) == 0) {
      if (match) throw std::invalid_argument("--sensor '" + name + "' is ambiguous");
      match = &s;
    }
  }
  if (match) return *match;
  std::string known;
  for (const auto& s : chair.sensors) known += (known.empty() ? "" : ", ") + s.link;
  throw std::invalid_argument("--sensor '" + name + "': no such sensor on the chair (sensors: " + known + ")");
}

int upright_quarter_turns(const SensorMount& mount) {
  // World up in the optical frame; image up is -v (optical -y).
  const Eigen::Vector3d up = mount.T_vehicle_sensor.rotation().transpose() * Eigen::Vector3d::UnitZ();
  if (std::abs(up.y()) >= std::abs(up.x())) return up.y() < 0.0 ? 0 : 2;
  // Up along +u (image right): a quarter turn anticlockwise (three clockwise) brings it to the top.
  return up.x() > 0.0 ? 3 : 1;
}

void write_depth_preview(const DepthImage& image, double max_depth_m, const std::string& path, int quarter_turns) {
  cv::Mat depth(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.mm.data()));
  cv::Mat scaled;
  depth.convertTo(scaled, CV_8UC1, -255.0 / (1000.0 * max_depth_m), 255.0);  // near bright, far dark
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar(0, 0, 0), depth == 0);
  static constexpr cv::RotateFlags kTurns[] = {cv::ROTATE_90_CLOCKWISE, cv::ROTATE_180, cv::ROTATE_90_COUNTERCLOCKWISE};
  if (quarter_turns % 4 != 0) cv::rotate(colour, colour, kTurns[(quarter_turns % 4) - 1]);
  if (!cv::imwrite(path, colour)) throw std::runtime_error(path + ": cannot write the preview");
}

}  // namespace copilot::sim
