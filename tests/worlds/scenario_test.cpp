#include "worlds/scenario.h"

#include <gtest/gtest.h>

#include "stack/core/yaml_params.h"

namespace copilot::worlds {
namespace {

const char* kFull = R"(name: test
seed: 42
layout: doorway
time_limit_s: 45
wall: {thickness_m: 0.2, length_m: 6, height_m: 2.5, material: dark}
doorway: {width_m: 0.95, header_height_m: 2.1}
door:
  type: hinged
  hinge: right
  swing: out
  open_angle_deg: 90
  leaf_thickness_m: 0.04
  glass_leaf: true
beyond: {type: obstruction, obstruction_xy_m: [0.8, 0.1], obstruction_size_m: [0.5, 0.5, 1]}
clutter:
  - {type: file_cabinet, pose: [-1, 1.5, 30]}
  - {type: box, pose: [-1, -1.5, 0], size_m: [0.4, 0.4, 0.6], material: specular}
pedestrians:
  - {speed_mps: 1.1, start_time_s: 3, path_m: [[1, -3], [1, 3]]}
chair: {x_m: -2.5, y_m: 0.3, yaw_deg: -20}
user: {profile: head_array, reaction_time_s: 1.0}
faults: {depth_drop_probability: 0.1, can: {drop_probability: 0.05, latency_s: 0.05}}
)";

ParamError error_of(const std::string& text) {
  try {
    parse_scenario(text, "bad.yaml");
  } catch (const ParamError& e) {
    return e;
  }
  ADD_FAILURE() << "parsed:\n" << text;
  return ParamError("", 0, "", "");
}

TEST(Scenario, ParsesEverySection) {
  const Scenario s = parse_scenario(kFull, "full.yaml");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.wall.material, Material::kDark);
  EXPECT_DOUBLE_EQ(s.doorway.width_m, 0.95);
  EXPECT_EQ(s.door.type, DoorType::kHinged);
  EXPECT_EQ(s.door.hinge, HingeSide::kRight);
  EXPECT_EQ(s.door.swing, Swing::kOut);
  EXPECT_TRUE(s.door.glass_leaf);
  EXPECT_EQ(s.beyond.type, Beyond::kObstruction);
  ASSERT_EQ(s.clutter.size(), 2u);
  EXPECT_EQ(s.clutter[0].kind, ClutterKind::kFileCabinet);
  EXPECT_DOUBLE_EQ(s.clutter[0].pose.z(), 30.0);
  EXPECT_EQ(s.clutter[1].material, Material::kSpecular);
  ASSERT_EQ(s.pedestrians.size(), 1u);
  EXPECT_EQ(s.pedestrians[0].path_m.size(), 2u);
  EXPECT_DOUBLE_EQ(s.chair.yaw_deg, -20.0);
  EXPECT_EQ(s.user.profile, UserProfile::kHeadArray);
  EXPECT_DOUBLE_EQ(s.faults.can.drop_probability, 0.05);
  EXPECT_DOUBLE_EQ(s.faults.depth_drop_probability, 0.1);
  EXPECT_DOUBLE_EQ(s.time_limit_s, 45.0);
}

TEST(Scenario, YamlRoundTripIsExact) {
  const Scenario a = parse_scenario(kFull, "full.yaml");
  const std::string text = to_yaml(a);
  const Scenario b = parse_scenario(text, "round.yaml");
  EXPECT_EQ(to_yaml(b), text);
  EXPECT_EQ(b.clutter.size(), a.clutter.size());
  EXPECT_EQ(b.pedestrians[0].path_m[1], a.pedestrians[0].path_m[1]);
  EXPECT_EQ(b.faults.can.latency_s, a.faults.can.latency_s);
}

TEST(Scenario, ClearWidthAccountsForTheLeaf) {
  Scenario s = parse_scenario(kFull, "full.yaml");
  s.door.type = DoorType::kNone;
  EXPECT_DOUBLE_EQ(s.clear_width_m(), 0.95);
  s.door.type = DoorType::kHinged;
  s.door.open_angle_deg = 90.0;
  EXPECT_NEAR(s.clear_width_m(), 0.95 - 0.04, 1e-12);  // ADA: to the face of the open leaf
  s.door.open_angle_deg = 180.0;
  EXPECT_NEAR(s.clear_width_m(), 0.95, 1e-12);
  s.door.open_angle_deg = 60.0;
  EXPECT_NEAR(s.clear_width_m(), 0.95 * (1 - 0.5) - 0.04 * std::sin(M_PI / 3), 1e-12);
  s.door.open_angle_deg = 0.0;
  EXPECT_DOUBLE_EQ(s.clear_width_m(), 0.0);  // closed
  s.door.type = DoorType::kDouble;
  s.door.open_angle_deg = 90.0;
  EXPECT_NEAR(s.clear_width_m(), 0.95 - 0.08, 1e-12);
  s.door.type = DoorType::kSliding;
  s.door.open_fraction = 0.5;
  EXPECT_NEAR(s.clear_width_m(), 0.475, 1e-12);
  s.layout = Layout::kCabinetGap;
  s.door.type = DoorType::kNone;
  s.gap_m = 0.7;
  EXPECT_DOUBLE_EQ(s.clear_width_m(), 0.7);
  s.layout = Layout::kTable;
  EXPECT_DOUBLE_EQ(s.clear_width_m(), 0.0);
}

TEST(Scenario, MalformedFilesNameFileLineAndKey) {
  struct Case {
    std::string text;
    const char* key;
    const char* what;
  };
  const std::string base = "seed: 1\nchair: {x_m: -2, y_m: 0, yaw_deg: 0}\ndoorway: {width_m: 0.9}\n";
  const Case cases[] = {
      {base + "colour: red\n", "colour", "unknown key"},
      {"seed: 1\ndoorway: {width_m: 0.9}\n", "chair", "missing required key"},
      {"seed: 1\nchair: {x_m: -2, y_m: 0, yaw_deg: 0}\n", "doorway", "missing required key"},
      {base + "door: {type: revolving}\n", "door.type", "one of none, hinged, double, sliding"},
      {base + "door: {type: hinged, open_angle_deg: 200}\n", "door.open_angle_deg", "must be in [0, 180]"},
      {base + "wall: {thickness_m: -0.1}\n", "wall.thickness_m", "must be positive"},
      {base + "clutter:\n  - {type: box, pose: [0, 0, 0]}\n", "clutter[0].size_m", "a box needs a positive size"},
      {base + "clutter:\n  - {type: sofa, pose: [0, 0, 0]}\n", "clutter[0].type", "one of box"},
      {base + "pedestrians:\n  - {path_m: [[0, 0]]}\n", "pedestrians[0].path_m", "at least two waypoints"},
      {base + "pedestrians:\n  - {path_m: [[0, 0], [1]]}\n", "pedestrians[0].path_m", "a list of 2 numbers"},
      {base + "faults: {can: {drop_probability: 1.5}}\n", "faults.can.drop_probability", "must be in [0, 1]"},
      {base + "user: {profile: telepathy}\n", "user.profile", "one of joystick, head_array, override"},
      {"seed: 1\nlayout: table\nchair: {x_m: -2, y_m: 0, yaw_deg: 0}\ndoor: {type: hinged}\n", "door",
       "a door needs layout: doorway"},
      {base + "chair: {x_m: -2, y_m: 0, yaw_deg: 0}\n", "chair", "duplicate key"},
  };
  for (const auto& c : cases) {
    const ParamError e = error_of(c.text);
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.key(), c.key) << c.text << " -> " << e.what();
    EXPECT_GT(e.line(), 0) << c.text;
    EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << c.text << " -> " << e.what();
  }
}

TEST(Scenario, LineNumberPointsAtTheOffendingKey) {
  const ParamError e = error_of("seed: 1\nchair: {x_m: -2, y_m: 0, yaw_deg: 0}\ndoorway:\n  width_m: 0.9\n  widht: 1\n");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "doorway.widht");
}

}  // namespace
}  // namespace copilot::worlds
