#pragma once
// Intrinsic depth calibration (CoPilot §4.1, eq. (1)): per pixel a quadratic
// K(i, j, z) = A z^2 + B z + C that scales a measured point onto the true
// surface, X*, Y*, Z* = K (X, Y, Z). Fitted from captures of a flat wall whose
// plane is known in the sensor frame; applied online at a few flops per pixel.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stack/core/depth_image.h"
#include "stack/core/depth_intrinsics.h"

namespace copilot {

// One wall capture: a depth frame and the wall's plane n . p = d in the
// sensor's optical frame (n unit, pointing away from the sensor, d > 0).
struct WallCapture {
  DepthImage depth;
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
  double offset_m{1.0};
};

struct DepthLut {
  std::string serial;
  int width{0};
  int height{0};
  std::vector<float> a, b, c;  // per pixel; K = a z^2 + b z + c (1 where never seen)

  // K for pixel index i at measured depth z (m).
  double scale(std::size_t i, double z_m) const { return (a[i] * z_m + b[i]) * z_m + c[i]; }
  // Corrects a frame in place (0 stays 0). Throws std::invalid_argument if the size differs.
  void correct(DepthImage& image) const;
};

struct LutFitParams {
  int min_captures{3};           // a pixel needs this many captures with a return to get its own fit
  double max_scale_error{0.2};   // |K - 1| beyond this is a bad return, not distortion
};

// Fits the per-pixel quadratics. Throws std::invalid_argument naming the first
// bad capture (wrong size, too few returns).
DepthLut fit_depth_lut(const std::vector<WallCapture>& captures, const DepthIntrinsics& intrinsics,
                       const LutFitParams& params = {});

// The least-squares plane through a capture's points (sensor frame), as (n, d) with
// n pointing away from the sensor; for checking and for captures without a known plane.
std::pair<Eigen::Vector3d, double> fit_plane(const DepthImage& depth, const DepthIntrinsics& intrinsics);

// OpenCV FileStorage (.yml, .yml.gz, .xml): serial, size and the three LUTs.
void save_depth_lut(const DepthLut& lut, const std::string& path);
DepthLut load_depth_lut(const std::string& path);  // throws std::runtime_error naming the file

}  // namespace copilot
