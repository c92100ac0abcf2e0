#include "sim/sensor/depth_camera.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace copilot::sim {

namespace {

// The mount's intrinsics at `scale` of its resolution (pixel centres kept where they were).
DepthIntrinsics scaled(const DepthIntrinsics& in, double scale) {
  if (scale == 1.0) return in;
  DepthIntrinsics s = in;
  s.width_px = static_cast<int>(in.width_px * scale);
  s.height_px = static_cast<int>(in.height_px * scale);
  s.fx_px = in.fx_px * scale;
  s.fy_px = in.fy_px * scale;
  s.cx_px = (in.cx_px + 0.5) * scale - 0.5;
  s.cy_px = (in.cy_px + 0.5) * scale - 0.5;
  return s;
}

}  // namespace

SimulatedDepthSensor::SimulatedDepthSensor(DepthRenderer& renderer, const SensorMount& mount,
                                           const StructuredLightParams& params, std::uint64_t seed)
    : renderer_(renderer),
      mount_(mount),
      render_intrinsics_(scaled(mount.intrinsics, params.resolution_scale)),
      model_(render_intrinsics_, params, seed, mount.link) {}

void SimulatedDepthSensor::capture(const Transform3<frame::World, frame::Vehicle>& T_world_vehicle, double t_s,
                                   std::uint64_t frame_index, DepthImage& out) {
  renderer_.set_chair_pose(T_world_vehicle);
  capture_at(T_world_vehicle * mount_.T_vehicle_sensor, t_s, frame_index, out);
}

void SimulatedDepthSensor::capture_at(const Transform3<frame::World, frame::Sensor>& T_world_sensor, double t_s,
                                      std::uint64_t frame_index, DepthImage& out) {
  renderer_.set_time(t_s);
  const bool projector = model_.params().shadows;
  renderer_.render(T_world_sensor, render_intrinsics_, Eigen::Vector3d(model_.params().projector_baseline_m, 0.0, 0.0),
                   projector, view_);
  if (render_intrinsics_.width_px == mount_.intrinsics.width_px) {
    model_.apply(view_, frame_index, t_s, out);
    return;
  }
  // Fast mode: replicate each modelled pixel over the 2 x 2 native pixels it stands for.
  model_.apply(view_, frame_index, t_s, scaled_);
  const int W = mount_.intrinsics.width_px, H = mount_.intrinsics.height_px, w = scaled_.width, h = scaled_.height;
  out.width = W;
  out.height = H;
  out.stamp_s = scaled_.stamp_s;
  out.mm.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
  const auto uW = static_cast<std::size_t>(W);
  const int pairs = std::min(w, W / 2);  // columns 2k and 2k + 1 repeat pixel k
  for (int v = 0; v < H; ++v) {
    std::uint16_t* __restrict dst = &out.mm[static_cast<std::size_t>(v) * uW];
    if (v % 2 == 1 && v / 2 < h) {  // the odd row repeats the even one above it
      std::memcpy(dst, dst - uW, uW * sizeof(std::uint16_t));
      continue;
    }
    const std::uint16_t* __restrict src = &scaled_.mm[static_cast<std::size_t>(std::min(h - 1, v / 2) * w)];
    for (int k = 0; k < pairs; ++k) {  // branch-free, so it vectorises
      dst[2 * k] = src[k];
      dst[2 * k + 1] = src[k];
    }
    for (int u = 2 * pairs; u < W; ++u) dst[u] = src[std::min(w - 1, u / 2)];
  }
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
