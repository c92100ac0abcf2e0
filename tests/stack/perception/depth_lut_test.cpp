// Intrinsic calibration (CoPilot §4.1) on simulated units: fit the per-pixel
// quadratics from flat walls at 0.5 ... 3.0 m, then check new walls at
// 0.75 ... 2.75 m, head-on and turned +-10 deg.

#include "stack/perception/depth_lut.h"
#include "stack/perception/wall_plane.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "worlds/world_geometry.h"

namespace copilot {
namespace {

const SensorMount& left_mount() {
  static const ChairModel m = load_chair_model(COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf");
  return sim::find_sensor(m, "left");
}

// The optical frame at 1.5 m height looking along world +x, turned by tilt about the vertical.
Eigen::Matrix3d R_world_optical(double tilt_deg) {
  return rotation_from_rpy(0, 0, tilt_deg * std::numbers::pi / 180.0) * rotation_body_optical();
}

// Frames of a matte wall at distance d (its plane x = d in the world) and the plane in the optical frame.
std::vector<WallCapture> walls(const SensorMount& mount, const sim::StructuredLightParams& p, double d, double tilt_deg,
                               int frames, std::uint64_t first_frame) {
  worlds::Scenario s;
  worlds::WorldGeometry g;
  g.parts.push_back({"wall", worlds::Part::Shape::kBox, {0.1, 14.0, 8.0},
                     Eigen::Isometry3d(Eigen::Translation3d(d + 0.05, 0, 3.0)), worlds::Material::kMatte, false});
  sim::DepthRenderer renderer(s, g, nullptr);
  sim::SimulatedDepthSensor sensor(renderer, mount, p, 17);
  const Eigen::Matrix3d R = R_world_optical(tilt_deg);
  const Transform3<frame::World, frame::Sensor> T(R, Eigen::Vector3d(0, 0, 1.5));
  std::vector<WallCapture> out(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    sensor.capture_at(T, 0.0, first_frame + static_cast<std::uint64_t>(f), out[static_cast<std::size_t>(f)].depth);
    out[static_cast<std::size_t>(f)].normal = R.transpose() * Eigen::Vector3d::UnitX();
    out[static_cast<std::size_t>(f)].offset_m = d;
  }
  return out;
}

struct Errors {
  double bias_m;    // mean over pixels of |mean over frames - truth|
  double spread_m;  // mean over pixels of the std over frames
};

Errors errors(const std::vector<WallCapture>& frames, const DepthIntrinsics& in, const DepthLut* lut) {
  double bias = 0.0, spread = 0.0;
  int n = 0;
  const WallCapture& c0 = frames.front();
  for (int v = 20; v < in.height_px - 20; v += 3) {
    for (int u = 20; u < in.width_px - 20; u += 3) {
      const auto i = static_cast<std::size_t>(v * in.width_px + u);
      double s1 = 0, s2 = 0;
      int k = 0;
      for (const auto& f : frames) {
        if (!f.depth.mm[i]) continue;
        double z = 1e-3 * f.depth.mm[i];
        if (lut) z *= lut->scale(i, z);
        s1 += z;
        s2 += z * z;
        ++k;
      }
      if (k < 3) continue;
      const double truth = c0.offset_m / c0.normal.dot(in.unproject(u, v));
      bias += std::abs(s1 / k - truth);
      spread += std::sqrt(std::max(0.0, (s2 - s1 * s1 / k) / (k - 1)));
      ++n;
    }
  }
  return {bias / n, spread / n};
}

// As copilot-calibrate does it: the wall's orientation from its frames (the mean
// of their RANSAC normals) in place of the true one; the offset stays the tape's.
std::vector<WallCapture> with_fitted_plane(std::vector<WallCapture> frames, const DepthIntrinsics& in) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& f : frames) sum += fit_wall_plane(f.depth, in).normal;
  for (auto& f : frames) f.normal = sum.normalized();
  return frames;
}

enum class Planes { kTrue, kFitted };

void calibrate_and_check(sim::DistortionModel distortion, const char* label, Planes planes = Planes::kTrue,
                         int test_frames = 12) {
  const SensorMount& mount = left_mount();
  sim::StructuredLightParams p = sim::structured_light_preset("carmine-1.09");
  p.distortion = distortion;
  const auto prepare = [&](std::vector<WallCapture> f) {
    return planes == Planes::kFitted ? with_fitted_plane(std::move(f), mount.intrinsics) : f;
  };
  std::vector<WallCapture> training;
  std::uint64_t frame = 0;
  for (double d : {0.5, 1.0, 1.5, 2.0, 2.5, 3.0}) {
    for (auto& c : prepare(walls(mount, p, d, 0.0, 6, frame))) training.push_back(std::move(c));
    frame += 20;
  }
  const DepthLut lut = fit_depth_lut(training, mount.intrinsics);
  for (double d : {0.75, 1.25, 1.75, 2.25, 2.75}) {
    for (double tilt : {0.0, -10.0, 10.0}) {
      const auto test = prepare(walls(mount, p, d, tilt, test_frames, 1000 + frame));
      frame += 20;
      const Errors before = errors(test, mount.intrinsics, nullptr);
      const Errors after = errors(test, mount.intrinsics, &lut);
      std::printf("%s, wall %.2f m, tilt %+3.0f: bias %5.1f -> %4.1f mm (%4.1fx), spread %4.1f -> %4.1f mm\n", label, d,
                  tilt, 1e3 * before.bias_m, 1e3 * after.bias_m, before.bias_m / after.bias_m, 1e3 * before.spread_m,
                  1e3 * after.spread_m);
      if (d >= 2.0) {
        EXPECT_GE(before.bias_m / after.bias_m, 5.0) << label << " at " << d << " m, tilt " << tilt;
      }
      EXPECT_LE(after.bias_m, before.bias_m) << label << " at " << d << " m, tilt " << tilt;
      EXPECT_LE(after.spread_m, 1.05 * before.spread_m) << label << " at " << d << " m, tilt " << tilt;
    }
  }
}

TEST(DepthLut, CalibratesAwayTheMeasuredRedwoodDistortion) {
  calibrate_and_check(sim::DistortionModel::kRedwood, "redwood");
}

TEST(DepthLut, CalibratesAwayASerialSeededPattern) {
  calibrate_and_check(sim::DistortionModel::kSynthetic, "synthetic");
}

// The bar with the planes fitted from the captures themselves, as on a real rig
// (16 frames per new wall: the per-pixel mean of fewer keeps noise the LUT cannot remove).
TEST(DepthLut, CalibratesAwayTheRedwoodDistortionWithFittedPlanes) {
  calibrate_and_check(sim::DistortionModel::kRedwood, "redwood, fitted planes", Planes::kFitted, 16);
}

TEST(DepthLut, FitPlaneRecoversTheWall) {
  sim::StructuredLightParams p = sim::structured_light_preset("ideal");
  const auto c = walls(left_mount(), p, 1.7, 10.0, 1, 0).front();
  const auto [n, d] = fit_plane(c.depth, left_mount().intrinsics);
  EXPECT_NEAR(d, 1.7, 0.003);
  EXPECT_GT(n.dot(c.normal), std::cos(0.3 * std::numbers::pi / 180.0));
}

TEST(DepthLut, BadCapturesAreNamedAndFilesRoundTrip) {
  const DepthIntrinsics& in = left_mount().intrinsics;
  std::vector<WallCapture> bad(1);
  bad[0].depth.width = 320;
  bad[0].depth.height = 240;
  bad[0].depth.mm.assign(320 * 240, 1000);
  EXPECT_THROW(
      {
        try {
          fit_depth_lut(bad, in);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("capture 0: 320x240, the sensor is 640x480"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  bad[0].depth.width = 640;
  bad[0].depth.height = 480;
  bad[0].depth.mm.assign(640 * 480, 0);
  EXPECT_THROW(fit_depth_lut(bad, in), std::invalid_argument);

  DepthLut lut;
  lut.serial = in.serial;
  lut.width = 4;
  lut.height = 2;
  lut.a = {0, 0, 0, 0, 0, 0, 0, 0.01f};
  lut.b = {0, 0, 0, 0, 0, 0, 0.02f, 0};
  lut.c = {1, 1, 1, 1, 1, 1.1f, 1, 1};
  const std::string path = ::testing::TempDir() + "/lut.yml.gz";
  save_depth_lut(lut, path);
  const DepthLut back = load_depth_lut(path);
  EXPECT_EQ(back.serial, lut.serial);
  EXPECT_EQ(back.c, lut.c);
  EXPECT_EQ(back.a, lut.a);
  DepthImage img;
  img.width = 4;
  img.height = 2;
  img.mm = {1000, 0, 1000, 1000, 1000, 1000, 2000, 2000};
  back.correct(img);
  EXPECT_EQ(img.mm[1], 0);
  EXPECT_EQ(img.mm[5], 1100);
  EXPECT_EQ(img.mm[6], 2080);   // (0.02 * 2 + 1) * 2 m
  EXPECT_EQ(img.mm[7], 2080);   // (0.01 * 4 + 1) * 2 m
  EXPECT_THROW(load_depth_lut("/nonexistent/lut.yml.gz"), std::runtime_error);
}

}  // namespace
}  // namespace copilot
