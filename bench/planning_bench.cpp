// Issue 6's planning budget: one costmap update (a 320-ray scan of a doorway)
// plus one local-planning cycle of >= 400 trajectories, goal <= 2 ms on one core.
#include <benchmark/benchmark.h>

#include <cmath>

#include "stack/core/chair_model.h"
#include "stack/mapping/costmap.h"
#include "stack/planning/door_path.h"
#include "stack/planning/local_planner.h"
#include "stack/planning/route_guide.h"

namespace {

using namespace copilot;
using Pose = Transform2<frame::Odom, frame::Vehicle>;

const ChairModel& chair() {
  static const ChairModel m = load_chair_model(COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf");
  return m;
}

// What the sensors see from 2 m: a wall at x = 2 with a 0.9 m opening, a room 3 m beyond, over 80 degrees.
ObstacleScan doorway_scan() {
  ObstacleScan s;
  const Eigen::Vector2d origin(0.1, 0.0);
  for (int i = 0; i < 320; ++i) {
    const double a = (-40.0 + 80.0 * i / 319.0) * M_PI / 180.0;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const double to_wall = 1.9 / d.x();
    const Eigen::Vector2d hit = origin + to_wall * d;
    if (std::abs(hit.y()) > 0.45) {
      s.rays.push_back({origin, hit, true});
    } else {
      s.rays.push_back({origin, origin + (4.9 / d.x()) * d, true});
    }
  }
  return s;
}

// The costmap after five such scans, as the planning benchmarks start from.
RollingCostmap doorway_map() {
  RollingCostmap map({}, chair().footprint);
  const ObstacleScan scan = doorway_scan();
  for (int i = 0; i < 5; ++i) map.update(scan, Pose{});
  return map;
}

void BM_CostmapUpdate(benchmark::State& state) {
  RollingCostmap map({}, chair().footprint);
  const ObstacleScan scan = doorway_scan();
  for (auto _ : state) {
    map.update(scan, Pose{});
    benchmark::DoNotOptimize(map.distance_m({1.0, 0.0}));
  }
}
BENCHMARK(BM_CostmapUpdate)->Unit(benchmark::kMillisecond);

// The distance field on its own: the field is recomputed only when an occupied cell changed (a
// repeated scan, as above, changes none after the first), so each iteration here flips one cell.
void BM_CostmapDistanceField(benchmark::State& state) {
  RollingCostmap map({}, chair().footprint);
  map.update(doorway_scan(), Pose{});
  bool occupied = false;
  for (auto _ : state) {
    occupied = !occupied;
    map.set_occupied({-1.0, 1.0}, occupied);
    map.refresh();
    benchmark::DoNotOptimize(map.distance_m({1.0, 0.0}));
  }
}
BENCHMARK(BM_CostmapDistanceField)->Unit(benchmark::kMillisecond);

void BM_LocalPlan(benchmark::State& state) {
  const RollingCostmap map = doorway_map();
  const LocalPlanner planner;
  const DoorPath path = make_door_path({2.0, 0.0}, 0.0, 0.9, {0.0, 0.0}, {});
  int trajectories = 0;
  for (auto _ : state) {
    const PlanResult r = planner.plan(map, path, Pose(0.0, 0.2, 0.1), {0.3, 0.0});
    trajectories = r.evaluated;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["trajectories"] = trajectories;
}
BENCHMARK(BM_LocalPlan)->Unit(benchmark::kMillisecond);

// One planning cycle from pose at velocity now, again and again; how many trajectories it scored.
void time_plans(benchmark::State& state, const LocalPlanner& planner, const RollingCostmap& map, const DoorPath& path,
                const Pose& pose, const VelocityCommand& now) {
  int trajectories = 0;
  for (auto _ : state) {
    const PlanResult r = planner.plan(map, path, pose, now);
    trajectories = r.evaluated;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["trajectories"] = trajectories;
}

// A braking cycle (brake_fallback): at 0.4 m/s towards the wall beside the opening, every arc of
// the window runs into it, and the window's turns are tried again braking to v_min_mps.
void BM_LocalPlanBraking(benchmark::State& state) {
  const RollingCostmap map = doorway_map();
  const LocalPlanner planner;
  const DoorPath path = make_door_path({2.0, 0.0}, 0.0, 0.9, {1.0, 1.0}, {});
  const Pose pose(1.0, 1.0, 0.0);
  if (!planner.plan(map, path, pose, {0.4, 0.0}).braking) state.SkipWithError("not a braking cycle");
  time_plans(state, planner, map, path, pose, {0.4, 0.0});
}
BENCHMARK(BM_LocalPlanBraking)->Unit(benchmark::kMillisecond);

// An escaping cycle: at 0.3 m/s, a leaf's end seen beside the chair's left drive wheel within the
// costmap's margin, the door ahead to the right; every trajectory is checked every centimetre,
// by the cells and (Arg 1, escape_exact_m) by the exact distance to where the leaf was seen.
void BM_LocalPlanEscaping(benchmark::State& state) {
  RollingCostmap map = doorway_map();
  for (double x = -1.0; x <= 0.1; x += 0.05) map.set_occupied({x, 0.352}, true);  // a leaf, ending beside the drive wheel
  map.refresh();
  LocalPlannerParams params;
  if (state.range(0) == 0) params.escape_exact_m = 0.0;
  const LocalPlanner planner(params);
  const DoorPath path = make_door_path({2.0, -0.3}, 0.0, 0.9, {0.0, 0.0}, {});
  const Pose pose(0.0, 0.0, 0.0);
  const double clearance = map.footprint_clearance_m(pose);
  if (!(clearance > 0.0 && clearance <= map.params().margin_m)) state.SkipWithError("not an escaping cycle");
  time_plans(state, planner, map, path, pose, {0.3, 0.0});
}
BENCHMARK(BM_LocalPlanEscaping)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_CostmapUpdatePlusPlan(benchmark::State& state) {
  RollingCostmap map({}, chair().footprint);
  const ObstacleScan scan = doorway_scan();
  const LocalPlanner planner;
  const DoorPath path = make_door_path({2.0, 0.0}, 0.0, 0.9, {0.0, 0.0}, {});
  int trajectories = 0;
  for (auto _ : state) {
    map.update(scan, Pose{});
    const PlanResult r = planner.plan(map, path, Pose(0.0, 0.2, 0.1), {0.3, 0.0});
    trajectories = r.evaluated;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["trajectories"] = trajectories;
}
BENCHMARK(BM_CostmapUpdatePlusPlan)->Unit(benchmark::kMillisecond);

// A detour cycle: the route guide's navigation function (searched within 2 m of the line from
// the chair to G on the 8 m grid), its carrot, and the planning cycle steered by it. Compare with
// BM_LocalPlan.
void BM_RouteGuidePlusPlan(benchmark::State& state) {
  const RollingCostmap map = doorway_map();
  const LocalPlanner planner;
  const DoorPath path = make_door_path({2.0, 0.0}, 0.0, 0.9, {0.0, 0.0}, {});
  RouteGuide guide;
  int trajectories = 0;
  const bool plan = state.range(0) != 0;
  for (auto _ : state) {
    guide.build(map, path.goal_m, {0.0, 0.2}, {});
    if (plan) {
      const PlanResult r = planner.plan(map, path, Pose(0.0, 0.2, 0.1), {0.3, 0.0}, &guide);
      trajectories = r.evaluated;
      benchmark::DoNotOptimize(r.cost);
    }
    benchmark::DoNotOptimize(guide.carrot());
  }
  state.counters["trajectories"] = trajectories;
}
// Arg 0: the guide alone; 1: the guide and the planning cycle.
BENCHMARK(BM_RouteGuidePlusPlan)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
