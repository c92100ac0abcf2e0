// Physics real-time factor: the chair driving in a generated `paper` world,
// against the chair alone on an open floor (the baseline, same run).
//   build/bench/physics_rtf_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "sim/drive_episode.h"
#include "sim/physics_world.h"
#include "worlds/generator.h"
#include "worlds/world_geometry.h"

namespace {

using namespace copilot;

const ChairModel& chair() {
  static const ChairModel m = load_chair_model(COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf");
  return m;
}

worlds::Scenario open_floor() {
  worlds::Scenario s;
  s.layout = worlds::Layout::kCorridor;
  s.gap_m = 12.0;
  s.chair = {0.0, 0.0, 0.0};
  return s;
}

// Steps the physics alone (no bus) while the chair drives a gentle curve.
void run_steps(benchmark::State& state, const worlds::Scenario& s) {
  const worlds::WorldGeometry g = worlds::build_world(s);
  constexpr int kSteps = 240 * 5;  // 5 simulated seconds per iteration
  for (auto _ : state) {
    state.PauseTiming();
    sim::PhysicsWorld world(s, g, chair());
    world.set_command({0.35, 0.3, false});
    state.ResumeTiming();
    for (int i = 0; i < kSteps; ++i) world.step();
    benchmark::DoNotOptimize(world.chair_pose());
  }
  state.counters["rtf"] = benchmark::Counter(5.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["parts"] = static_cast<double>(g.parts.size());
}

void BM_PhysicsStep_OpenFloor(benchmark::State& state) { run_steps(state, open_floor()); }
void BM_PhysicsStep_PaperWorld(benchmark::State& state) {
  run_steps(state, worlds::generate_scenario(worlds::Profile::kPaper, 1, static_cast<int>(state.range(0))));
}

// A whole scripted drive: physics, motor controller and bus in lockstep, world set-up included.
void BM_DriveEpisode_PaperWorld(benchmark::State& state) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 1, static_cast<int>(state.range(0)));
  sim::DemandScript script;
  script.rows = {{0.0, 0.4, 0.38, true}, {10.0, 0.0, 0.0, true}};
  sim::DriveOptions options;
  options.duration_s = 10.0;
  for (auto _ : state) benchmark::DoNotOptimize(sim::run_drive(s, chair(), script, options));
  state.counters["rtf"] = benchmark::Counter(10.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_PhysicsStep_OpenFloor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PhysicsStep_PaperWorld)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DriveEpisode_PaperWorld)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
