#include "stack/perception/warp_fuse.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include "stack/core/cpu_dispatch.h"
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
  for (const auto& s : sensors) {
    f.sensor_origins_vehicle_m.push_back(s.T_vehicle_sensor.translation());
    f.sensor_axes_vehicle.push_back(s.T_vehicle_sensor.rotation().col(2));
    f.sensor_min_range_m.push_back(s.intrinsics.min_range_m);
    SensorView view{s.T_vehicle_sensor.inverse(), s.intrinsics};
    view.pinhole.model.clear();
    view.pinhole.serial.clear();
    f.sensor_views.push_back(view);
  }

  for (const auto& s : sensors) {
    SensorRays r;
    r.width = s.intrinsics.width_px;
    r.height = s.intrinsics.height_px;
    const Eigen::Matrix3d R = s.T_vehicle_sensor.rotation();  // F has the vehicle's orientation
    r.origin_F = (s.T_vehicle_sensor.translation() - mid).cast<float>();
    // Only the pixels fuse() reads (every stride-th in u and v), packed: a quarter of the memory at stride 2.
    r.cols = (r.width + p.stride - 1) / p.stride;
    for (int v = 0; v < r.height; v += p.stride) {
      for (int u = 0; u < r.width; u += p.stride) {
        const Eigen::Vector3f ray = (R * s.intrinsics.unproject(u, v)).cast<float>();
        r.rx.push_back(ray.x());
        r.ry.push_back(ray.y());
        r.rz.push_back(ray.z());
      }
    }
    r.a.assign(r.rx.size(), 0.0f);
    r.b.assign(r.rx.size(), 0.0f);
    r.c.assign(r.rx.size(), 1.0f);
    sensors_.push_back(std::move(r));
  }
}

void WarpFuse::set_lut(std::size_t k, const DepthLut* lut) {
  if (k >= sensors_.size()) {
    throw std::invalid_argument("warp & fuse: no sensor " + std::to_string(k) + " for a depth LUT (" +
                                std::to_string(sensors_.size()) + " sensors)");
  }
  SensorRays& s = sensors_[k];
  if (lut && (lut->width != s.width || lut->height != s.height ||
              lut->a.size() != static_cast<std::size_t>(s.width * s.height) || lut->b.size() != lut->a.size() ||
              lut->c.size() != lut->a.size())) {
    throw std::invalid_argument("depth LUT of " + lut->serial + " is " + std::to_string(lut->width) + "x" +
                                std::to_string(lut->height) + ", sensor " + std::to_string(k) + " " +
                                std::to_string(s.width) + "x" + std::to_string(s.height));
  }
  std::size_t j = 0;
  for (int v = 0; v < s.height; v += params_.stride) {
    for (int u = 0; u < s.width; u += params_.stride, ++j) {
      const auto i = static_cast<std::size_t>(v * s.width + u);
      s.a[j] = lut ? lut->a[i] : 0.0f;
      s.b[j] = lut ? lut->b[i] : 0.0f;
      s.c[j] = lut ? lut->c[i] : 1.0f;
    }
  }
}

namespace {

// One row of a sensor's fused pixels, for project_row.
struct ProjectedRow {
  const std::uint16_t* mm;
  int stride;
  const float *rx, *ry, *rz, *la, *lb, *lc;
  float ox, oy, oz, fx, fy, cx, cy;
  int W, H, dump;
  std::uint32_t id, id_mask;  // the sensor, in the key's low bits
};

// A fused cell's key: the point's forward distance x (> 0) as float bits, whose order as
// integers is the order of the distances, with the sensor's index in the lowest bits (a
// relative change of 2^-23 per bit, a micrometre at 10 m). The nearest point is the smallest
// key: one branch-free min per point, where a compare and two stores mispredicted.
constexpr std::uint32_t kEmptyKey = 0x7F800000U;  // +inf
inline std::uint32_t fused_key(float x, std::uint32_t id, std::uint32_t id_mask) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & ~id_mask) | id;
}

// Each pixel's point in F (the LUT applied), its I_D cell (dump: none) and key.
// Branch-free, so it vectorises; compiled for AVX2 as well as the baseline, the CPU choosing at
// load time (GCC function multi-versioning).
COPILOT_AVX2_CLONE void project_row(const ProjectedRow& r, int n,
                                                                           std::uint32_t* __restrict row_key, int* __restrict row_cell) {
  const std::uint16_t* __restrict mm = r.mm;
  const float* __restrict rx = r.rx;
  const float* __restrict ry = r.ry;
  const float* __restrict rz = r.rz;
  const float* __restrict la = r.la;
  const float* __restrict lb = r.lb;
  const float* __restrict lc = r.lc;
  const int stride = r.stride;
  const float ox = r.ox, oy = r.oy, oz = r.oz, fx = r.fx, fy = r.fy, cx = r.cx, cy = r.cy;
  const auto Wf = static_cast<float>(r.W), Hf = static_cast<float>(r.H);
  const int W = r.W, dump = r.dump;
  const std::uint32_t id = r.id, id_mask = r.id_mask;
  for (int j = 0; j < n; ++j) {
    float z = 1e-3f * static_cast<float>(mm[j * stride]);
    z *= (la[j] * z + lb[j]) * z + lc[j];  // X*, Y*, Z* = K (X, Y, Z), eq. (1)
    const float px = ox + z * rx[j];
    const float py = oy + z * ry[j];
    const float pz = oz + z * rz[j];
    const float inv = 1.0f / (px > 0.05f ? px : 0.05f);
    const float uu = cx - fx * py * inv;
    const float vv = cy - fy * pz * inv;
    const bool in = (z > 0.0f) & (px > 0.05f) & (uu >= 0.0f) & (vv >= 0.0f) & (uu < Wf) & (vv < Hf);
    float uc = uu > 0.0f ? uu : 0.0f;  // clamped, so the casts are defined; one compare per select vectorises
    uc = uc < Wf - 1.0f ? uc : Wf - 1.0f;
    float vc = vv > 0.0f ? vv : 0.0f;
    vc = vc < Hf - 1.0f ? vc : Hf - 1.0f;
    const int cell = static_cast<int>(vc) * W + static_cast<int>(uc);
    row_cell[j] = in ? cell : dump;
    row_key[j] = fused_key(px, id, id_mask);
  }
}

}  // namespace

void WarpFuse::fuse(const std::vector<const DepthImage*>& frames, FusedDepth& out) {
  if (out.width != template_.width || out.height != template_.height) out = template_;
  const int W = template_.width;
  const int H = template_.height;
  const auto cells = static_cast<std::size_t>(W * H);
  // Fused into a private buffer one cell longer than I_D: a point that misses
  // I_D (no return, behind F, off the image) is sent to the last cell, so the
  // loop has no unpredictable branch; empty cells hold +inf until the copy out.
  keys_.assign(cells + 1, kEmptyKey);
  std::uint32_t* const keys = keys_.data();
  std::uint32_t id_mask = 0;  // enough low bits for every sensor's index
  while (id_mask + 1 < sensors_.size()) id_mask = 2 * id_mask + 1;
  const auto fx = static_cast<float>(template_.fx_px);
  const auto fy = static_cast<float>(template_.fy_px);
  const auto cx = static_cast<float>(template_.cx_px) + 0.5f;  // + 0.5: truncation rounds to the nearest column
  const auto cy = static_cast<float>(template_.cy_px) + 0.5f;
  const int dump = static_cast<int>(cells);
  const int stride = params_.stride;
  for (std::size_t k = 0; k < sensors_.size() && k < frames.size(); ++k) {
    const DepthImage* img = frames[k];
    const SensorRays& s = sensors_[k];
    if (!img || img->width != s.width || img->height != s.height ||
        img->mm.size() != static_cast<std::size_t>(s.width * s.height)) {
      ++rejected_;
      continue;
    }
    const auto id = static_cast<std::uint32_t>(k);
    const float ox = s.origin_F.x(), oy = s.origin_F.y(), oz = s.origin_F.z();
    const int n = s.cols;
    row_key_.resize(static_cast<std::size_t>(n));
    row_cell_.resize(static_cast<std::size_t>(n));
    std::uint32_t* const row_key = row_key_.data();
    int* const row_cell = row_cell_.data();
    std::size_t first = 0;  // this row's first fused pixel
    for (int v = 0; v < s.height; v += stride, first += static_cast<std::size_t>(n)) {
      const std::uint16_t* mm = &img->mm[static_cast<std::size_t>(v * s.width)];
      const float* rx = &s.rx[first];
      const float* ry = &s.ry[first];
      const float* rz = &s.rz[first];
      const float* la = &s.a[first];
      const float* lb = &s.b[first];
      const float* lc = &s.c[first];
      // Project the row, then keep the nearest point per cell.
      project_row(ProjectedRow{mm, stride, rx, ry, rz, la, lb, lc, ox, oy, oz, fx, fy, cx, cy, W, H, dump, id, id_mask}, n, row_key,
                  row_cell);
      for (int j = 0; j < n; ++j) {
        const int i = row_cell[j];
        keys[i] = std::min(keys[i], row_key[j]);
      }
    }
  }
  float* const x = out.x_m.data();
  std::uint8_t* const who = out.sensor.data();
  const std::uint32_t* const key = keys;
  for (std::size_t i = 0; i < cells; ++i) {  // branch-free, so it vectorises
    const std::uint32_t bits = key[i] & ~id_mask;
    float nearest;
    std::memcpy(&nearest, &bits, sizeof nearest);
    x[i] = key[i] == kEmptyKey ? 0.0f : nearest;
    who[i] = static_cast<std::uint8_t>(key[i] & id_mask);
  }
}

}  // namespace copilot
