// The RANSAC wall plane (CoPilot §4.1): a known plane among outliers is
// recovered, a frame without a plane is "plane not found", and a rendered
// wall with the measured Redwood distortion gives its turn.

#include "stack/perception/wall_plane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/core/rng.h"
#include "worlds/world_geometry.h"

namespace copilot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

DepthIntrinsics vga() {
  DepthIntrinsics in;
  in.fx_px = in.fy_px = 570.3;
  in.cx_px = 319.5;
  in.cy_px = 239.5;
  return in;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

// A plane n . p = d with Gaussian depth noise (sigma_m), a fraction of the pixels
// replaced by random depths, and a box standing 0.6 m in front of the wall.
DepthImage plane_with_outliers(const DepthIntrinsics& in, const Eigen::Vector3d& n, double d, double sigma_m,
                               double outlier_fraction, std::uint64_t seed) {
  Rng rng = rng_for(seed, "wall_plane_test");
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::uniform_real_distribution<double> u01(0.0, 1.0), far(0.5, 4.0);
  DepthImage img;
  img.width = in.width_px;
  img.height = in.height_px;
  img.mm.assign(static_cast<std::size_t>(img.width * img.height), 0);
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      double z = d / n.dot(in.unproject(u, v)) + noise(rng);
      if (u > 380 && u < 520 && v > 150 && v < 400) z -= 0.6;  // a box in front
      if (u01(rng) < outlier_fraction) z = far(rng);
      if (u01(rng) < 0.05) z = 0.0;                               // no return
      img.mm[static_cast<std::size_t>(v * img.width + u)] = static_cast<std::uint16_t>(std::lround(1000.0 * z));
    }
  }
  return img;
}

TEST(WallPlane, RecoversAPlaneAmongOutliersWithinAFifthOfADegree) {
  const DepthIntrinsics in = vga();
  for (const auto& [yaw, pitch, d] : {std::tuple{12.0, 4.0, 1.8}, std::tuple{-7.0, -2.0, 2.6}, std::tuple{0.0, 0.0, 0.9}}) {
    const Eigen::Vector3d n =
        (Eigen::AngleAxisd(yaw * kDeg, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(pitch * kDeg, Eigen::Vector3d::UnitX()))
            .toRotationMatrix() * Eigen::Vector3d::UnitZ();
    const DepthImage img = plane_with_outliers(in, n, d, 0.003 * d * d, 0.3, static_cast<std::uint64_t>(100 * d));
    const WallPlane p = fit_wall_plane(img, in);
    EXPECT_LT(angle_deg(p.normal, n), 0.2) << "yaw " << yaw << ", pitch " << pitch << ", " << d << " m";
    EXPECT_NEAR(p.offset_m, d, 0.01);
    // 5 % no return, then 30 % random and the box (~11 % of the view) leave ~0.6 of the points on the wall.
    EXPECT_GT(p.inlier_fraction, 0.5);
    EXPECT_LT(p.inlier_fraction, 0.75);
    EXPECT_NEAR(optical_axis_angle_rad(p) / kDeg, angle_deg(n, Eigen::Vector3d::UnitZ()), 0.2);
  }
}

TEST(WallPlane, AFrameWithoutAPlaneIsPlaneNotFound) {
  const DepthIntrinsics in = vga();
  // Every pixel a random depth: no plane holds 30 % of them.
  const DepthImage noise = plane_with_outliers(in, Eigen::Vector3d::UnitZ(), 2.0, 0.0, 1.0, 7);
  try {
    fit_wall_plane(noise, in);
    ADD_FAILURE() << "a plane was found in random depths";
  } catch (const PlaneNotFound& e) {
    EXPECT_NE(std::string(e.what()).find("plane not found: the best plane holds"), std::string::npos) << e.what();
  }
  DepthImage empty;
  empty.width = in.width_px;
  empty.height = in.height_px;
  empty.mm.assign(static_cast<std::size_t>(in.width_px * in.height_px), 0);
  try {
    fit_wall_plane(empty, in);
    ADD_FAILURE() << "a plane was found in an empty frame";
  } catch (const PlaneNotFound& e) {
    EXPECT_NE(std::string(e.what()).find("plane not found: 0 returns"), std::string::npos) << e.what();
  }
  empty.width = 320;
  EXPECT_THROW(fit_wall_plane(empty, in), std::invalid_argument);
}

TEST(WallPlane, RenderedDistortedWallGivesItsTurn) {
  static const ChairModel chair = load_chair_model(COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf");
  const SensorMount& mount = sim::find_sensor(chair, "left");
  const sim::StructuredLightParams p = sim::structured_light_preset("carmine-1.09");  // measured Redwood distortion
  worlds::Scenario s;
  worlds::WorldGeometry g;
  g.parts.push_back({"wall", worlds::Part::Shape::kBox, {0.1, 14.0, 8.0},
                     Eigen::Isometry3d(Eigen::Translation3d(2.5 + 0.05, 0, 3.0)), worlds::Material::kMatte, false});
  sim::DepthRenderer renderer(s, g, nullptr);
  sim::SimulatedDepthSensor sensor(renderer, mount, p, 3);
  for (double tilt : {0.0, 5.0, -10.0}) {
    const Eigen::Matrix3d R = rotation_from_rpy(0, 0, tilt * kDeg) * rotation_body_optical();
    DepthImage img;
    sensor.capture_at(Transform3<frame::World, frame::Sensor>(R, Eigen::Vector3d(0, 0, 1.5)), 0.0, 1, img);
    const WallPlane w = fit_wall_plane(img, mount.intrinsics);
    EXPECT_LT(angle_deg(w.normal, R.transpose() * Eigen::Vector3d::UnitX()), 0.5) << "tilt " << tilt;
    EXPECT_NEAR(optical_axis_angle_rad(w) / kDeg, std::abs(tilt), 0.5);
    EXPECT_GT(w.inlier_fraction, 0.8);
  }
}

}  // namespace
}  // namespace copilot
