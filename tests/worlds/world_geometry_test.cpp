#include "worlds/world_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace copilot::worlds {
namespace {

const Part& part(const WorldGeometry& g, const std::string& name) {
  for (const auto& p : g.parts) {
    if (p.name == name) return p;
  }
  ADD_FAILURE() << "no part " << name;
  return g.parts.front();
}

Scenario doorway(double width_m) {
  Scenario s;
  s.layout = Layout::kDoorway;
  s.doorway.width_m = width_m;
  s.beyond.type = Beyond::kOpen;
  return s;
}

TEST(WorldGeometry, FloorFirstAndTheStopsLeaveTheDoorwayWidth) {
  const WorldGeometry g = build_world(doorway(0.9));
  ASSERT_FALSE(g.parts.empty());
  EXPECT_TRUE(g.parts.front().is_floor);
  const AxisBox2 left = part(g, "stop_left").footprint().bounds();
  const AxisBox2 right = part(g, "stop_right").footprint().bounds();
  EXPECT_NEAR(left.min_m.y() - right.max_m.y(), 0.9, 1e-9);
  // Nothing but the floor and the header is inside the opening.
  for (const auto& p : g.parts) {
    if (p.is_floor || p.bottom_z_m() >= 2.0) continue;
    EXPECT_FALSE(p.footprint().intersects(Polygon2::rectangle({-0.5, -0.449}, {0.7, 0.449}))) << p.name;
  }
  EXPECT_NEAR(g.clear_opening.bounds().size_m().y(), 0.9, 1e-9);
  EXPECT_NEAR(part(g, "header").bottom_z_m(), 2.03, 1e-9);
}

TEST(WorldGeometry, HingedLeafOpenAt90StandsAlongTheDoorNormal) {
  Scenario s = doorway(0.9);
  s.door.type = DoorType::kHinged;
  s.door.hinge = HingeSide::kLeft;
  s.door.swing = Swing::kIn;
  s.door.open_angle_deg = 90.0;
  const WorldGeometry g = build_world(s);
  const AxisBox2 leaf = part(g, "door_leaf_0").footprint().bounds();
  EXPECT_GT(leaf.min_m.x(), s.wall.thickness_m * 0.5);  // swings in: beyond the stop, away from the chair
  EXPECT_NEAR(leaf.size_m().x(), 0.9, 1e-9);
  EXPECT_NEAR(leaf.max_m.y(), 0.45, 1e-9);              // against the left jamb ...
  EXPECT_NEAR(leaf.min_m.y(), 0.45 - 0.045, 1e-9);      // ... standing its thickness into the opening
  // The clear opening is what is left beside it.
  EXPECT_NEAR(g.clear_opening.bounds().max_m.y(), leaf.min_m.y(), 1e-9);
  EXPECT_NEAR(g.clear_opening.bounds().size_m().y(), s.clear_width_m(), 1e-9);

  s.door.swing = Swing::kOut;
  s.door.hinge = HingeSide::kRight;
  const AxisBox2 out = part(build_world(s), "door_leaf_0").footprint().bounds();
  EXPECT_LT(out.max_m.x(), s.wall.thickness_m * 0.5);  // towards the chair
  EXPECT_NEAR(out.min_m.y(), -0.45, 1e-9);
}

TEST(WorldGeometry, ClosedDoorFillsTheOpening) {
  Scenario s = doorway(0.9);
  s.door.type = DoorType::kHinged;
  s.door.open_angle_deg = 0.0;
  const AxisBox2 leaf = part(build_world(s), "door_leaf_0").footprint().bounds();
  EXPECT_NEAR(leaf.size_m().y(), 0.9, 1e-9);
  EXPECT_NEAR(leaf.size_m().x(), s.door.leaf_thickness_m, 1e-9);
}

TEST(WorldGeometry, PresetsAndLayouts) {
  Scenario s;
  s.layout = Layout::kCabinetGap;
  s.gap_m = 0.6;
  const WorldGeometry cab = build_world(s);
  const AxisBox2 l = part(cab, "cabinet_left").footprint().bounds();
  const AxisBox2 r = part(cab, "cabinet_right").footprint().bounds();
  EXPECT_NEAR(l.min_m.y() - r.max_m.y(), 0.6, 1e-9);

  s.layout = Layout::kTable;
  s.gap_m = 1.0;
  const WorldGeometry table = build_world(s);
  EXPECT_NEAR(part(table, "clutter_99_table_top").top_z_m(), 0.74, 1e-9);
  EXPECT_EQ(table.parts.size(), 1u + 5u);  // floor, top, four legs

  s.layout = Layout::kDoorway;
  s.doorway.width_m = 0.9;
  s.clutter = {Clutter{ClutterKind::kBin, {-1.0, 2.0, 0.0}, {0, 0, 0}, Material::kDark},
               Clutter{ClutterKind::kChair, {-1.0, -2.0, 90.0}, {0, 0, 0}, Material::kMatte}};
  const WorldGeometry g = build_world(s);
  const Part& bin = part(g, "clutter_0_bin");
  EXPECT_EQ(bin.shape, Part::Shape::kCylinder);
  EXPECT_NEAR(bin.top_z_m(), 0.45, 1e-9);
  EXPECT_EQ(bin.material, Material::kDark);
  EXPECT_NEAR(part(g, "clutter_1_chair_back").top_z_m(), 0.46 + 0.45, 1e-9);
}

TEST(WorldGeometry, SidelightIsGlassBesideTheOpening) {
  Scenario s = doorway(0.9);
  s.door.sidelight_width_m = 0.4;
  s.door.hinge = HingeSide::kRight;
  const WorldGeometry g = build_world(s);
  const Part& pane = part(g, "sidelight_pane");
  EXPECT_EQ(pane.material, Material::kGlass);
  EXPECT_LT(pane.footprint().bounds().max_m.y(), -0.45);
  EXPECT_NEAR(pane.footprint().bounds().size_m().y(), 0.4, 1e-9);
}

TEST(PedestrianPosition, WaitsWalksAndStops) {
  Pedestrian p;
  p.speed_mps = 1.0;
  p.start_time_s = 2.0;
  p.path_m = {{0, 0}, {3, 0}, {3, 4}};
  EXPECT_TRUE(pedestrian_position(p, 0.0).isApprox(Eigen::Vector2d(0, 0)));
  EXPECT_TRUE(pedestrian_position(p, 3.5).isApprox(Eigen::Vector2d(1.5, 0)));
  EXPECT_TRUE(pedestrian_position(p, 7.0).isApprox(Eigen::Vector2d(3, 2)));
  EXPECT_TRUE(pedestrian_position(p, 100.0).isApprox(Eigen::Vector2d(3, 4)));
}

}  // namespace
}  // namespace copilot::worlds
