#include "stack/core/chair_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <numbers>
#include <sstream>

#include "stack/core/yaml_params.h"

namespace copilot {
namespace {

const std::string kUrdf = COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf";
const std::string kYaml = COPILOT_SOURCE_DIR "/urdf/copilot_chair.yaml";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the first occurrence of `from` (which must exist) in `text`.
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the file";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string model_error(const std::string& urdf, const std::string& yaml) {
  try {
    parse_chair_model(urdf, "chair.urdf", yaml, "chair.yaml");
  } catch (const ChairModelError& e) {
    return e.what();
  } catch (const ParamError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the model loaded";
  return "";
}

class ChairModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new ChairModel(load_chair_model(kUrdf)); }
  static void TearDownTestSuite() { delete model_; }
  static const ChairModel& m() { return *model_; }
  static ChairModel* model_;
};
ChairModel* ChairModelTest::model_ = nullptr;

TEST_F(ChairModelTest, FootprintIsTheQ6EdgeEnvelope) {
  const AxisBox2 b = m().footprint.bounds();
  EXPECT_NEAR(b.size_m().x(), 0.99, 1e-3);
  EXPECT_NEAR(b.size_m().y(), 0.61, 1e-3);
  EXPECT_NEAR(b.min_m.x(), -0.495, 1e-3);  // mid-wheel drive: origin at mid-length
  EXPECT_TRUE(m().footprint.is_convex());
  EXPECT_TRUE(m().footprint.contains({0.0, 0.0}));
  // A polygon, not a box: the corners are cut, so it is smaller than its bounds.
  EXPECT_LT(m().footprint.area_m2(), 0.99 * 0.61 - 0.01);
  EXPECT_GT(m().footprint.area_m2(), 0.5);
  // Every caster and drive wheel contact lies inside it.
  for (const auto& c : m().casters) EXPECT_TRUE(m().footprint.contains(c.wheel_center_m.head<2>()));
}

TEST_F(ChairModelTest, DriveGeometry) {
  EXPECT_NEAR(m().wheel_radius_m, 0.165, 1e-9);
  EXPECT_NEAR(m().left_wheel.center_m.y(), 0.27, 1e-9);
  EXPECT_NEAR(m().right_wheel.center_m.y(), -0.27, 1e-9);
  EXPECT_NEAR(m().wheel_separation_m, 0.54, 1e-9);
  // 0.61 m wide at the drive wheels: separation plus one tyre width.
  EXPECT_NEAR(m().wheel_separation_m + m().left_wheel.width_m, 0.61, 1e-9);
  EXPECT_EQ(m().encoder_ticks_per_rev, 4096);
  EXPECT_NEAR(m().metres_per_tick(), 2 * std::numbers::pi * 0.165 / 4096, 1e-12);
}

TEST_F(ChairModelTest, FourSwivelCastersTwoFrontTwoRear) {
  ASSERT_EQ(m().casters.size(), 4u);
  int front = 0;
  for (const auto& c : m().casters) {
    front += c.swivel_m.x() > 0.0 ? 1 : 0;
    EXPECT_NEAR(c.wheel_center_m.z(), c.wheel_radius_m, 1e-6) << c.wheel_link << " must touch the ground";
    EXPECT_GT(c.trail_m, 0.0);
  }
  EXPECT_EQ(front, 2);
}

TEST_F(ChairModelTest, RealisticMasses) {
  EXPECT_NEAR(m().occupant_mass_kg, 80.0, 1e-9);
  EXPECT_GT(m().chair_mass_kg, 110.0);  // Q6 Edge class with batteries: ~120-160 kg
  EXPECT_LT(m().chair_mass_kg, 170.0);
}

TEST_F(ChairModelTest, TwoPortraitSensorsOnTheArmrestsLookingAhead) {
  ASSERT_EQ(m().sensors.size(), 2u);
  const SensorMount& left = m().sensor("left_depth_optical");
  const SensorMount& right = m().sensor("right_depth_optical");
  EXPECT_GT(left.T_vehicle_sensor.translation().y(), 0.2);
  EXPECT_LT(right.T_vehicle_sensor.translation().y(), -0.2);
  for (const SensorMount* s : {&left, &right}) {
    const Eigen::Vector3d axis = s->T_vehicle_sensor.rotate(Eigen::Vector3d::UnitZ());
    EXPECT_GT(axis.x(), 0.9) << s->link << " optical axis must face forward";
    EXPECT_LT(axis.z(), 0.0) << s->link << " must be pitched down";
    // Rolled 90 degrees: the image u axis is vertical, v horizontal.
    EXPECT_GT(std::abs(s->T_vehicle_sensor.rotate(Eigen::Vector3d::UnitX()).z()), 0.95) << s->link;
    EXPECT_LT(std::abs(s->T_vehicle_sensor.rotate(Eigen::Vector3d::UnitY()).z()), 0.05) << s->link;
    EXPECT_EQ(s->intrinsics.width_px, 640);
    EXPECT_EQ(s->intrinsics.height_px, 480);
    EXPECT_NEAR(s->intrinsics.fx_px, 320.0 / std::tan(57.5 / 2 * std::numbers::pi / 180), 1e-9);
    EXPECT_NEAR(s->intrinsics.fy_px, 240.0 / std::tan(45.0 / 2 * std::numbers::pi / 180), 1e-9);
  }
  EXPECT_NE(left.intrinsics.serial, right.intrinsics.serial);
  EXPECT_THROW(m().sensor("rear_depth_optical"), ChairModelError);
}

// Together the two sensors see both jambs of an 82 cm door from 1 to 3 m: on
// each jamb (a vertical edge at y = +-0.41 m) at least 0.4 m of height projects
// into some sensor's image, beyond its minimum range.
TEST_F(ChairModelTest, SensorsSeeBothJambsOfAnAdaDoorFrom1To3m) {
  for (double distance_m = 1.0; distance_m <= 3.0 + 1e-9; distance_m += 0.25) {
    for (double jamb_y : {0.41, -0.41}) {
      int visible = 0;
      for (double z = 0.0; z <= 2.0; z += 0.05) {
        const Eigen::Vector3d p_vehicle(distance_m, jamb_y, z);
        bool seen = false;
        for (const auto& s : m().sensors) {
          const Eigen::Vector3d p_sensor = s.T_vehicle_sensor.inverse() * p_vehicle;
          seen = seen || (p_sensor.norm() > s.intrinsics.min_range_m && s.intrinsics.project(p_sensor).has_value());
        }
        visible += seen ? 1 : 0;
      }
      EXPECT_GE(visible * 0.05, 0.4) << "jamb at y=" << jamb_y << ", " << distance_m << " m ahead";
    }
  }
}

TEST_F(ChairModelTest, LinksGroupIntoElevenRigidBodiesJoinedByTenJoints) {
  std::set<std::string> bodies;
  double mass = 0.0;
  for (const auto& l : m().links) {
    bodies.insert(l.body);
    mass += l.mass_kg;
    if (l.name == "seated_user" || l.name == "left_depth_optical" || l.name == "footrest") {
      EXPECT_EQ(l.body, kChassisBody) << l.name;
    }
  }
  EXPECT_EQ(bodies.size(), 11u);  // chassis, 2 drive wheels, 4 caster forks, 4 caster wheels
  EXPECT_NEAR(mass, m().total_mass_kg(), 1e-9);
  ASSERT_EQ(m().joints.size(), 10u);
  for (const auto& j : m().joints) {
    EXPECT_TRUE(bodies.count(j.name)) << j.name << " must move a body";
    EXPECT_TRUE(bodies.count(j.parent_body)) << j.name;
    EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12);
    if (j.name.find("swivel") != std::string::npos) {
      EXPECT_EQ(j.parent_body, kChassisBody);
      EXPECT_NEAR(std::abs(j.axis.z()), 1.0, 1e-9) << j.name;
    } else {
      EXPECT_NEAR(std::abs(j.axis.y()), 1.0, 1e-9) << j.name;
    }
    if (j.name == "left_drive_wheel_joint") {
      EXPECT_TRUE(j.pivot_m.isApprox(m().left_wheel.center_m));
    }
  }
  // The drive wheel's inertia is that of a 4 kg, 0.165 m disc about its axle (vehicle y).
  for (const auto& l : m().links) {
    if (l.name != "left_drive_wheel") continue;
    EXPECT_NEAR(l.inertia_link_kgm2(1, 1), 0.5 * 4.0 * 0.165 * 0.165, 1e-4);
    ASSERT_EQ(l.shapes.size(), 1u);
    EXPECT_EQ(l.shapes[0].kind, CollisionShape::Kind::kCylinder);
  }
}

TEST(ChairModel, YamlNextToUrdfIsFoundAndEqualsExplicitPath) {
  const ChairModel a = load_chair_model(kUrdf);
  const ChairModel b = load_chair_model(kUrdf, kYaml);
  EXPECT_EQ(a.sensors.size(), b.sensors.size());
  EXPECT_TRUE(a.sensors[0].T_vehicle_sensor.iso.isApprox(b.sensors[0].T_vehicle_sensor.iso));
}

TEST(ChairModel, DescribeMentionsTheNumbers) {
  const std::string d = describe(load_chair_model(kUrdf));
  EXPECT_NE(d.find("0.990 m long x 0.610 m wide"), std::string::npos) << d;
  EXPECT_NE(d.find("separation 0.540 m"), std::string::npos) << d;
  EXPECT_NE(d.find("left_depth_optical"), std::string::npos) << d;
  EXPECT_NE(d.find("portrait"), std::string::npos) << d;
}

class ChairModelErrors : public ::testing::Test {
 protected:
  std::string urdf = slurp(kUrdf);
  std::string yaml = slurp(kYaml);
};

TEST_F(ChairModelErrors, MalformedXml) {
  const std::string e = model_error(edit(urdf, "</robot>", ""), yaml);
  EXPECT_NE(e.find("chair.urdf: not a valid URDF"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, UrdfdomReasonIsIncluded) {
  // A joint whose child link does not exist: urdfdom rejects it and says why.
  const std::string e = model_error(edit(urdf, "<child link=\"left_armrest\"/>", "<child link=\"no_such_link\"/>"), yaml);
  EXPECT_NE(e.find("not a valid URDF: "), std::string::npos) << e;
  EXPECT_NE(e.find("no_such_link"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, MissingDriveWheelJoint) {
  const std::string e = model_error(edit(urdf, "name=\"left_drive_wheel_joint\"", "name=\"left_wheel_hinge\""), yaml);
  EXPECT_NE(e.find("missing joint 'left_drive_wheel_joint'"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, MissingCaster) {
  const std::string e =
      model_error(edit(urdf, "name=\"rear_right_caster_swivel_joint\"", "name=\"rr_swivel\""), yaml);
  EXPECT_NE(e.find("missing joint 'rear_right_caster_swivel_joint'"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, MissingOccupant) {
  std::string u = edit(urdf, "<child link=\"seated_user\"/>", "<child link=\"passenger\"/>");
  u = edit(u, "<link name=\"seated_user\">", "<link name=\"passenger\">");
  const std::string e = model_error(u, yaml);
  EXPECT_NE(e.find("missing link 'seated_user'"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, WheelWithoutCylinder) {
  const std::string e = model_error(
      edit(urdf, "<geometry><cylinder radius=\"0.165\" length=\"0.07\"/></geometry>\n    </collision>",
           "<geometry><box size=\"0.3 0.07 0.3\"/></geometry>\n    </collision>"),
      yaml);
  EXPECT_NE(e.find("link 'left_drive_wheel' needs a cylinder collision shape"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, WheelTurningAboutTheWrongAxis) {
  const std::string joint = "<joint name=\"left_drive_wheel_joint\" type=\"continuous\">";
  std::string u = urdf;
  const auto at = u.find(joint);
  ASSERT_NE(at, std::string::npos);
  const auto axis = u.find("<axis xyz=\"0 1 0\"/>", at);
  u.replace(axis, std::string("<axis xyz=\"0 1 0\"/>").size(), "<axis xyz=\"1 0 0\"/>");
  const std::string e = model_error(u, yaml);
  EXPECT_NE(e.find("joint 'left_drive_wheel_joint' must turn about the vehicle's y"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, VehicleOriginNotBetweenTheWheels) {
  const std::string e = model_error(edit(urdf, "<origin xyz=\"0 0 0.165\" rpy=\"0 0 0\"/>",
                                         "<origin xyz=\"0.2 0 0.165\" rpy=\"0 0 0\"/>"),
                                    yaml);
  EXPECT_NE(e.find("midway between the drive wheels"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, MeshCollisionIsRejectedWithTheLink) {
  const std::string e = model_error(
      edit(urdf, "<geometry><box size=\"0.115 0.400 0.050\"/></geometry>\n    </collision>",
           "<geometry><mesh filename=\"footrest.stl\"/></geometry>\n    </collision>"),
      yaml);
  EXPECT_NE(e.find("link 'footrest': only box, cylinder and sphere"), std::string::npos) << e;
}

TEST_F(ChairModelErrors, SensorLinkMissingFromUrdf) {
  const std::string e = model_error(urdf, edit(yaml, "right_depth_optical:", "rear_depth_optical:"));
  EXPECT_NE(e.find("chair.yaml: sensor 'rear_depth_optical' names a link that chair.urdf does not have"),
            std::string::npos)
      << e;
}

TEST_F(ChairModelErrors, YamlUnknownAndMissingKeys) {
  const std::string unknown = model_error(urdf, edit(yaml, "    baseline_m: 0.075", "    baseline_mm: 75"));
  EXPECT_NE(unknown.find("chair.yaml:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("sensors.left_depth_optical.baseline_mm: unknown key"), std::string::npos) << unknown;
  const std::string missing = model_error(urdf, edit(yaml, "  encoder_ticks_per_rev: 4096", "  ticks: 4096"));
  EXPECT_NE(missing.find("drive.encoder_ticks_per_rev: missing required key"), std::string::npos) << missing;
  const std::string range = model_error(urdf, edit(yaml, "    width_px: 640", "    width_px: -640"));
  EXPECT_NE(range.find("sensors.left_depth_optical.width_px: must be in 1..4096"), std::string::npos) << range;
  const std::string border = model_error(urdf, edit(yaml, "    border_px: 12 ", "    border_px: 130 "));
  EXPECT_NE(border.find("sensors.left_depth_optical.border_px: must be in 0 .. a quarter of the image's smaller side"),
            std::string::npos)
      << border;
}

TEST(ChairModel, MissingFilesAreNamed) {
  EXPECT_THROW(
      {
        try {
          load_chair_model("/nonexistent/chair.urdf");
        } catch (const ChairModelError& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/chair.urdf: cannot open"), std::string::npos);
          throw;
        }
      },
      ChairModelError);
  EXPECT_THROW(
      {
        try {
          load_chair_model(kUrdf, "/nonexistent/chair.yaml");
        } catch (const ChairModelError& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/chair.yaml: cannot open"), std::string::npos);
          throw;
        }
      },
      ChairModelError);
}

}  // namespace
}  // namespace copilot
