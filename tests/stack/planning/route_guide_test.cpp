#include "stack/planning/route_guide.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "stack/planning/door_path.h"
#include "stack/planning/local_planner.h"
#include "tests/support/costmap_scene.h"

namespace copilot {
namespace {

using Pose = Transform2<frame::Odom, frame::Vehicle>;

Polygon2 chair_footprint() { return Polygon2::rectangle({-0.495, -0.305}, {0.495, 0.305}); }

// A 12 cm wall along y at x in [0, 0.12] with a 92 cm opening centred on y = 0, and a leaf
// hinged at its left jamb, swung 90 degrees towards the approaching chair (paper_00128 of seed 3).
struct Scene : copilot::testing::CostmapScene {
  Scene() {
    parts = {Polygon2::rectangle({0.0, -4.0}, {0.12, -0.46}), Polygon2::rectangle({0.0, 0.46}, {0.12, 4.0}),
             Polygon2::rectangle({-0.88, 0.46}, {0.0, 0.505})};
  }
};

struct Outcome {
  bool reached{false}, collided{false}, stuck{false};
};

// Closed loop on a kinematic unicycle, steered by the centreline terms, or by the route guide.
Outcome drive(Pose q, const RollingCostmap& map, const Scene& scene, bool guided, const LocalPlannerParams& params = {}) {
  const LocalPlanner planner(params);
  const Polygon2 fp = chair_footprint();
  VelocityCommand cur;
  Outcome o;
  RouteGuide guide;
  for (int k = 0; k < 600; ++k) {
    const DoorPath path = make_door_path({0.06, 0.0}, 0.0, 0.92, q.translation_m, {});
    if (path.remaining_m(q.translation_m) <= 0.05) {
      o.reached = true;
      return o;
    }
    const bool ok = guided && guide.build(map, path.goal_m, q.translation_m, {});
    const PlanResult r = planner.plan(map, path, q, cur, ok ? &guide : nullptr);
    if (!r.valid) {
      o.stuck = true;
      return o;
    }
    cur = r.command;
    for (int s = 0; s < 10; ++s) {
      const double mid = q.yaw_rad + 0.5 * cur.w_rps * 0.01;
      q.translation_m += cur.v_mps * 0.01 * Eigen::Vector2d(std::cos(mid), std::sin(mid));
      q.yaw_rad = wrap_angle(q.yaw_rad + cur.w_rps * 0.01);
      if (scene.touches(fp.transformed(q))) o.collided = true;
    }
  }
  return o;
}

TEST(RouteGuide, RunsRoundTheLeafsEndAndDownTheMiddleOfTheOpening) {
  RollingCostmap map({}, chair_footprint());
  const Scene scene;
  scene.draw(map);
  const Eigen::Vector2d goal(1.05, 0.0), from(-1.6, 0.55);  // behind the leaf
  RouteGuide guide;
  ASSERT_TRUE(guide.build(map, goal, from, {}));
  ASSERT_TRUE(guide.valid());
  // The navigation function falls towards the goal, and behind the leaf it costs more than the
  // straight line (the way runs round its end).
  EXPECT_LT(guide.cost_to_go({-0.5, 0.0}), guide.cost_to_go({-1.0, 0.0}));
  EXPECT_NEAR(guide.cost_to_go(goal), 0.0, 0.05);
  EXPECT_GT(guide.cost_to_go(from), (goal - from).norm() + 0.2);
  // The route keeps the chair's half width off the leaf: it passes its end (x = -0.88) to the
  // right, and it goes through the opening within 5 cm of the middle.
  const RouteGuideParams p;
  bool passed_end = false;
  for (const auto& q : guide.route()) {
    if (q.x() > -0.88 && q.x() < 0.0) {
      EXPECT_LT(q.y(), 0.46 - p.clearance_m + 0.03) << q.transpose();
      passed_end = true;
    }
    if (q.x() > 0.0 && q.x() < 0.12) {
      EXPECT_LT(std::abs(q.y()), 0.05) << q.transpose();
    }
  }
  EXPECT_TRUE(passed_end);
  // The carrot is in sight of the chair, round the leaf's end: to the right of its line.
  EXPECT_LT(guide.carrot().y(), 0.46 - p.clearance_m + 0.03);
  EXPECT_GT((guide.carrot() - from).norm(), 0.3);
}

TEST(RouteGuide, NoRouteOffTheGridOrOutOfAClosedRoom) {
  RollingCostmap map({}, chair_footprint());
  Scene scene;
  scene.draw(map);
  RouteGuide guide;
  EXPECT_FALSE(guide.build(map, {50.0, 0.0}, {0.0, -1.0}, {}));  // goal off the 8 m grid
  EXPECT_FALSE(guide.valid());
  EXPECT_EQ(guide.cost_to_go({0.0, 0.0}), RouteGuide::kUnreachable);
  scene.parts.push_back(Polygon2::rectangle({0.0, -0.46}, {0.12, 0.46}));  // the opening shut
  RollingCostmap shut({}, chair_footprint());
  scene.draw(shut);
  EXPECT_FALSE(guide.build(shut, {1.05, 0.0}, {-1.6, 0.0}, {}));
}

// With its nose behind the leaf's end, every arc the centreline terms favour runs the chair into
// the leaf, and it stops; steered by the route guide, it goes round the end and through.
TEST(LocalPlanner, GoesRoundALeafsEndByTheRouteGuideWhereTheCentrelineLeavesItStuck) {
  RollingCostmap map({}, chair_footprint());
  const Scene scene;
  scene.draw(map);
  for (const double y : {0.35, 0.45, 0.55}) {
    const Pose start(-1.6, y, 0.0);
    ASSERT_FALSE(map.footprint_collides(start));
    const Outcome plain = drive(start, map, scene, false);
    EXPECT_TRUE(plain.stuck) << "y " << y;
    EXPECT_FALSE(plain.collided) << "y " << y;
    // From y = 0.45 the way round passes the leaf's end nearer than escape_exact_m (6.5 cm) to
    // where it is drawn, escaping the cells' margin all the way: the chair stops 6.5 cm from it,
    // untouched. Judged by the cells alone it goes round (paper_00531 of seed 3 in the closed
    // loop, the same; there the user backs off and presses again).
    LocalPlannerParams cells_only;
    cells_only.escape_exact_m = 0.0;
    for (const bool exact : {false, true}) {
      const Outcome guided = drive(start, map, scene, true, exact ? LocalPlannerParams{} : cells_only);
      const std::string what = std::string(exact ? "" : "cells only, ") + "y " + std::to_string(y);
      EXPECT_FALSE(guided.collided) << what;
      if (exact && y == 0.45) {
        EXPECT_TRUE(guided.stuck) << what;
      } else {
        EXPECT_TRUE(guided.reached) << what << (guided.stuck ? ": no admissible trajectory" : ": timed out");
      }
    }
  }
}

}  // namespace
}  // namespace copilot
