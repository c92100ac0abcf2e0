#pragma once
// Pinhole intrinsics of one depth sensor (native, unrotated image).

#include <Eigen/Core>

#include <optional>
#include <string>

namespace copilot {

class ParamReader;

struct DepthIntrinsics {
  std::string model{"carmine-1.09"};  // sensor class, selects the simulated noise preset
  std::string serial;                 // unit serial; seeds the per-unit distortion in simulation
  int width_px{640};
  int height_px{480};
  double hfov_deg{57.5};      // full field of view along the image rows (u)
  double vfov_deg{45.0};      // full field of view along the columns (v)
  double fx_px{0.0};          // focal lengths; derived from the FOVs unless given
  double fy_px{0.0};
  double cx_px{0.0};          // principal point; the image centre unless given
  double cy_px{0.0};
  double baseline_m{0.075};   // projector to camera baseline
  int border_px{12};          // no return within this many pixels of the image's edges (the measured unit's)
  double rate_hz{30.0};       // frame rate
  double min_range_m{0.35};   // nearest return
  double max_range_m{4.0};    // farthest return

  // Projects a point in the optical frame (z forward) to pixel coordinates;
  // nullopt if it is behind the camera or outside the image.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_sensor_m) const;
  // The same, nullopt also within border_px (plus margin_px) of the image's edges, where the unit
  // returns nothing.
  std::optional<Eigen::Vector2d> project_inside_border(const Eigen::Vector3d& p_sensor_m, double margin_px = 0.0) const;
  // The ray through pixel (u, v), scaled so that its z is 1.
  Eigen::Vector3d unproject(double u_px, double v_px) const;
};

// Reads the fields above; fills fx/fy/cx/cy from the FOV and size when absent.
void load(ParamReader& r, DepthIntrinsics& p);

}  // namespace copilot
