// Depth frames per VGA sensor on one CPU core, in a generated hard world with
// the chair's body in view: each render backend (the CPU rasteriser, and EGL:
// llvmpipe here, a GPU where EGL finds one) for the camera pass alone and for
// the full carmine-1.09 frame (camera and projector passes, the noise model),
// at native resolution and at half (--fast-depth), and the noise model alone.
//   build/bench/depth_render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <memory>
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
  const SensorMount& mount = sim::find_sensor(chair, "left");
  Transform3<frame::World, frame::Vehicle> T_world_vehicle{
      rotation_from_rpy(0, 0, scenario.chair.yaw_deg * std::numbers::pi / 180.0),
      Eigen::Vector3d(scenario.chair.x_m, scenario.chair.y_m, 0.0)};
  std::unique_ptr<sim::DepthRenderer> renderers[2];

  // 0: the CPU rasteriser, 1: EGL.
  sim::DepthRenderer& renderer(int backend) {
    auto& r = renderers[backend];
    if (!r) {
      sim::RendererOptions o;
      o.backend = backend == 0 ? sim::RenderBackendKind::kSoftware : sim::RenderBackendKind::kEgl;
      r = std::make_unique<sim::DepthRenderer>(scenario, geometry, &chair, o);
      r->set_chair_pose(T_world_vehicle);
    }
    return *r;
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

void BM_CameraPass(benchmark::State& state) {
  Rig& r = rig();
  sim::DepthRenderer& renderer = r.renderer(static_cast<int>(state.range(0)));
  sim::RenderedView view;
  const auto T = r.T_world_vehicle * r.mount.T_vehicle_sensor;
  for (auto _ : state) {
    renderer.render(T, r.mount.intrinsics, Eigen::Vector3d(0.075, 0, 0), false, view);
    benchmark::DoNotOptimize(view.z_m.data());
  }
  state.SetLabel(renderer.description());
}

void BM_FullCarmineFrame(benchmark::State& state) {
  Rig& r = rig();
  sim::DepthRenderer& renderer = r.renderer(static_cast<int>(state.range(0)));
  sim::StructuredLightParams p = sim::structured_light_preset("carmine-1.09");
  p.resolution_scale = state.range(1) == 1 ? 1.0 : 0.5;
  sim::SimulatedDepthSensor sensor(renderer, r.mount, p, 7);
  DepthImage frame;
  std::uint64_t i = 0;
  for (auto _ : state) {
    sensor.capture(r.T_world_vehicle, 0.0, i++, frame);
    benchmark::DoNotOptimize(frame.mm.data());
  }
  state.SetLabel(std::string(state.range(0) == 0 ? "software" : "EGL") + (state.range(1) == 1 ? ", VGA" : ", QVGA replicated"));
}

void BM_SensorModelOnly(benchmark::State& state) {
  Rig& r = rig();
  sim::StructuredLightParams p = sim::structured_light_preset("carmine-1.09");
  p.resolution_scale = state.range(0) == 1 ? 1.0 : 0.5;
  DepthIntrinsics in = r.mount.intrinsics;
  if (state.range(0) != 1) {
    in.width_px /= 2;
    in.height_px /= 2;
    in.fx_px *= 0.5;
    in.fy_px *= 0.5;
    in.cx_px = (in.cx_px + 0.5) * 0.5 - 0.5;
    in.cy_px = (in.cy_px + 0.5) * 0.5 - 0.5;
  }
  sim::RenderedView view;
  r.renderer(0).render(r.T_world_vehicle * r.mount.T_vehicle_sensor, in, Eigen::Vector3d(0.075, 0, 0), true, view);
  sim::StructuredLightSensor model(in, p, 7, r.mount.link);
  DepthImage frame;
  std::uint64_t i = 0;
  for (auto _ : state) {
    model.apply(view, i++, 0.0, frame);
    benchmark::DoNotOptimize(frame.mm.data());
  }
  state.SetLabel(state.range(0) == 1 ? "VGA" : "QVGA");
}

// Arguments: backend (0 software, 1 EGL); resolution (1 native, 2 half).
BENCHMARK(BM_CameraPass)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullCarmineFrame)->Args({0, 1})->Args({1, 1})->Args({0, 2})->Args({1, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SensorModelOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
