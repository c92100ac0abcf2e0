#include "stack/perception/warp_fuse.h"

#include <cmath>
#include <numbers>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, FusedImageParams& p) {
  r.field("width_px", p.width_px);
  r.field("height_px", p.height_px);
  r.field("hfov_deg", p.hfov_deg);
  r.field("up_deg", p.up_deg);
  r.field("down_deg", p.down_deg);
  r.field("stride", p.stride);
  r.ensure(p.width_px > 0 && p.height_px > 0, "width_px", "width_px and height_px must be positive");
  r.ensure(p.hfov_deg > 10.0 && p.hfov_deg < 170.0, "hfov_deg", "must be in (10, 170)");
  r.ensure(p.up_deg > -80.0 && p.down_deg > -80.0 && p.up_deg + p.down_deg > 5.0, "down_deg",
           "up_deg + down_deg must exceed 5 degrees");
  r.ensure(p.stride >= 1 && p.stride <= 16, "stride", "must be in 1..16");
}

WarpFuse::WarpFuse(const std::vector<SensorMount>& sensors, const FusedImageParams& p) : params_(p) {
  const double deg = std::numbers::pi / 180.0;
  FusedDepth& f = template_;
  f.width = p.width_px;
  f.height = p.height_px;
  f.fx_px = 0.5 * p.width_px / std::tan(0.5 * p.hfov_deg * deg);
  f.fy_px = p.height_px / (std::tan(p.up_deg * deg) + std::tan(p.down_deg * deg));
  f.cx_px = 0.5 * (p.width_px - 1);
  f.cy_px = f.fy_px * std::tan(p.up_deg * deg) - 0.5;
  Eigen::Vector3d mid = Eigen::Vector3d::Zero();
  for (const auto& s : sensors) mid += s.T_vehicle_sensor.translation();
  if (!sensors.empty()) mid /= static_cast<double>(sensors.size());
  f.origin_vehicle_m = mid;
  f.x_m.assign(static_cast<std::size_t>(f.width * f.height), 0.0f);
  f.sensor.assign(f.x_m.size(), 0);
  for (const auto& s : sensors) f.sensor_origins_vehicle_m.push_back(s.T_vehicle_sensor.translation());

  for (const auto& s : sensors) {
    SensorRays r;
    r.width = s.intrinsics.width_px;
    r.height = s.intrinsics.height_px;
    const Eigen::Matrix3d R = s.T_vehicle_sensor.rotation();  // F has the vehicle's orientation
    r.origin_F = (s.T_vehicle_sensor.translation() - mid).cast<float>();
    // Only the pixels fuse() reads (every stride-th in u and v), packed: a quarter of the memory at stride 2.
    r.ray.clear();
    r.ray.reserve(static_cast<std::size_t>(((r.width + p.stride - 1) / p.stride) * ((r.height + p.stride - 1) / p.stride)));
    for (int v = 0; v < r.height; v += p.stride) {
      for (int u = 0; u < r.width; u += p.stride) r.ray.push_back((R * s.intrinsics.unproject(u, v)).cast<float>());
    }
    sensors_.push_back(std::move(r));
  }
}

void WarpFuse::fuse(const std::vector<const DepthImage*>& frames, FusedDepth& out) {
  if (out.width != template_.width || out.height != template_.height) out = template_;
  std::fill(out.x_m.begin(), out.x_m.end(), 0.0f);
  const auto fx = static_cast<float>(template_.fx_px);
  const auto fy = static_cast<float>(template_.fy_px);
  const auto cx = static_cast<float>(template_.cx_px);
  const auto cy = static_cast<float>(template_.cy_px);
  const int W = template_.width;
  const int H = template_.height;
  const int stride = params_.stride;
  for (std::size_t k = 0; k < sensors_.size() && k < frames.size(); ++k) {
    const DepthImage* img = frames[k];
    const SensorRays& s = sensors_[k];
    if (!img || img->width != s.width || img->height != s.height ||
        img->mm.size() != static_cast<std::size_t>(s.width * s.height)) {
      ++rejected_;
      continue;
    }
    const Eigen::Vector3f* rays = s.ray.data();
    for (int v = 0; v < s.height; v += stride) {
      const std::uint16_t* row = &img->mm[static_cast<std::size_t>(v * s.width)];
      for (int u = 0; u < s.width; u += stride, ++rays) {
        if (!row[u]) continue;
        const float z = 1e-3f * static_cast<float>(row[u]);
        const Eigen::Vector3f p = s.origin_F + z * *rays;
        if (p.x() <= 0.05f) continue;
        const float inv = 1.0f / p.x();
        const float uu = cx - fx * p.y() * inv + 0.5f;
        const float vv = cy - fy * p.z() * inv + 0.5f;
        if (uu < 0.0f || vv < 0.0f) continue;  // (a cast would round -0.7 up to column 0)
        const int uf = static_cast<int>(uu);
        const int vf = static_cast<int>(vv);
        if (uf >= W || vf >= H) continue;
        const auto i = static_cast<std::size_t>(vf * W + uf);
        float& cell = out.x_m[i];
        if (cell == 0.0f || p.x() < cell) {
          cell = p.x();
          out.sensor[i] = static_cast<std::uint8_t>(k);
        }
      }
    }
  }
}

}  // namespace copilot
