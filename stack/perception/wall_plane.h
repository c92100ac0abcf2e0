#pragma once
// The dominant plane of one depth frame by RANSAC (PCL's plane model), for the
// intrinsic calibration's wall captures (CoPilot §4.1: "the plane orientation
// by RANSAC") and the live `copilot-calibrate align` feedback. PCL stays inside
// wall_plane.cpp; this header exposes Eigen only.

#include <cstddef>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "stack/core/depth_image.h"
#include "stack/core/depth_intrinsics.h"

namespace copilot {

struct WallPlaneParams {
  int stride_px{4};                   // back-project every stride-th pixel in u and in v
  // Inlier band half-width: threshold_m plus threshold_per_m2 times the median depth squared
  // (structured light's noise and distortion grow as z^2). Wide enough to take in the whole of a
  // wall an uncalibrated sensor bends (Redwood: a narrower band locks onto a patch and tilts the
  // plane by 0.7-1.9 deg at 2-3 m; this band gives the least-squares plane of the wall, 0.25-0.4 deg).
  double threshold_m{0.005};
  double threshold_per_m2{0.008};
  int max_iterations{400};            // RANSAC hypotheses
  double probability{0.999};          // RANSAC's confidence to stop early
  double min_inlier_fraction{0.3};    // of the valid sampled points; fewer and the plane is not found
  std::size_t min_points{200};        // valid sampled points needed to try at all
  bool refine_least_squares{true};    // re-fit the plane to the inliers by least squares (two rounds)
};

// A plane n . p = d in the sensor's optical frame: n unit, pointing away from
// the sensor (n . p > 0 for the points on it), d > 0 the distance in metres.
struct WallPlane {
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
  double offset_m{0.0};
  double inlier_fraction{0.0};  // inliers / valid sampled points
  std::size_t inliers{0};
  std::size_t points{0};        // valid sampled points
};

// "Plane not found": too few returns, or no plane holds min_inlier_fraction of them.
class PlaneNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Fits the dominant plane. Deterministic (PCL's fixed sampler seed). Throws
// PlaneNotFound saying why, std::invalid_argument if the frame's size differs
// from the intrinsics'.
WallPlane fit_wall_plane(const DepthImage& depth, const DepthIntrinsics& intrinsics, const WallPlaneParams& params = {});

// The angle (rad) between the optical axis (+z) and the plane's normal: 0 when
// the sensor is square to the wall.
double optical_axis_angle_rad(const WallPlane& plane);

}  // namespace copilot
