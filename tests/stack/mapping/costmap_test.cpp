#include "stack/mapping/costmap.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "stack/core/yaml_params.h"

namespace copilot {
namespace {

// The URDF chair's footprint, approximately: 0.99 x 0.61 m, drive axle at mid-length.
Polygon2 chair_footprint() { return Polygon2::rectangle({-0.495, -0.305}, {0.495, 0.305}); }

using Pose = Transform2<frame::Odom, frame::Vehicle>;

ObstacleScan fan(double range_m, bool hit, double half_angle_rad, int rays) {
  ObstacleScan s;
  for (int i = 0; i < rays; ++i) {
    const double a = -half_angle_rad + 2.0 * half_angle_rad * i / (rays - 1);
    s.rays.push_back({Eigen::Vector2d::Zero(), range_m * Eigen::Vector2d(std::cos(a), std::sin(a)), hit});
  }
  return s;
}

TEST(Costmap, AStrayReturnIsNoObstacleASecondMakesOne) {
  RollingCostmap map({}, chair_footprint());
  map.update(fan(2.0, true, 0.3, 61), Pose{});
  EXPECT_NE(map.state_at({2.01, 0.0}), CellState::kOccupied);  // one frame's flying pixel or noise
  EXPECT_GT(map.distance_m({1.5, 0.0}), 1.0);
  map.update(fan(2.0, true, 0.3, 61), Pose{});
  EXPECT_EQ(map.state_at({2.01, 0.0}), CellState::kOccupied);
}

TEST(Costmap, MarksHitsClearsBeforeThemLeavesTheRestUnknown) {
  RollingCostmap map({}, chair_footprint());
  for (int i = 0; i < 2; ++i) map.update(fan(2.0, true, 0.3, 61), Pose{});  // two frames: see occupied_log_odds
  EXPECT_EQ(map.state_at({2.01, 0.0}), CellState::kOccupied);
  EXPECT_EQ(map.state_at({1.0, 0.0}), CellState::kFree);
  EXPECT_EQ(map.state_at({0.2, 0.0}), CellState::kFree);
  EXPECT_EQ(map.state_at({2.6, 0.0}), CellState::kUnknown);   // behind the obstacle
  EXPECT_EQ(map.state_at({0.0, 2.0}), CellState::kUnknown);   // outside the fan
  EXPECT_NEAR(map.distance_m({1.5, 0.0}), 0.5, 0.06);
}

TEST(Costmap, AMovedObstacleIsClearedByLaterRays) {
  RollingCostmap map({}, chair_footprint());
  for (int i = 0; i < 2; ++i) map.update(fan(2.0, true, 0.3, 61), Pose{});
  ASSERT_EQ(map.state_at({2.01, 0.0}), CellState::kOccupied);
  // The obstacle went away: rays now end at 3 m on something else.
  for (int i = 0; i < 4; ++i) map.update(fan(3.0, true, 0.3, 61), Pose{});
  EXPECT_EQ(map.state_at({2.01, 0.0}), CellState::kFree);
  EXPECT_EQ(map.state_at({3.01, 0.0}), CellState::kOccupied);
  // Rays beyond max range clear up to it and mark nothing.
  RollingCostmap far({}, chair_footprint());
  far.update(fan(6.0, true, 0.1, 11), Pose{});
  EXPECT_EQ(far.state_at({3.9, 0.0}), CellState::kFree);
  EXPECT_EQ(far.state_at({4.2, 0.0}), CellState::kUnknown);
}

// paper_00015: a door leaf seen end-on (4.5 cm) is one cell; rays from the other sensor that
// pass its edge a few centimetres away, to the wall beyond, cross that cell. They must not wipe
// it once it has been seen steadily; a ray through where it was hit (the leaf gone) still does.
TEST(Costmap, ARayGrazingAThinObstacleLeavesItARayThroughItClearsIt) {
  // The leaf's end at y = 0.012, inside the cell of y 0.00 .. 0.05. Rays along x stay in one row
  // of cells, so which cells they cross is exact.
  const Eigen::Vector2d edge(1.512, 0.012);
  const auto along = [](double y, bool hit, double to_x) {
    ObstacleScan s;
    s.rays.push_back({Eigen::Vector2d(0.3, y), Eigen::Vector2d(to_x, y), hit});
    return s;
  };
  const auto hit_it = [&](RollingCostmap& map, int scans) {
    for (int i = 0; i < scans; ++i) map.update(along(edge.y(), true, edge.x()), Pose{});
    ASSERT_EQ(map.state_at(edge), CellState::kOccupied);
  };
  const int steady = CostmapParams{}.graze_min_hits;  // a surface seen steadily (a third of a second)
  // Grazing: rays 3.0 and 3.5 cm beside the edge, through the same cell, to a wall at 3 m.
  ObstacleScan grazing = along(0.042, false, 3.0);
  grazing.rays.push_back(along(0.047, false, 3.0).rays.front());
  RollingCostmap map({}, chair_footprint());
  hit_it(map, steady);
  for (int i = 0; i < 30; ++i) map.update(grazing, Pose{});
  EXPECT_EQ(map.state_at(edge), CellState::kOccupied);
  // A cell hit in a few scans only (stray returns, flying pixels) has no such protection.
  RollingCostmap stray({}, chair_footprint());
  hit_it(stray, 3);
  for (int i = 0; i < 30; ++i) stray.update(grazing, Pose{});
  EXPECT_EQ(stray.state_at(edge), CellState::kFree);
  // With graze_m = 0 (any ray through the cell clears it) they wipe it.
  CostmapParams any;
  any.graze_m = 0.0;
  RollingCostmap old(any, chair_footprint());
  hit_it(old, steady);
  for (int i = 0; i < 30; ++i) old.update(grazing, Pose{});
  EXPECT_EQ(old.state_at(edge), CellState::kFree);
  // A ray through where it was hit (the leaf has gone) clears it.
  for (int i = 0; i < 10; ++i) map.update(along(0.015, false, 3.0), Pose{});
  EXPECT_EQ(map.state_at(edge), CellState::kFree);
}

// paper_00015 at full resolution: swinging past a leaf swung towards it, the chair's sensor came
// within 0.22 m of the leaf's end (nearer than a Carmine's 0.35 m minimum range, so the end
// returns nothing) and a ray along the leaf's face, 2 mm off it by its own geometry, wiped the
// end: the wheel met it 1.2 s later. A steadily seen cell in a sensor's blind zone is kept.
TEST(Costmap, ASteadySurfaceInTheSensorsBlindZoneIsNotWipedByItsRays) {
  const Eigen::Vector2d end(1.012, 0.012);  // in the cell x 1.00 .. 1.05, y 0.00 .. 0.05
  const auto ray = [](double from_x, double y, bool hit, double to_x) {
    ObstacleScan s;
    s.rays.push_back({Eigen::Vector2d(from_x, y), Eigen::Vector2d(to_x, y), hit});
    return s;
  };
  const int steady = CostmapParams{}.graze_min_hits;
  const auto seen_then_passed = [&](const CostmapParams& p, double sensor_x) {
    RollingCostmap map(p, chair_footprint());
    for (int i = 0; i < steady; ++i) map.update(ray(0.2, end.y(), true, end.x()), Pose{});
    EXPECT_EQ(map.state_at(end), CellState::kOccupied);
    // Rays through the very point it was hit (within graze_m), to a wall at 3 m.
    for (int i = 0; i < 30; ++i) map.update(ray(sensor_x, 0.013, false, 3.0), Pose{});
    return map.state_at(end);
  };
  CostmapParams p;
  ASSERT_GT(p.blind_m, 0.25);
  EXPECT_EQ(seen_then_passed(p, 1.012 - 0.25), CellState::kOccupied);  // 0.25 m from the sensor: blind
  EXPECT_EQ(seen_then_passed(p, 1.012 - p.blind_m - 0.1), CellState::kFree);  // beyond the blind zone
  CostmapParams seeing = p;
  seeing.blind_m = 0.0;
  EXPECT_EQ(seen_then_passed(seeing, 1.012 - 0.25), CellState::kFree);
  // A few stray returns in the blind zone are not kept: they clear as before.
  RollingCostmap stray(p, chair_footprint());
  for (int i = 0; i < 3; ++i) stray.update(ray(0.2, end.y(), true, end.x()), Pose{});
  ASSERT_EQ(stray.state_at(end), CellState::kOccupied);
  for (int i = 0; i < 30; ++i) stray.update(ray(1.012 - 0.25, 0.013, false, 3.0), Pose{});
  EXPECT_EQ(stray.state_at(end), CellState::kFree);
}

TEST(Costmap, WhatTheChairDroveOntoIsForgottenWhatIsBesideItIsNot) {
  // Someone seen 0.62 m ahead (then in the near blind zone, so no ray clears them) and a wall
  // 0.1 m beside the chair's side. The chair moves 0.6 m forward: the cells it now stands on
  // are free; the wall beside it and its own blind zone ahead keep what was seen.
  CostmapParams p;
  RollingCostmap map(p, chair_footprint());
  ObstacleScan seen = fan(0.62, true, 0.05, 5);
  seen.rays.push_back({Eigen::Vector2d::Zero(), Eigen::Vector2d(0.3, 0.42), true});
  for (int i = 0; i < 2; ++i) map.update(seen, Pose{});
  ASSERT_EQ(map.state_at({0.62, 0.0}), CellState::kOccupied);
  ASSERT_EQ(map.state_at({0.3, 0.42}), CellState::kOccupied);
  const Pose ahead(0.6, 0.0, 0.0);
  map.update(ObstacleScan{}, ahead);  // nothing seen: only what the chair stands on changes
  EXPECT_EQ(map.state_at({0.62, 0.0}), CellState::kFree);
  EXPECT_FALSE(map.footprint_collides(ahead));
  EXPECT_EQ(map.state_at({0.3, 0.42}), CellState::kOccupied);  // 0.115 m outside the footprint's side
  // With the clearing off, the cell stays (and the chair would be stuck on it).
  p.clear_under_footprint = false;
  RollingCostmap keep(p, chair_footprint());
  for (int i = 0; i < 2; ++i) keep.update(seen, Pose{});
  keep.update(ObstacleScan{}, ahead);
  EXPECT_EQ(keep.state_at({0.62, 0.0}), CellState::kOccupied);
}

TEST(Costmap, FootprintIsLethalExactlyWhereThePolygonTouchesAnObstacle) {
  RollingCostmap map({}, chair_footprint());
  map.set_occupied({1.0, 0.0}, true);  // cell [1.00, 1.05) x [0, 0.05)
  map.refresh();
  // Facing it: the front edge at x + 0.495. Collides once within the margin (3 cm) of the cell.
  EXPECT_FALSE(map.footprint_collides(Pose(0.40, 0.0, 0.0)));
  EXPECT_TRUE(map.footprint_collides(Pose(0.49, 0.0, 0.0)));
  // Turned 90 deg the chair is narrow that way: its side is only 0.305 m from the axle.
  EXPECT_FALSE(map.footprint_collides(Pose(0.60, 0.0, std::numbers::pi / 2)));
  EXPECT_TRUE(map.footprint_collides(Pose(0.68, 0.0, std::numbers::pi / 2)));
  // A circle round the chair (radius 0.58) would collide at 0.6 m; the polygon does not.
  EXPECT_LT(map.distance_m({0.60, 0.0}), 0.58);
  // Costs: lethal at the obstacle, decaying with distance.
  EXPECT_DOUBLE_EQ(map.cost_at({1.0, 0.0}), 1.0);
  const double near = map.cost_at({1.0, 0.3}), farther = map.cost_at({1.0, 0.6});
  EXPECT_GT(near, farther);
  EXPECT_GT(farther, 0.0);
  EXPECT_LT(near, 1.0);
}

// The cells' clearance runs from cell centre to cell centre: sliding along beside a cell it does
// not change, while the distance to the surface seen in it does.
TEST(Costmap, WhereASurfaceWasSeenTheFootprintsDistanceToItIsExact) {
  RollingCostmap map({}, chair_footprint());
  const Eigen::Vector2d hit(1.004, 0.046);  // near a corner of cell [1.00, 1.05) x [0, 0.05)
  map.set_occupied(hit, true);
  map.set_occupied({2.5, 2.5}, true);       // far from the chair
  map.refresh();
  // The chair's front edge (x + 0.495) 6.4 cm before the point, then 3.4 cm.
  for (const double x : {0.445, 0.475}) {
    const Pose at(x, 0.0, 0.0);
    const auto near = map.surface_points_near(at, 0.1);
    ASSERT_EQ(near.size(), 1u) << x;  // the far one is left out
    EXPECT_NEAR(near[0].x(), hit.x(), 1e-6);
    EXPECT_NEAR(near[0].y(), hit.y(), 1e-6);
    EXPECT_NEAR(map.footprint_distance_m(at, near), hit.x() - (x + 0.495), 1e-6) << x;
  }
  // Sliding sideways past the point, 3.4 cm before it: the cells' clearance stays the same while
  // the exact distance grows once the corner has passed it.
  const Pose beside(0.475, 0.0, 0.0), corner(0.475, -0.25, 0.0), past(0.475, -0.30, 0.0);
  EXPECT_DOUBLE_EQ(map.footprint_clearance_m(beside), map.footprint_clearance_m(corner));
  EXPECT_DOUBLE_EQ(map.footprint_clearance_m(beside), map.footprint_clearance_m(past));
  EXPECT_NEAR(map.footprint_distance_m(corner, {hit}), 0.034, 1e-6);  // the left side at y = 0.055: the point still before the front edge
  EXPECT_NEAR(map.footprint_distance_m(past, {hit}), std::hypot(0.034, hit.y() - (-0.30 + 0.305)), 1e-6);
  // The same as a test against a distance, stopping at the first point nearer.
  EXPECT_TRUE(map.footprint_within_m(corner, {{2.5, 2.5}, hit}, 0.035));
  EXPECT_FALSE(map.footprint_within_m(corner, {{2.5, 2.5}, hit}, 0.033));
  EXPECT_TRUE(map.footprint_within_m(Pose(0.6, 0.0, 0.0), {hit}, 1e-3));  // inside
  EXPECT_FALSE(map.footprint_within_m(beside, {}, 1.0));
  // Inside the polygon: 0; no points: infinity; none within reach: an empty list.
  EXPECT_EQ(map.footprint_distance_m(Pose(0.6, 0.0, 0.0), {hit}), 0.0);
  EXPECT_TRUE(std::isinf(map.footprint_distance_m(beside, {})));
  EXPECT_TRUE(map.surface_points_near(Pose(-1.0, 0.0, 0.0), 0.1).empty());
}

TEST(Costmap, ThePolygonFitsAnEightyTwoCentimetreDoorACircleWouldNot) {
  RollingCostmap map({}, chair_footprint());
  // A wall along y at x = 1.5 with a 0.82 m opening centred on y = 0.
  for (double y = -3.0; y <= 3.0; y += 0.02) {
    if (std::abs(y) > 0.41) map.set_occupied({1.5, y}, true);
  }
  map.refresh();
  for (double x = 0.0; x <= 3.0; x += 0.05) {
    EXPECT_FALSE(map.footprint_collides(Pose(x, 0.0, 0.0))) << "x " << x;
  }
  EXPECT_TRUE(map.footprint_collides(Pose(1.5, 0.12, 0.0)));  // 12 cm off centre touches a jamb
  EXPECT_LT(map.distance_m({1.5, 0.0}), std::hypot(0.495, 0.305));  // the circumscribed circle does not fit
}

TEST(Costmap, RollingKeepsWhatWasSeen) {
  RollingCostmap map({}, chair_footprint());
  for (int i = 0; i < 2; ++i) map.update(fan(2.0, true, 0.3, 61), Pose{});
  const Eigen::Vector2d origin = map.origin_m();
  map.update(ObstacleScan{}, Pose(1.2, 0.0, 0.0));  // far enough from the centre to roll
  EXPECT_NE(map.origin_m().x(), origin.x());
  EXPECT_EQ(map.state_at({2.01, 0.0}), CellState::kOccupied);
  EXPECT_EQ(map.state_at({1.0, 0.0}), CellState::kFree);
  map.update(ObstacleScan{}, Pose(10.0, 0.0, 0.0));  // far away: all of it rolled out
  EXPECT_EQ(map.state_at({2.01, 0.0}), CellState::kUnknown);
}

TEST(Costmap, PresumedCellsAreObstaclesUntilReplacedAndNoRayClearsThem) {
  RollingCostmap map({}, chair_footprint());
  map.update(fan(3.0, true, 0.3, 61), Pose{});  // (1.5, 0) seen free
  ASSERT_EQ(map.state_at({1.5, 0.0}), CellState::kFree);
  ASSERT_EQ(map.state_at({1.5, 2.0}), CellState::kUnknown);
  map.set_presumed({{1.5, 0.0}, {1.5, 2.0}});
  EXPECT_EQ(map.state_at({1.5, 0.0}), CellState::kOccupied);  // seen free, or never seen: both presumed
  EXPECT_EQ(map.state_at({1.5, 2.0}), CellState::kOccupied);
  EXPECT_LT(map.distance_m({1.5, 0.3}), 0.35);
  for (int i = 0; i < 6; ++i) map.update(fan(3.0, true, 0.3, 61), Pose{});  // rays through it do not clear it
  EXPECT_EQ(map.state_at({1.5, 0.0}), CellState::kOccupied);
  // Rolled with the grid: still under the same odometry point.
  map.update(fan(3.0, true, 0.3, 61), Pose(1.0, 0.0, 0.0));
  EXPECT_EQ(map.state_at({1.5, 0.0}), CellState::kOccupied);
  EXPECT_EQ(map.state_at({1.55 + 0.05, 0.0}), CellState::kFree);
  // The next call replaces them: the cells are what the scans made them.
  map.set_presumed({{1.5, 2.0}});
  EXPECT_EQ(map.state_at({1.5, 0.0}), CellState::kFree);
  EXPECT_GT(map.distance_m({1.5, 0.3}), 1.0);
  map.set_presumed({});
  EXPECT_EQ(map.state_at({1.5, 2.0}), CellState::kUnknown);
}

// A presumed point is a surface where it lies, not where its cell was last hit (paper_00221 of
// seed 11: the escape check took a presumed jamb for the stale hit of a cell seen free, and the
// chair, stopped beside the jamb, backed off).
TEST(Costmap, APresumedPointsSurfaceIsThePointNotItsCellsLastHit) {
  RollingCostmap map({}, chair_footprint());
  const Eigen::Vector2d stale(1.004, 0.046), jamb(1.046, 0.004);  // one cell, [1.00, 1.05) x [0, 0.05)
  map.set_occupied(stale, false);  // seen free, its last hit at `stale`
  map.set_presumed({jamb});
  const Pose at(0.475, 0.0, 0.0);  // the front edge at x = 0.97
  auto near = map.surface_points_near(at, 0.1);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR((near[0] - jamb).norm(), 0.0, 1e-9);
  EXPECT_NEAR(map.footprint_distance_m(at, near), jamb.x() - 0.97, 1e-6);
  // Seen occupied and presumed: both surfaces.
  map.set_occupied(stale, true);
  map.refresh();
  near = map.surface_points_near(at, 0.1);
  ASSERT_EQ(near.size(), 2u);
  EXPECT_NEAR(map.footprint_distance_m(at, near), stale.x() - 0.97, 1e-6);
  // Out of reach: neither.
  EXPECT_TRUE(map.surface_points_near(Pose(-1.0, 0.0, 0.0), 0.1).empty());
}

TEST(Costmap, BadParametersAreNamed) {
  CostmapParams p;
  ParamReader r = ParamReader::from_string("resolution_m: 0\n", "costmap.yaml");
  try {
    load(r, p);
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("costmap.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("size_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace copilot
