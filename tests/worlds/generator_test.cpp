#include "worlds/generator.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "worlds/world_geometry.h"

namespace copilot::worlds {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Generator, SameArgumentsSameBytesAndIndexIndependentOfCount) {
  const std::string a = ::testing::TempDir() + "/gen_a";
  const std::string b = ::testing::TempDir() + "/gen_b";
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
  const auto pa = write_scenarios(Profile::kHard, 20, 7, a);
  const auto pb = write_scenarios(Profile::kHard, 5, 7, b);
  ASSERT_EQ(pa.size(), 20u);
  for (std::size_t i = 0; i < pb.size(); ++i) EXPECT_EQ(slurp(pa[i]), slurp(pb[i])) << i;
  EXPECT_NE(to_yaml(generate_scenario(Profile::kHard, 7, 0)), to_yaml(generate_scenario(Profile::kHard, 8, 0)));
  EXPECT_NE(slurp(pa[0]), slurp(pa[1]));
}

TEST(Generator, EveryScenarioReadsBackToTheSameValues) {
  for (const Profile p : {Profile::kPaper, Profile::kHard, Profile::kNegatives}) {
    for (int i = 0; i < 50; ++i) {
      const Scenario s = generate_scenario(p, 11, i);
      const std::string text = to_yaml(s);
      const Scenario back = parse_scenario(text, s.name);
      EXPECT_EQ(to_yaml(back), text) << s.name;
      EXPECT_DOUBLE_EQ(back.clear_width_m(), s.clear_width_m()) << s.name;
    }
  }
}

TEST(Generator, PaperDoorsAreAdaWidthsMostlyNarrowWithTheStartsOfFig9) {
  const int n = 1000;
  int narrow = 0;
  for (int i = 0; i < n; ++i) {
    const Scenario s = generate_scenario(Profile::kPaper, 3, i);
    ASSERT_EQ(s.layout, Layout::kDoorway);
    const double w = s.clear_width_m();
    EXPECT_GE(w, kAdaMinWidth_m) << s.name;
    EXPECT_LE(w, kAdaMaxWidth_m + 1e-3) << s.name;
    narrow += w < 1.0 ? 1 : 0;
    EXPECT_GE(-s.chair.x_m, 1.5) << s.name;
    EXPECT_LE(-s.chair.x_m, 3.5) << s.name;
    EXPECT_LE(std::abs(s.chair.y_m), 1.0) << s.name;
    EXPECT_LE(std::abs(s.chair.yaw_deg), 45.0) << s.name;
    EXPECT_TRUE(s.pedestrians.empty());
    EXPECT_EQ(s.user.profile, UserProfile::kJoystick);
  }
  // Most in the lower range: the paper's Fig. 9.
  EXPECT_GT(narrow, n / 2);
  EXPECT_LT(narrow, n * 9 / 10);
}

// The frame is rounded to the millimetre after its width is solved for the clear width drawn:
// paper_00241 of seed 61 drew 0.8200 m and came out 0.02 mm under the ADA minimum.
TEST(Generator, APaperDoorDrawnAtTheAdaMinimumIsNotRoundedUnderIt) {
  const Scenario s = generate_scenario(Profile::kPaper, 61, 241);
  EXPECT_GE(s.clear_width_m(), kAdaMinWidth_m);
  EXPECT_LT(s.clear_width_m(), kAdaMinWidth_m + 2e-3);  // the door drawn, not another
}

TEST(Generator, NegativesAreNeverPassableDoors) {
  int kinds[4] = {0, 0, 0, 0};
  for (int i = 0; i < 400; ++i) {
    const Scenario s = generate_scenario(Profile::kNegatives, 5, i);
    ++kinds[static_cast<int>(s.layout)];
    if (s.layout == Layout::kCorridor) {
      EXPECT_EQ(s.door.type, DoorType::kNone);  // an open corridor: nothing to offer
    } else {
      EXPECT_LT(s.clear_width_m(), kAdaMinWidth_m) << s.name;  // impassable gaps
    }
    if (s.layout == Layout::kDoorway) {
      EXPECT_GE(s.clear_width_m(), 0.55 - 0.05) << s.name;
    }
  }
  for (int k : kinds) EXPECT_GT(k, 40);  // every kind of negative appears
}

TEST(Generator, HardHasItsHazardsAndStaysPassable) {
  int glass = 0, pedestrians = 0, near_clutter = 0, thick = 0, awkward = 0, dark = 0, head_array = 0, overriders = 0;
  int door_kinds[4] = {0, 0, 0, 0};
  for (int i = 0; i < 300; ++i) {
    const Scenario s = generate_scenario(Profile::kHard, 9, i);
    EXPECT_GE(s.clear_width_m(), kAdaMinWidth_m) << s.name;
    ++door_kinds[static_cast<int>(s.door.type)];
    glass += (s.door.glass_leaf && s.door.type != DoorType::kNone) || s.door.sidelight_width_m > 0 ? 1 : 0;
    pedestrians += s.pedestrians.empty() ? 0 : 1;
    thick += s.wall.thickness_m > 0.3 ? 1 : 0;
    const bool leaf = s.door.type == DoorType::kHinged || s.door.type == DoorType::kDouble;
    awkward += leaf && std::abs(s.door.open_angle_deg - 90.0) > 10.0 ? 1 : 0;
    dark += s.wall.material == Material::kDark ? 1 : 0;
    head_array += s.user.profile == UserProfile::kHeadArray ? 1 : 0;
    overriders += s.user.profile == UserProfile::kOverride ? 1 : 0;
    for (const auto& c : s.clutter) {
      near_clutter += std::hypot(c.pose.x(), c.pose.y()) < 2.0 ? 1 : 0;
    }
  }
  for (int k : door_kinds) EXPECT_GT(k, 20);
  EXPECT_GT(glass, 30);
  EXPECT_GT(pedestrians, 100);
  EXPECT_GT(near_clutter, 150);
  EXPECT_GT(thick, 50);
  EXPECT_GT(awkward, 30);
  EXPECT_GT(dark, 50);
  EXPECT_GT(head_array, 20);
  EXPECT_GT(overriders, 5);
}

TEST(Generator, NothingStartsInsideTheChair) {
  for (const Profile p : {Profile::kPaper, Profile::kHard, Profile::kNegatives}) {
    for (int i = 0; i < 200; ++i) {
      const Scenario s = generate_scenario(p, 13, i);
      const WorldGeometry g = build_world(s);
      const double yaw = s.chair.yaw_deg * std::numbers::pi / 180.0;
      // The chair's 0.99 x 0.61 m outline at its start, grown by 5 cm.
      const Polygon2 chair = Polygon2::rectangle({-0.55, -0.36}, {0.55, 0.36})
                                 .transformed(Transform2<frame::World, frame::Vehicle>(s.chair.x_m, s.chair.y_m, yaw));
      for (const auto& part : g.parts) {
        if (part.is_floor) continue;
        EXPECT_FALSE(part.footprint().intersects(chair)) << s.name << ": " << part.name;
      }
      for (const auto& ped : s.pedestrians) {
        EXPECT_GT((ped.path_m.front() - Eigen::Vector2d(s.chair.x_m, s.chair.y_m)).norm(), 0.8) << s.name;
      }
    }
  }
}

TEST(Generator, ProfileNames) {
  EXPECT_EQ(profile_from_name("paper"), Profile::kPaper);
  EXPECT_EQ(profile_from_name("negatives"), Profile::kNegatives);
  EXPECT_FALSE(profile_from_name("easy").has_value());
  EXPECT_STREQ(name(Profile::kHard), "hard");
}

}  // namespace
}  // namespace copilot::worlds
