#include "stack/planning/local_planner.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "stack/planning/door_path.h"
#include "tests/support/costmap_scene.h"

namespace copilot {
namespace {

using Pose = Transform2<frame::Odom, frame::Vehicle>;

Polygon2 chair_footprint() { return Polygon2::rectangle({-0.495, -0.305}, {0.495, 0.305}); }

// A 12 cm wall along y at x in [0, 0.12] with an 82 cm clear opening centred on y = 0.
struct Wall : copilot::testing::CostmapScene {
  Wall() { parts = {Polygon2::rectangle({0.0, -4.0}, {0.12, -0.41}), Polygon2::rectangle({0.0, 0.41}, {0.12, 4.0})}; }
};

struct Outcome {
  bool reached{false};
  bool collided{false};
  bool stuck{false};
  double min_clearance_m{1e9};
  double time_s{0.0};
  int spot_turns{0};
  int braking{0};       // cycles that issued a braking trajectory's command
  double min_v_mps{1e9};
  Pose end;             // where the chair was when the loop ended
};

// Closed loop on a kinematic unicycle: the planner's command applied for one period, again and again.
Outcome drive(const Pose& start, const RollingCostmap& map, const Wall& wall, const LocalPlanner& planner,
             const VelocityCommand& initial = {}) {
  const DoorPathParams pp;
  const Polygon2 fp = chair_footprint();
  Pose q = start;
  VelocityCommand cur = initial;
  Outcome o;
  for (int k = 0; k < 600; ++k) {
    const DoorPath path = make_door_path({0.0, 0.0}, 0.0, 0.82, q.translation_m, pp);
    o.end = q;
    if (path.remaining_m(q.translation_m) <= 0.05) {
      o.reached = true;
      o.time_s = 0.1 * k;
      return o;
    }
    const PlanResult r = planner.plan(map, path, q, cur);
    if (!r.valid) {
      o.stuck = true;
      return o;
    }
    EXPECT_GE(r.evaluated, 400);
    cur = r.command;
    if (cur.v_mps == 0.0) ++o.spot_turns;
    if (r.braking) ++o.braking;
    o.min_v_mps = std::min(o.min_v_mps, cur.v_mps);
    for (int s = 0; s < 10; ++s) {  // 10 ms steps of the same arc
      const double mid = q.yaw_rad + 0.5 * cur.w_rps * 0.01;
      q.translation_m += cur.v_mps * 0.01 * Eigen::Vector2d(std::cos(mid), std::sin(mid));
      q.yaw_rad = wrap_angle(q.yaw_rad + cur.w_rps * 0.01);
      const Polygon2 placed = fp.transformed(q);
      if (wall.touches(placed)) o.collided = true;
      for (const auto& v : placed.vertices()) {
        if (std::abs(v.x() - 0.06) < 0.06) o.min_clearance_m = std::min(o.min_clearance_m, 0.41 - std::abs(v.y()));
      }
    }
  }
  return o;
}

TEST(LocalPlanner, TakesTheChairThroughAnEightyTwoCentimetreOpeningFromTwentyStartPoses) {
  RollingCostmap map({}, chair_footprint());
  const Wall wall;
  wall.draw(map);
  const LocalPlanner planner;
  int n = 0;
  for (const double y : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
    for (const double yaw_deg : {-45.0, -15.0, 15.0, 45.0}) {
      const Pose start(-3.0, y, yaw_deg * std::numbers::pi / 180.0);
      const Outcome o = drive(start, map, wall, planner);
      EXPECT_TRUE(o.reached) << "start y " << y << " yaw " << yaw_deg << (o.stuck ? ": no admissible trajectory" : ": timed out");
      EXPECT_FALSE(o.collided) << "start y " << y << " yaw " << yaw_deg;
      EXPECT_GT(o.min_clearance_m, 0.0) << "start y " << y << " yaw " << yaw_deg;
      ++n;
    }
  }
  EXPECT_EQ(n, 20);
}

TEST(LocalPlanner, StopsWhenTheOpeningIsBlocked) {
  RollingCostmap map({}, chair_footprint());
  Wall wall;
  wall.parts.push_back(Polygon2::rectangle({0.0, -0.41}, {0.12, 0.41}));  // closed
  wall.draw(map);
  const LocalPlanner planner;
  const Outcome o = drive(Pose(-2.0, 0.0, 0.0), map, wall, planner);
  EXPECT_FALSE(o.reached);
  EXPECT_TRUE(o.stuck);
  EXPECT_FALSE(o.collided);
}

// hard_00017 and paper_00015: the chair stopped beside a surface it remembers (a table, a leaf's
// end) within the costmap's 3 cm margin, where every trajectory starts lethal. It eases out of it,
// never nearer to it than it stands, and goes on; with escape_gain_m = 0 it stops for good.
TEST(LocalPlanner, EasesOutOfTheMarginItStandsInWithoutComingNearer) {
  RollingCostmap map({}, chair_footprint());
  Wall wall;
  wall.parts.push_back(Polygon2::rectangle({-2.3, -0.40}, {-2.1, -0.355}));  // beside the chair's right rear
  wall.draw(map);
  const Pose start(-2.0, 0.0, 0.0);
  const double now = map.footprint_clearance_m(start);
  ASSERT_GT(now, 0.0);
  ASSERT_LE(now, map.params().margin_m);
  ASSERT_TRUE(map.footprint_collides(start));

  const DoorPath path = make_door_path({0.0, 0.0}, 0.0, 0.82, start.translation_m, {});
  const PlanResult first = LocalPlanner{}.plan(map, path, start, {});
  ASSERT_TRUE(first.valid);
  for (const Pose& q : first.trajectory) EXPECT_GE(map.footprint_clearance_m(q), now) << "at x " << q.x() << " y " << q.y();
  EXPECT_GT(map.footprint_clearance_m(first.trajectory.back()), now);

  const Outcome o = drive(start, map, wall, LocalPlanner{});
  EXPECT_TRUE(o.reached) << (o.stuck ? "no admissible trajectory" : "timed out");
  EXPECT_FALSE(o.collided);

  LocalPlannerParams off;
  off.escape_gain_m = 0.0;
  EXPECT_FALSE(LocalPlanner{off}.plan(map, path, start, {}).valid);
  EXPECT_TRUE(drive(start, map, wall, LocalPlanner{off}).stuck);
}

// paper_00142 of closed-loop seed 9, on a map: one point seen beside the chair's left rear
// corner (a leaf's end), within the margin by the cells' distances. The door lies to the right, so
// the chair wants to turn right, which swings its rear towards the point. By the cells alone the
// outline may slide along the next cell, "no nearer", to millimetres from the point; judged also
// by the exact distance to it (escape_exact_m), the escape never comes nearer it than it is.
TEST(LocalPlanner, AnEscapeComesNoNearerWhereASurfaceWasSeenThanItIs) {
  RollingCostmap map({}, chair_footprint());
  const Eigen::Vector2d leaf_end(-0.45, 0.352);
  map.set_occupied(leaf_end, true);
  map.refresh();
  const Pose start(0.0, 0.0, 0.0);
  const double now = map.footprint_clearance_m(start);
  ASSERT_GT(now, 0.0);
  ASSERT_LE(now, map.params().margin_m);  // escaping
  const double exact_now = map.footprint_distance_m(start, {leaf_end});
  ASSERT_NEAR(exact_now, 0.047, 1e-3);
  const DoorPath path = make_door_path({3.0, -1.2}, 0.0, 0.9, start.translation_m, {});
  const auto nearest_along = [&](const PlanResult& r) {
    double d = 1e9;
    for (const Pose& q : r.trajectory) d = std::min(d, map.footprint_distance_m(q, {leaf_end}));
    return d;
  };

  LocalPlannerParams cells_only;
  cells_only.escape_exact_m = 0.0;
  const PlanResult slid = LocalPlanner{cells_only}.plan(map, path, start, {});
  ASSERT_TRUE(slid.valid);
  EXPECT_LT(slid.command.w_rps, 0.0);  // turning right, towards the door
  EXPECT_LT(nearest_along(slid), exact_now - 0.01);

  const PlanResult kept = LocalPlanner{}.plan(map, path, start, {});
  ASSERT_TRUE(kept.valid);
  EXPECT_GE(nearest_along(kept), exact_now - 1e-3);
  for (const Pose& q : kept.trajectory) EXPECT_GE(map.footprint_clearance_m(q), now);
}

// Escaping never admits a way on past something in front: boxed in ahead, it stops.
TEST(LocalPlanner, DoesNotEscapeIntoWhatStandsAhead) {
  RollingCostmap map({}, chair_footprint());
  Wall wall;
  wall.parts.push_back(Polygon2::rectangle({-2.3, -0.40}, {-2.1, -0.355}));
  wall.parts.push_back(Polygon2::rectangle({-1.48, -1.0}, {-1.4, 1.0}));  // 2.5 cm past the chair's front, all across
  wall.draw(map);
  const Pose start(-2.0, 0.0, 0.0);
  ASSERT_TRUE(map.footprint_collides(start));
  const DoorPath path = make_door_path({0.0, 0.0}, 0.0, 0.82, start.translation_m, {});
  EXPECT_FALSE(LocalPlanner{}.plan(map, path, start, {}).valid);
}

TEST(LocalPlanner, ArrivesWhenAWallStandsJustPastTheGoal) {
  // A corridor beyond the door: its far wall 15 cm in front of the chair once it stands at the goal
  // (0.99 m past the sill). With v >= 0.1 m/s a full 2 s horizon always reaches the wall; trajectories
  // that end at the goal, where the chair stops, do not.
  RollingCostmap map({}, chair_footprint());
  Wall wall;
  wall.parts.push_back(Polygon2::rectangle({0.99 + 0.495 + 0.15, -4.0}, {0.99 + 0.495 + 0.27, 4.0}));
  wall.draw(map);
  const Outcome o = drive(Pose(-2.0, 0.1, 0.1), map, wall, LocalPlanner{});
  EXPECT_TRUE(o.reached) << (o.stuck ? "no admissible trajectory" : "timed out");
  EXPECT_FALSE(o.collided);
  LocalPlannerParams whole_horizon;
  whole_horizon.goal_margin_m = 100.0;
  const Outcome blind = drive(Pose(-2.0, 0.1, 0.1), map, wall, LocalPlanner{whole_horizon});
  EXPECT_TRUE(blind.stuck) << "the wall should block trajectories that run on past the goal";
  EXPECT_FALSE(blind.collided);
}

TEST(LocalPlanner, SamplesOnlyInsideTheDynamicWindow) {
  RollingCostmap map({}, chair_footprint());
  map.refresh();
  LocalPlannerParams p;
  const LocalPlanner planner(p);
  const DoorPath path = make_door_path({3.0, 0.0}, 0.0, 0.9, {0.0, 0.0}, {});
  const PlanResult r = planner.plan(map, path, Pose{}, {0.2, 0.0});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.evaluated, p.v_samples * p.w_samples);
  EXPECT_LE(std::abs(r.command.v_mps - 0.2), p.acc_mps2 * p.period_s + 1e-9);
  EXPECT_LE(std::abs(r.command.w_rps), p.acc_rps2 * p.period_s + 1e-9);
  EXPECT_GE(r.command.v_mps, p.v_min_mps);
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_GT(r.trajectory.back().x(), 0.2);
}

TEST(DoorPath, CentrelineAndGoalOneChairLengthPastTheSill) {
  const DoorPath path = make_door_path({1.0, 2.0}, std::numbers::pi / 2, 0.9, {1.5, 0.0}, {});
  EXPECT_NEAR(path.goal_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(path.goal_m.y(), 2.99, 1e-12);
  EXPECT_NEAR(path.lateral_m({1.5, 0.0}), -0.5, 1e-12);  // right of the centreline looking through
  EXPECT_NEAR(path.past_sill_m({1.5, 0.0}), -2.0, 1e-12);
  EXPECT_LE(path.start_m.y(), 0.0);                       // starts behind the chair
  EXPECT_NEAR((path.points.back() - path.goal_m).norm(), 0.0, 1e-12);
}

// paper_00164 of seed 2 and others: the user stopped beside the free end of a leaf swung
// towards the chair, off the centreline and turned away from it. Every forward arc (v >= 0.1 m/s,
// |w| <= 0.3 rad/s: a 0.33 m radius at the least) swings the chair's nose into the leaf; turned
// on the spot towards the centreline first, it goes through. It never turns on the spot without
// coming nearer the way to the carrot: StopsWhenTheOpeningIsBlocked stops, it does not dither.
TEST(LocalPlanner, TurnsOnTheSpotBesideALeafsEndWhereEveryArcWouldTouchIt) {
  RollingCostmap map({}, chair_footprint());
  Wall wall;
  wall.parts.push_back(Polygon2::rectangle({-0.80, -0.455}, {0.0, -0.41}));  // the leaf, hinged at the right jamb
  wall.draw(map);
  const Pose start(-1.5, -0.2, -20.0 * std::numbers::pi / 180.0);
  ASSERT_FALSE(map.footprint_collides(start));

  const Outcome o = drive(start, map, wall, LocalPlanner{});
  EXPECT_TRUE(o.reached) << (o.stuck ? "no admissible trajectory" : "timed out");
  EXPECT_FALSE(o.collided);
  EXPECT_GT(o.min_clearance_m, 0.0);
  EXPECT_GT(o.spot_turns, 0);

  LocalPlannerParams forward_only;
  forward_only.spot_turn_gain_rad = 0.0;
  const Outcome f = drive(start, map, wall, LocalPlanner{forward_only});
  EXPECT_TRUE(f.stuck);
  EXPECT_EQ(f.spot_turns, 0);
}

// Turns on the spot only from standstill: at 0.2 m/s the chair cannot stop within one period.
TEST(LocalPlanner, TurnsOnTheSpotOnlyWhenItCanStopWithinOnePeriod) {
  RollingCostmap map({}, chair_footprint());
  map.refresh();
  const DoorPath path = make_door_path({3.0, 0.0}, 0.0, 0.9, {0.0, 2.0}, {});
  const Pose facing_away(0.0, 2.0, std::numbers::pi / 2);
  const LocalPlannerParams p;
  const PlanResult moving = LocalPlanner{}.plan(map, path, facing_away, {0.2, 0.0});
  EXPECT_EQ(moving.evaluated, p.v_samples * p.w_samples);
  const PlanResult still = LocalPlanner{}.plan(map, path, facing_away, {});
  EXPECT_GT(still.evaluated, p.v_samples * p.w_samples);
  ASSERT_TRUE(still.valid);
  EXPECT_EQ(still.command.v_mps, 0.0);  // facing away from the door: the turn on the spot wins
  EXPECT_LT(still.command.w_rps, 0.0);  // towards it, clockwise
}

// A wall across the way 0.5 m ahead of the chair's front while it drives at 0.4 m/s: every
// arc of the dynamic window (0.35 .. 0.45 m/s held for the 2 s horizon: 0.7 m or more) runs
// into it. Braking at acc_mps2 down to v_min_mps covers 0.29 m: that one is admissible, and it
// issues the window's lowest speed. Without brake_fallback: no trajectory, stop.
TEST(LocalPlanner, BrakesWhereEveryArcOfTheWindowRunsIntoSomething) {
  RollingCostmap map({}, chair_footprint());
  copilot::testing::CostmapScene across;
  across.parts = {Polygon2::rectangle({0.0, -1.5}, {0.12, 1.5})};
  across.draw(map);
  const DoorPath path = make_door_path({0.06, 0.0}, 0.0, 0.9, {-1.0, 0.0}, {});
  const Pose pose(-1.0, 0.0, 0.0);
  const LocalPlannerParams p;
  const VelocityCommand fast{0.4, 0.0};

  const PlanResult r = LocalPlanner{}.plan(map, path, pose, fast);
  ASSERT_TRUE(r.valid);
  EXPECT_TRUE(r.braking);
  EXPECT_NEAR(r.command.v_mps, fast.v_mps - p.acc_mps2 * p.period_s, 1e-12);
  EXPECT_GT(r.evaluated, p.v_samples * p.w_samples);  // the braking trajectories too
  ASSERT_FALSE(r.trajectory.empty());
  for (const auto& q : r.trajectory) EXPECT_FALSE(map.footprint_collides(q)) << q.x();
  // The drawn trajectory slows: 0.29 m over the horizon, not 0.7 m.
  EXPECT_NEAR(r.trajectory.back().x() - pose.x(), 0.29, 0.01);

  LocalPlannerParams stop = p;
  stop.brake_fallback = false;
  const PlanResult s = LocalPlanner{stop}.plan(map, path, pose, fast);
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.evaluated, p.v_samples * p.w_samples);

  // At v_min_mps there is nothing to brake to: only the window's arcs.
  const PlanResult slow = LocalPlanner{}.plan(map, path, Pose(-0.6, 0.0, 0.0), {p.v_min_mps, 0.0});
  EXPECT_FALSE(slow.braking);
}

// Driven on, cycle after cycle, at the wall: the chair slows to v_min_mps and stops short of it
// without touching it (the kinematic loop issues each command for one period).
TEST(LocalPlanner, BrakingCycleAfterCycleStopsShortOfTheWall) {
  RollingCostmap map({}, chair_footprint());
  Wall across;
  across.parts = {Polygon2::rectangle({0.0, -1.5}, {0.12, 1.5})};
  across.draw(map);
  const Outcome o = drive(Pose(-1.0, 0.0, 0.0), map, across, LocalPlanner{}, {0.4, 0.0});
  EXPECT_TRUE(o.stuck);
  EXPECT_FALSE(o.collided);
  EXPECT_GT(o.braking, 0);
  EXPECT_NEAR(o.min_v_mps, LocalPlannerParams{}.v_min_mps, 1e-9);
  // Stopped with the front (x + 0.495) more than the margin short of the wall at x = 0, the
  // cells' quantisation allowed for (half a cell).
  const double gap = -(o.end.x() + 0.495);
  EXPECT_GT(gap, map.params().margin_m - 0.5 * map.params().resolution_m) << gap;
  EXPECT_LT(gap, 0.5) << gap;  // and it did move on towards it
}

}  // namespace
}  // namespace copilot
