// The simulated calibration rig: it calibrates each of the chair's units as
// `copilot-calibrate intrinsic` would from real captures, and the LUT it makes
// removes the unit's distortion from walls it has not seen.
#include "sim/calibration_rig.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/sim_fixtures.h"

namespace copilot::sim {
namespace {

// Mean over pixels of |per-pixel mean depth - the wall| (a head-on wall at distance d: z = d everywhere).
double mean_abs_bias_m(const std::vector<DepthImage>& frames, double d, const DepthLut* lut) {
  const DepthImage& f0 = frames.front();
  double sum = 0.0;
  int n = 0;
  for (int v = 20; v < f0.height - 20; v += 4) {
    for (int u = 20; u < f0.width - 20; u += 4) {
      const auto i = static_cast<std::size_t>(v * f0.width + u);
      double s = 0.0;
      int k = 0;
      for (const auto& f : frames) {
        if (!f.mm[i]) continue;
        const double z = 1e-3 * f.mm[i];
        s += lut ? z * lut->scale(i, z) : z;
        ++k;
      }
      if (k < 4) continue;
      sum += std::abs(s / k - d);
      ++n;
    }
  }
  EXPECT_GT(n, 5000) << "too few pixels with returns";
  return sum / std::max(n, 1);
}

TEST(CalibrationRig, CalibratesEachUnitOfTheChairAndTheLutRemovesItsDistortion) {
  const ChairModel& chair = copilot::testing::test_chair();
  StructuredLightParams p = structured_light_preset("carmine-1.09");
  p.resolution_scale = 0.5;  // as the regression runs it (--fast-depth): the LUT is still per native pixel
  const auto luts = calibrate_simulated_chair(chair, p);
  ASSERT_EQ(luts.size(), chair.sensors.size());
  for (std::size_t k = 0; k < luts.size(); ++k) {
    ASSERT_TRUE(luts[k].has_value());
    EXPECT_EQ(luts[k]->serial, chair.sensors[k].intrinsics.serial);
    EXPECT_EQ(luts[k]->width, chair.sensors[k].intrinsics.width_px);
  }
  // A wall the rig did not capture, other noise: the measured Redwood distortion at 2.5 m is mostly gone.
  const auto wall = capture_wall(chair.sensors[0], p, 99, 2.5, 0.0, 10, 5000);
  const double before = mean_abs_bias_m(wall, 2.5, nullptr);
  const double after = mean_abs_bias_m(wall, 2.5, &*luts[0]);
  std::printf("wall at 2.5 m: mean |bias| %.1f mm raw, %.1f mm with the rig's LUT\n", 1e3 * before, 1e3 * after);
  EXPECT_GT(before, 0.01) << "the unit should be distorted by centimetres at 2.5 m";
  EXPECT_LT(after, before / 4.0);
}

}  // namespace
}  // namespace copilot::sim
