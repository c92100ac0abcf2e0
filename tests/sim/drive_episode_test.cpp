#include "sim/drive_episode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "stack/io/chair_protocol.h"
#include "sim/physics_world.h"
#include "worlds/scenario.h"
#include "worlds/world_geometry.h"
#include "tests/support/sim_fixtures.h"

namespace copilot::sim {
namespace {

const ChairModel& chair() { return copilot::testing::test_chair(); }

// An empty world (an open corridor far to the sides) with the chair at the origin facing +x.
worlds::Scenario open_floor() {
  worlds::Scenario s;
  s.layout = worlds::Layout::kCorridor;
  s.gap_m = 12.0;
  s.chair = {0.0, 0.0, 0.0};
  return s;
}

// A doorway of the given clear width 3 m ahead, the chair centred laterally at y_m.
worlds::Scenario doorway(double width_m, double y_m) {
  worlds::Scenario s;
  s.layout = worlds::Layout::kDoorway;
  s.doorway.width_m = width_m;
  s.beyond.type = worlds::Beyond::kOpen;
  s.chair = {-3.0, y_m, 0.0};
  return s;
}

DriveOptions options(double duration_s, std::ostream* bus_log = nullptr) {
  DriveOptions o;
  o.duration_s = duration_s;
  o.bus_log = bus_log;
  return o;
}

DemandScript constant(double left, double right, double seconds) {
  DemandScript s;
  s.rows = {{0.0, left, right, true}, {seconds, 0.0, 0.0, true}};
  return s;
}

// Differential-drive odometry from the scripted stack's ENCODERS readings.
Eigen::Vector3d odometry(const std::vector<TrajectorySample>& tr) {
  const double m_per_tick = chair().metres_per_tick();
  const double b = chair().wheel_separation_m;
  Eigen::Vector3d pose(tr.front().x_m, tr.front().y_m, tr.front().yaw_rad);
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const double dl = bus::tick_delta(tr[i - 1].left_ticks, tr[i].left_ticks) * m_per_tick;
    const double dr = bus::tick_delta(tr[i - 1].right_ticks, tr[i].right_ticks) * m_per_tick;
    const double ds = 0.5 * (dl + dr);
    const double dth = (dr - dl) / b;
    pose.x() += ds * std::cos(pose.z() + 0.5 * dth);
    pose.y() += ds * std::sin(pose.z() + 0.5 * dth);
    pose.z() += dth;
  }
  return pose;
}

TEST(DriveEpisode, FullDemandReachesARealisticTopSpeed) {
  const DriveResult r = run_drive(open_floor(), chair(), constant(1.0, 1.0, 4.0), options(4.0));
  double top = 0.0;
  double t_half = -1.0;
  for (const auto& s : r.trajectory) {
    top = std::max(top, s.speed_mps);
    if (t_half < 0.0 && s.speed_mps > 1.0) t_half = s.t_s;
  }
  std::printf("top speed %.3f m/s, 0 -> 1 m/s in %.2f s\n", top, t_half);
  EXPECT_GT(top, 1.5);
  EXPECT_LT(top, 2.5);
  EXPECT_GT(t_half, 0.3);  // not a rocket: a loaded EPW takes about a second
  EXPECT_LT(t_half, 2.0);
  EXPECT_TRUE(r.contacts.empty()) << r.contacts.front().chair_body << " touched " << r.contacts.front().other;
}

TEST(DriveEpisode, EqualDemandsDriveStraight) {
  const DriveResult r = run_drive(open_floor(), chair(), constant(0.3, 0.3, 20.0), options(20.0));
  const TrajectorySample* at5 = nullptr;
  for (const auto& s : r.trajectory) {
    if (!at5 && std::hypot(s.x_m, s.y_m) >= 5.0) at5 = &s;
  }
  ASSERT_NE(at5, nullptr) << "did not cover 5 m";
  std::printf("after 5 m at t=%.2f s: y %.4f m, heading %.4f deg\n", at5->t_s, at5->y_m, at5->yaw_rad * 180 / std::numbers::pi);
  EXPECT_LT(std::abs(at5->yaw_rad) * 180.0 / std::numbers::pi, 1.0);
  EXPECT_LT(std::abs(at5->y_m), 0.05);
}

TEST(DriveEpisode, OppositeDemandsTurnInPlaceAboutTheWheelMidpoint) {
  const DriveResult r = run_drive(open_floor(), chair(), constant(-0.3, 0.3, 6.0), options(6.0));
  double max_offset = 0.0;
  double turned = 0.0;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    max_offset = std::max(max_offset, std::hypot(r.trajectory[i].x_m, r.trajectory[i].y_m));
    double d = r.trajectory[i].yaw_rad - r.trajectory[i - 1].yaw_rad;
    if (d > std::numbers::pi) d -= 2 * std::numbers::pi;
    if (d < -std::numbers::pi) d += 2 * std::numbers::pi;
    turned += d;
  }
  std::printf("turned %.1f deg, origin wandered %.4f m\n", turned * 180 / std::numbers::pi, max_offset);
  EXPECT_GT(turned, std::numbers::pi);  // left wheel back, right forward: counter-clockwise
  // The casters flip as the turn starts and drag the origin a little; turning
  // about any other point (the footprint centre is 0 m, the front 0.5 m away)
  // would sweep it by tens of centimetres.
  EXPECT_LT(max_offset, 0.08);
}

TEST(DriveEpisode, EncoderOdometryMatchesGroundTruthWithinOnePercentOver5m) {
  DemandScript s;
  s.rows = {{0.0, 0.35, 0.35, true}, {4.0, 0.25, 0.4, true}, {7.0, 0.35, 0.3, true}, {12.0, 0.0, 0.0, true}};
  const DriveResult r = run_drive(open_floor(), chair(), s, options(14.0));
  double path = 0.0;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    path += std::hypot(r.trajectory[i].x_m - r.trajectory[i - 1].x_m, r.trajectory[i].y_m - r.trajectory[i - 1].y_m);
  }
  const Eigen::Vector3d odo = odometry(r.trajectory);
  const auto& end = r.trajectory.back();
  const double err = std::hypot(odo.x() - end.x_m, odo.y() - end.y_m);
  std::printf("path %.3f m, odometry error %.4f m (%.2f %%)\n", path, err, 100 * err / path);
  ASSERT_GT(path, 5.0);
  EXPECT_LT(err / path, 0.01);
  EXPECT_GT(r.encoder_frames, 1000u);
}

TEST(DriveEpisode, StaleDemandBrakesTheChairToAStop) {
  DemandScript s;
  s.rows = {{0.0, 0.5, 0.5, true}, {3.0, 0.5, 0.5, false}};  // the stack goes silent at 3 s
  const DriveResult r = run_drive(open_floor(), chair(), s, options(6.0));
  double speed_at_3 = 0.0;
  double brake_at = -1.0;
  for (const auto& x : r.trajectory) {
    if (std::abs(x.t_s - 3.0) < 1e-6) speed_at_3 = x.speed_mps;
    if (x.t_s > 3.0 && brake_at < 0.0 && x.braking) brake_at = x.t_s;
  }
  std::printf("speed at 3 s %.3f, brake at %.3f s, final speed %.4f\n", speed_at_3, brake_at, r.trajectory.back().speed_mps);
  EXPECT_GT(speed_at_3, 0.5);
  EXPECT_GT(brake_at, 3.09);  // not before the watchdog period ...
  EXPECT_LT(brake_at, 3.13);  // ... and within one bus period of it
  EXPECT_LT(std::abs(r.trajectory.back().speed_mps), 0.01);
}

TEST(DriveEpisode, CentredChairPasses82cmOpeningOffsetOneTouchesTheJamb) {
  const DriveResult centred = run_drive(doorway(0.82, 0.0), chair(), constant(0.4, 0.4, 8.0), options(8.0));
  EXPECT_TRUE(centred.contacts.empty()) << centred.contacts.front().chair_body << " touched "
                                        << centred.contacts.front().other;
  EXPECT_GT(centred.trajectory.back().x_m, 1.5) << "did not get through";

  const DriveResult offset = run_drive(doorway(0.82, 0.15), chair(), constant(0.4, 0.4, 8.0), options(8.0));
  ASSERT_FALSE(offset.contacts.empty());
  const Contact& c = offset.contacts.front();
  std::printf("offset chair: %s touched %s at t=%.2f (%.3f, %.3f, %.3f)\n", c.chair_body.c_str(), c.other.c_str(),
              c.t_s, c.position_m.x(), c.position_m.y(), c.position_m.z());
  EXPECT_TRUE(c.other.find("left") != std::string::npos) << c.other;  // offset to the left: the left jamb
  EXPECT_NEAR(c.position_m.x(), 0.0, 0.05);
}

TEST(DriveEpisode, APedestrianWaitsForAParkedChairInsteadOfWalkingIntoIt) {
  worlds::Scenario s = open_floor();
  worlds::Pedestrian p;
  p.start_time_s = 1.0;
  p.speed_mps = 1.0;
  p.path_m = {{0.0, 3.0}, {0.0, -3.0}};  // straight through the chair's side
  s.pedestrians.push_back(p);
  const worlds::WorldGeometry g = worlds::build_world(s);
  PhysicsWorld world(s, g, chair());
  for (int i = 0; i < 6 * 240; ++i) world.step();
  EXPECT_TRUE(world.contacts().empty()) << world.contacts().front().other;
  // It stopped short of the chair's side (y = 0.305) by its radius, the 15 cm gap and the half
  // metre it looks ahead, within a step.
  ASSERT_EQ(world.pedestrian_positions().size(), 1u);
  const Eigen::Vector2d at = world.pedestrian_positions()[0];
  EXPECT_NEAR(at.x(), 0.0, 1e-9);
  EXPECT_NEAR(at.y(), 0.305 + 0.25 + 0.15 + 0.5, 0.03);
}

TEST(DriveEpisode, AChairDrivingIntoAPedestrianIsRecordedAsAContact) {
  // A pedestrian stands 2 m ahead (it starts walking only after the run); the chair drives into it.
  worlds::Scenario s = open_floor();
  worlds::Pedestrian p;
  p.start_time_s = 100.0;
  p.path_m = {{2.0, 0.0}, {2.0, 3.0}};
  s.pedestrians.push_back(p);
  const DriveResult r = run_drive(s, chair(), constant(0.4, 0.4, 8.0), options(8.0));
  ASSERT_FALSE(r.contacts.empty());
  EXPECT_EQ(r.contacts.front().other, "pedestrian_0");
}

TEST(DriveEpisode, SameScenarioTwiceIsBitIdentical) {
  DemandScript s;
  s.rows = {{0.0, 0.6, 0.4, true}, {2.0, -0.2, 0.5, true}, {4.0, 0.3, 0.3, true}};
  std::ostringstream log_a, log_b;
  const DriveResult a = run_drive(doorway(0.9, 0.2), chair(), s, options(6.0, &log_a));
  const DriveResult b = run_drive(doorway(0.9, 0.2), chair(), s, options(6.0, &log_b));
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_EQ(a.trajectory[i].x_m, b.trajectory[i].x_m) << i;
    ASSERT_EQ(a.trajectory[i].y_m, b.trajectory[i].y_m) << i;
    ASSERT_EQ(a.trajectory[i].yaw_rad, b.trajectory[i].yaw_rad) << i;
    ASSERT_EQ(a.trajectory[i].left_ticks, b.trajectory[i].left_ticks) << i;
  }
  EXPECT_EQ(log_a.str(), log_b.str());
  EXPECT_FALSE(log_a.str().empty());
}

}  // namespace
}  // namespace copilot::sim
