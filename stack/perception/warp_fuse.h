#pragma once
// Warp & fuse (CoPilot §4.2): both sensors' depth frames, back-projected to 3D,
// moved into the common frame F (the vehicle's orientation, origin midway
// between the sensors) and projected into F's own depth image I_D with
// nearest-neighbour placement, the closer point winning. With the chair on
// level floor F is gravity-aligned, so a vertical edge in the world is a
// vertical column of I_D.

#include <cstdint>
#include <vector>

#include "stack/core/chair_model.h"
#include "stack/core/depth_image.h"
#include "stack/core/pose.h"
#include "stack/perception/depth_lut.h"

namespace copilot {

class ParamReader;

// F's virtual pinhole camera: looks along F's +x, image u to the right (-y), v down (-z).
struct FusedImageParams {
  int width_px{360};
  int height_px{240};
  double hfov_deg{90.0};  // horizontal field of view, centred (both sensors together span ~84 deg at 1 m)
  double up_deg{25.0};    // above the horizon at the top row
  double down_deg{42.0};  // below the horizon at the bottom row
  int stride{2};          // use every stride-th sensor pixel in u and v (VGA into 360x240: 2 is enough)
};
void load(ParamReader& r, FusedImageParams& p);

// Whether a sensor sees a point: its pose and pinhole (model and serial left empty, so that copying
// a FusedDepth allocates nothing for it).
struct SensorView {
  Transform3<frame::Sensor, frame::Vehicle> T_sensor_vehicle;
  DepthIntrinsics pinhole;
  // In the image and beyond the minimum range (along the optical axis).
  bool sees(const Eigen::Vector3d& p_vehicle_m) const {
    const Eigen::Vector3d q = T_sensor_vehicle * p_vehicle_m;
    return q.z() > pinhole.min_range_m && pinhole.project(q).has_value();
  }
  // Seen and returned: also not within the border of the sensor's image where the unit returns
  // nothing (pinhole.border_px), nor margin_px more.
  bool returns(const Eigen::Vector3d& p_vehicle_m, double margin_px = 0.0) const {
    const Eigen::Vector3d q = T_sensor_vehicle * p_vehicle_m;
    return q.z() > pinhole.min_range_m && pinhole.project_inside_border(q, margin_px).has_value();
  }
};

// I_D: forward distance along F's x (m) per pixel, 0 where nothing was seen.
struct FusedDepth {
  int width{0};
  int height{0};
  double fx_px{0}, fy_px{0}, cx_px{0}, cy_px{0};
  Eigen::Vector3d origin_vehicle_m{Eigen::Vector3d::Zero()};  // F's origin in the vehicle frame
  std::vector<float> x_m;
  std::vector<std::uint8_t> sensor;                   // per pixel: which sensor's point won (ray tracing starts there)
  std::vector<Eigen::Vector3d> sensor_origins_vehicle_m;  // each sensor's optical centre, vehicle frame
  std::vector<Eigen::Vector3d> sensor_axes_vehicle;       // each sensor's optical axis, vehicle frame
  std::vector<double> sensor_min_range_m;                 // each sensor's nearest return, along that axis
  std::vector<SensorView> sensor_views;                   // what each sensor can see

  float at(int u, int v) const { return x_m[static_cast<std::size_t>(v * width + u)]; }
  // The lateral (y) and vertical (z) F coordinates of pixel (u, v) at forward distance x.
  double y_at(int u, double x) const { return -(u - cx_px) / fx_px * x; }
  double z_at(int v, double x) const { return -(v - cy_px) / fy_px * x; }
  // Per row, the vertical F coordinate per metre of forward distance: z_at(v, x) = rise[v] x.
  std::vector<float> rise_per_row() const {
    std::vector<float> rise;
    rise_per_row(rise);
    return rise;
  }
  // The same into `rise` (no allocation once it holds a row per row).
  void rise_per_row(std::vector<float>& rise) const {
    rise.resize(static_cast<std::size_t>(height));
    for (int v = 0; v < height; ++v) rise[static_cast<std::size_t>(v)] = static_cast<float>(z_at(v, 1.0));
  }
  // The pixel column through lateral offset y at forward distance x (may be off the image).
  double column_of(double x, double y) const { return cx_px - fx_px * y / x; }
};

class WarpFuse {
 public:
  // Precomputes each sensor pixel's ray in F. sensors: the chair's mounts, in
  // the order their frames will be passed to fuse().
  WarpFuse(const std::vector<SensorMount>& sensors, const FusedImageParams& params = {});

  // Applies sensor k's intrinsic LUT (§4.1) to the pixels fuse() reads, as they
  // are fused: the same result as DepthLut::correct() on the whole frame first,
  // at a quarter of the pixels (stride 2) and no extra pass. nullptr removes it.
  // Throws std::invalid_argument if k is out of range or the LUT's size is not
  // the sensor's.
  void set_lut(std::size_t k, const DepthLut* lut);

  // Fuses one frame per sensor (same order as the constructor); a frame of the
  // wrong size is skipped and counted, never read out of bounds.
  void fuse(const std::vector<const DepthImage*>& frames, FusedDepth& out);
  const FusedDepth& geometry() const { return template_; }
  std::uint64_t rejected_frames() const { return rejected_; }

 private:
  struct SensorRays {
    int width{0};
    int height{0};
    int cols{0};                       // pixels fused per row: every stride-th
    Eigen::Vector3f origin_F;          // sensor centre in F
    // Per fused pixel (every stride-th in u and v, row-major), as separate
    // arrays so the projection vectorises: the ray in F (times depth z gives
    // the point) and the LUT's (a, b, c), (0, 0, 1) where uncorrected.
    std::vector<float> rx, ry, rz, a, b, c;
  };
  FusedImageParams params_;
  std::vector<SensorRays> sensors_;
  FusedDepth template_;
  std::vector<std::uint32_t> keys_;     // W*H + 1: the nearest point's key (distance and sensor); the last cell takes every invalid point
  std::vector<std::uint32_t> row_key_;  // one sensor row's points: key, target cell
  std::vector<int> row_cell_;
  std::uint64_t rejected_{0};
};

}  // namespace copilot
