// The obstacle scan: what one fused frame tells the costmap, per column of I_D.
#include "stack/app/obstacle_scan.h"

#include <gtest/gtest.h>

namespace copilot {
namespace {

// One column of I_D, F's origin 0.4 m above the floor: a floor pixel at forward distance x sits
// on row 200 + 160 / x.
FusedDepth one_column() {
  FusedDepth d;
  d.width = 1;
  d.height = 400;
  d.fx_px = d.fy_px = 400.0;
  d.cx_px = 0.0;
  d.cy_px = 200.0;
  d.origin_vehicle_m = Eigen::Vector3d(0.0, 0.0, 0.4);
  d.x_m.assign(400, 0.0f);
  for (int v = 307; v <= 323; ++v) d.x_m[static_cast<std::size_t>(v)] = static_cast<float>(160.0 / (v - 200));  // floor 1.30-1.50 m
  return d;
}

double free_to(const FusedDepth& d) {
  ObstacleScan scan;
  obstacle_scan(d, -0.4, ObstacleScanParams{}, scan);
  EXPECT_EQ(scan.rays.size(), 1u);
  if (scan.rays.empty()) return -1.0;
  EXPECT_FALSE(scan.rays.front().hit);
  return scan.rays.front().end_m.x();
}

// A column that sees the floor up to 1.5 m and then nothing (a leaf's face at a grazing angle
// returns nothing) is free up to 1.5 m, however far one stray pixel (an edge's jitter) lands.
TEST(ObstacleScan, FreeOnlyAsFarAsReturnsAgree) {
  FusedDepth d = one_column();
  EXPECT_NEAR(free_to(d), 1.5, 0.01);
  d.x_m[100] = 3.5f;  // one pixel 1.3 m up at 3.5 m: no obstacle (one pixel), and no free space to it
  EXPECT_NEAR(free_to(d), 1.5, 0.01);
  for (int v = 245; v <= 247; ++v) d.x_m[static_cast<std::size_t>(v)] = 3.5f;  // the floor at 3.5 m, three rows
  EXPECT_NEAR(free_to(d), 3.5, 0.01);
}

TEST(ObstacleScan, AnObstacleIsThreeAgreeingPixelsInTheBand) {
  FusedDepth d = one_column();
  for (int v = 120; v <= 121; ++v) d.x_m[static_cast<std::size_t>(v)] = 1.2f;  // two pixels ~0.6 m up at 1.2 m
  ObstacleScan scan;
  obstacle_scan(d, -0.4, ObstacleScanParams{}, scan);
  ASSERT_EQ(scan.rays.size(), 1u);
  EXPECT_FALSE(scan.rays.front().hit);
  d.x_m[122] = 1.21f;
  obstacle_scan(d, -0.4, ObstacleScanParams{}, scan);
  ASSERT_EQ(scan.rays.size(), 1u);
  EXPECT_TRUE(scan.rays.front().hit);
  EXPECT_NEAR(scan.rays.front().end_m.x(), 1.2, 1e-6);
}

}  // namespace
}  // namespace copilot
