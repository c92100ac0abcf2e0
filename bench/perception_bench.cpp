// The stack's door detection per frame pair on one core: the depth LUT correction
// of a whole VGA frame, warp & fuse of two VGA frames (without and with both
// LUTs applied as they are fused), the occupancy histogram (and finding the
// openings), the feature detector, VALIDATE-DOORS, and the whole pipeline (two
// raw VGA frames, LUTs included, to the door) with either detector. Frames are rendered once (carmine-1.09) from a
// generated paper scene.
//   taskset -c 0 build/bench/perception_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <memory>
#include <numbers>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/perception/depth_lut.h"
#include "stack/perception/door_validation.h"
#include "stack/perception/feature_detector.h"
#include "stack/perception/occupancy_histogram.h"
#include "stack/perception/wall_plane.h"
#include "stack/perception/warp_fuse.h"
#include "worlds/world_geometry.h"

namespace {

using namespace copilot;

struct Frames {
  ChairModel chair = load_chair_model(COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf");
  std::vector<DepthImage> images;
  std::vector<const DepthImage*> ptrs;
  Frames() {
    worlds::Scenario s;
    s.seed = 3;
    s.layout = worlds::Layout::kDoorway;
    s.doorway.width_m = 0.9;
    s.chair = {-2.0, 0.2, 5.0};
    const worlds::WorldGeometry g = worlds::build_world(s);
    sim::DepthRenderer renderer(s, g, &chair);
    const Transform3<frame::World, frame::Vehicle> T(rotation_from_rpy(0, 0, 5.0 * std::numbers::pi / 180.0),
                                                     Eigen::Vector3d(-2.0, 0.2, 0.0));
    images.resize(chair.sensors.size());
    for (std::size_t k = 0; k < chair.sensors.size(); ++k) {
      sim::SimulatedDepthSensor sensor(renderer, chair.sensors[k], sim::structured_light_preset("carmine-1.09"), 3);
      sensor.capture(T, 0.0, 0, images[k]);
      ptrs.push_back(&images[k]);
    }
  }
};

Frames& frames() {
  static Frames f;
  return f;
}

// A LUT with a different, plausible quadratic at every pixel (K within about +-3 % over 0.5-4 m).
DepthLut plausible_lut(int width, int height) {
  DepthLut lut;
  lut.width = width;
  lut.height = height;
  const auto n = static_cast<std::size_t>(width * height);
  lut.a.resize(n);
  lut.b.resize(n);
  lut.c.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float t = static_cast<float>(i % 997) / 997.0f - 0.5f;
    lut.a[i] = 0.002f * t;
    lut.b[i] = -0.004f * t;
    lut.c[i] = 1.0f + 0.01f * t;
  }
  return lut;
}

// Both sensors' LUTs folded into warp & fuse, as the Copilot runs it.
WarpFuse fuse_with_luts(const std::vector<DepthLut>& luts) {
  WarpFuse fuse(frames().chair.sensors);
  for (std::size_t k = 0; k < luts.size(); ++k) fuse.set_lut(k, &luts[k]);
  return fuse;
}

std::vector<DepthLut> sensor_luts() {
  std::vector<DepthLut> luts;
  for (const DepthImage& f : frames().images) luts.push_back(plausible_lut(f.width, f.height));
  return luts;
}

// The whole-frame correction (DepthLut::correct, what copilot-calibrate and the
// tests use); the Copilot applies the LUT inside warp & fuse instead.
void BM_LutCorrection(benchmark::State& state) {
  const DepthImage& frame = frames().images[0];
  const DepthLut lut = plausible_lut(frame.width, frame.height);
  DepthImage work = frame;
  for (auto _ : state) {
    state.PauseTiming();
    work.mm = frame.mm;
    state.ResumeTiming();
    lut.correct(work);
    benchmark::DoNotOptimize(work.mm.data());
  }
}

void BM_WarpFuseTwoVga(benchmark::State& state) {
  WarpFuse fuse(frames().chair.sensors);
  FusedDepth out;
  for (auto _ : state) {
    fuse.fuse(frames().ptrs, out);
    benchmark::DoNotOptimize(out.x_m.data());
  }
}

void BM_WarpFuseTwoVgaWithLuts(benchmark::State& state) {
  const std::vector<DepthLut> luts = sensor_luts();
  WarpFuse fuse = fuse_with_luts(luts);
  FusedDepth out;
  for (auto _ : state) {
    fuse.fuse(frames().ptrs, out);
    benchmark::DoNotOptimize(out.x_m.data());
  }
}

void BM_OccupancyHistogram(benchmark::State& state) {
  WarpFuse fuse(frames().chair.sensors);
  FusedDepth fused;
  fuse.fuse(frames().ptrs, fused);
  std::vector<ColumnBoundary> columns;
  for (auto _ : state) {
    occupancy_histogram(fused, HistogramParams{}, -fused.origin_vehicle_m.z(), columns);
    benchmark::DoNotOptimize(find_gaps(columns, HistogramParams{}));
  }
}

void BM_FeatureDetection(benchmark::State& state) {
  WarpFuse fuse(frames().chair.sensors);
  FusedDepth fused;
  fuse.fuse(frames().ptrs, fused);
  FeatureDetector detector;
  const double floor_z = -fused.origin_vehicle_m.z();
  for (auto _ : state) benchmark::DoNotOptimize(detector.detect(fused, floor_z).gaps.data());
  state.counters["gaps"] = static_cast<double>(detector.result().gaps.size());
  state.counters["corners"] = static_cast<double>(detector.result().corners.size());
}

void BM_ValidateDoors(benchmark::State& state) {
  WarpFuse fuse(frames().chair.sensors);
  FusedDepth fused;
  fuse.fuse(frames().ptrs, fused);
  std::vector<ColumnBoundary> columns;
  const double floor_z = -fused.origin_vehicle_m.z();
  occupancy_histogram(fused, HistogramParams{}, floor_z, columns);
  const auto gaps = find_gaps(columns, HistogramParams{});
  for (auto _ : state) benchmark::DoNotOptimize(validate_doors(gaps, fused, DoorValidationParams{}, floor_z));
  state.counters["gaps"] = static_cast<double>(gaps.size());
}

void BM_WholePipeline(benchmark::State& state) {
  const std::vector<DepthLut> luts = sensor_luts();
  WarpFuse fuse = fuse_with_luts(luts);
  FusedDepth fused;
  std::vector<ColumnBoundary> columns;
  const HistogramParams hp;
  const DoorValidationParams vp;
  int found = 0;
  for (auto _ : state) {
    fuse.fuse(frames().ptrs, fused);
    const double floor_z = -fused.origin_vehicle_m.z();
    occupancy_histogram(fused, hp, floor_z, columns);
    found += nearest_door(validate_doors(find_gaps(columns, hp), fused, vp, floor_z)).has_value() ? 1 : 0;
  }
  state.counters["door_found"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}

void BM_WholePipelineFeatures(benchmark::State& state) {
  const std::vector<DepthLut> luts = sensor_luts();
  WarpFuse fuse = fuse_with_luts(luts);
  FusedDepth fused;
  FeatureDetector detector;
  const DoorValidationParams vp;
  int found = 0;
  for (auto _ : state) {
    fuse.fuse(frames().ptrs, fused);
    const double floor_z = -fused.origin_vehicle_m.z();
    found += nearest_door(validate_doors(detector.detect(fused, floor_z).gaps, fused, vp, floor_z)).has_value() ? 1 : 0;
  }
  state.counters["door_found"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}

// copilot-calibrate align's per-frame cost: the RANSAC wall plane of one VGA
// frame of a wall at 2 m turned 5 deg (carmine-1.09, measured Redwood distortion).
void BM_WallPlaneRansac(benchmark::State& state) {
  const ChairModel& chair = frames().chair;
  worlds::Scenario s;
  worlds::WorldGeometry g;
  g.parts.push_back({"wall", worlds::Part::Shape::kBox, {0.1, 14.0, 8.0},
                     Eigen::Isometry3d(Eigen::Translation3d(2.05, 0, 3.0)), worlds::Material::kMatte, false});
  sim::DepthRenderer renderer(s, g, nullptr);
  sim::SimulatedDepthSensor sensor(renderer, chair.sensors[0], sim::structured_light_preset("carmine-1.09"), 3);
  DepthImage wall;
  sensor.capture_at(Transform3<frame::World, frame::Sensor>(
                        rotation_from_rpy(0, 0, 5.0 * std::numbers::pi / 180.0) * rotation_body_optical(),
                        Eigen::Vector3d(0, 0, 1.5)),
                    0.0, 0, wall);
  WallPlane p;
  for (auto _ : state) {
    p = fit_wall_plane(wall, chair.sensors[0].intrinsics);
    benchmark::DoNotOptimize(p.normal.data());
  }
  state.counters["angle_deg"] = optical_axis_angle_rad(p) * 180.0 / std::numbers::pi;
  state.counters["inliers_pct"] = 100.0 * p.inlier_fraction;
}

BENCHMARK(BM_WallPlaneRansac)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LutCorrection)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarpFuseTwoVga)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WarpFuseTwoVgaWithLuts)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OccupancyHistogram)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FeatureDetection)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ValidateDoors)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WholePipeline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WholePipelineFeatures)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
