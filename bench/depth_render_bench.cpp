// Depth frames per VGA sensor on one CPU core (or a GPU where EGL finds one):
// the raw depth pass alone (the baseline) against the full carmine-1.09 frame
// (camera pass, projector pass, readback, noise model), in a generated paper world.
//   build/bench/depth_render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <numbers>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "sim/sensor/structured_light_model.h"
#include "worlds/generator.h"
#include "worlds/world_geometry.h"

namespace {

using namespace copilot;

struct Rig {
  ChairModel chair = load_chair_model(COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf");
  worlds::Scenario scenario = worlds::generate_scenario(worlds::Profile::kHard, 1, 2);
  worlds::WorldGeometry geometry = worlds::build_world(scenario);
  sim::DepthRenderer renderer{scenario, geometry, &chair};
  const SensorMount& mount = sim::find_sensor(chair, "left");
  Transform3<frame::World, frame::Vehicle> T_world_vehicle{
      rotation_from_rpy(0, 0, scenario.chair.yaw_deg * std::numbers::pi / 180.0),
      Eigen::Vector3d(scenario.chair.x_m, scenario.chair.y_m, 0.0)};
};

Rig& rig() {
  static Rig r;
  return r;
}

void BM_RawDepthPass(benchmark::State& state) {
  Rig& r = rig();
  sim::RenderedView view;
  r.renderer.set_chair_pose(r.T_world_vehicle);
  const auto T = r.T_world_vehicle * r.mount.T_vehicle_sensor;
  for (auto _ : state) {
    r.renderer.render(T, r.mount.intrinsics, Eigen::Vector3d(0.075, 0, 0), false, view);
    benchmark::DoNotOptimize(view.z_m.data());
  }
  state.SetLabel(r.renderer.description());
}

void BM_FullCarmineFrame(benchmark::State& state) {
  Rig& r = rig();
  sim::SimulatedDepthSensor sensor(r.renderer, r.mount, sim::structured_light_preset("carmine-1.09"), 7);
  DepthImage frame;
  std::uint64_t i = 0;
  for (auto _ : state) {
    sensor.capture(r.T_world_vehicle, 0.0, i++, frame);
    benchmark::DoNotOptimize(frame.mm.data());
  }
}

void BM_SensorModelOnly(benchmark::State& state) {
  Rig& r = rig();
  sim::RenderedView view;
  r.renderer.render(r.T_world_vehicle * r.mount.T_vehicle_sensor, r.mount.intrinsics, Eigen::Vector3d(0.075, 0, 0), true, view);
  sim::StructuredLightSensor model(r.mount.intrinsics, sim::structured_light_preset("carmine-1.09"), 7, r.mount.link);
  DepthImage frame;
  std::uint64_t i = 0;
  for (auto _ : state) {
    model.apply(view, i++, 0.0, frame);
    benchmark::DoNotOptimize(frame.mm.data());
  }
}

BENCHMARK(BM_RawDepthPass)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullCarmineFrame)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SensorModelOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
