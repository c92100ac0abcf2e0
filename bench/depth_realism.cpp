// How the simulated Carmine compares with real PrimeSense-class frames: the
// statistics of ../shared/data/real-depth/README.md (measured over 14 real
// Kinect v1 / Xtion frames) computed the same way on simulated flat surfaces.
//   build/bench/depth_realism [--preset carmine-1.09]
// Per depth bin: the along-ray residual std about planes fitted in 15x15 and
// 31x31 px windows (>= 90 % valid), the fraction of pixels without a return
// inside surfaces, and the depth-level spacing constant C = z^2 / dz.

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "sim/sensor/structured_light_model.h"
#include "worlds/world_geometry.h"

namespace {

using namespace copilot;

struct RealRow {
  double lo, hi, sigma15_mm, sigma31_mm, invalid;
};
// ../shared/data/real-depth/README.md, "Measured statistics (pooled over the 14 frames)".
constexpr RealRow kReal[] = {{0.5, 1.0, 1.6, 2.0, 0.082}, {1.0, 1.5, 2.2, 2.8, 0.097}, {1.5, 2.0, 4.2, 5.3, 0.108},
                             {2.0, 2.5, 6.9, 8.5, 0.117}, {2.5, 3.0, 9.1, 11.0, 0.081}, {3.0, 3.5, 12.7, 19.4, 0.072},
                             {3.5, 4.0, 17.7, 27.3, 0.104}};

// Residual std (mm) of a least-squares plane z(u, v) over a window, or -1 if under 90 % valid.
double window_sigma(const DepthImage& d, int u0, int v0, int size) {
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> z;
  for (int v = v0; v < v0 + size; ++v) {
    for (int u = u0; u < u0 + size; ++u) {
      if (const auto mm = d.at(u, v)) {
        rows.emplace_back(u - u0, v - v0, 1.0);
        z.push_back(mm);
      }
    }
  }
  if (static_cast<double>(z.size()) < 0.9 * size * size) return -1.0;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(z.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(z.size()));
  for (std::size_t i = 0; i < z.size(); ++i) {
    A.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
    b[static_cast<Eigen::Index>(i)] = z[i];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  const Eigen::VectorXd r = A * x - b;
  return std::sqrt(r.squaredNorm() / static_cast<double>(z.size() - 3));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string preset = argc > 2 && std::string(argv[1]) == "--preset" ? argv[2] : "carmine-1.09";
  const ChairModel chair = load_chair_model(COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf");
  const SensorMount& mount = sim::find_sensor(chair, "left");
  const sim::StructuredLightParams params = sim::structured_light_preset(preset);
  const double fb = mount.intrinsics.fx_px * params.projector_baseline_m;

  std::printf("simulated '%s' (left sensor, serial %s) against real Kinect v1 / Xtion frames\n", preset.c_str(),
              mount.intrinsics.serial.c_str());
  std::printf("%-9s | %-17s | %-17s | %-15s | %s\n", "depth (m)", "sigma 15px (mm)", "sigma 31px (mm)", "no return",
              "C = z^2/dz");
  std::printf("%-9s | %8s %8s | %8s %8s | %7s %7s | %s\n", "", "sim", "real", "sim", "real", "sim", "real",
              "sim (real 342-371)");
  for (const RealRow& row : kReal) {
    // A matte wall turned 20 deg, placed so the middle of the bin is at the image centre.
    const double z_mid = 0.5 * (row.lo + row.hi);
    worlds::Scenario s;
    worlds::WorldGeometry g;
    g.parts.push_back({"wall", worlds::Part::Shape::kBox, {0.1, 14.0, 8.0},
                       Eigen::Isometry3d(Eigen::Translation3d(z_mid + 0.05, 0, 3.0)), worlds::Material::kMatte, false});
    sim::DepthRenderer renderer(s, g, nullptr);
    sim::SimulatedDepthSensor sensor(renderer, mount, params, 11);
    const Transform3<frame::World, frame::Sensor> T(
        rotation_from_rpy(0, 0, 20.0 * std::numbers::pi / 180.0) * rotation_body_optical(),
                                                    Eigen::Vector3d(0, 0, 1.5));
    std::vector<double> s15, s31;
    std::size_t inside = 0, empty = 0;
    std::set<int> levels;
    for (int f = 0; f < 4; ++f) {
      DepthImage d;
      sensor.capture_at(T, 0.0, static_cast<std::uint64_t>(f), d);
      for (int v0 = 40; v0 + 31 < d.height - 40; v0 += 31) {
        for (int u0 = 40; u0 + 31 < d.width - 40; u0 += 31) {
          // Only windows whose true depth lies in the bin.
          const float zt = sensor.last_view().z_m[static_cast<std::size_t>((v0 + 15) * d.width + u0 + 15)];
          if (zt < row.lo || zt >= row.hi) continue;
          if (const double a = window_sigma(d, u0 + 8, v0 + 8, 15); a >= 0) s15.push_back(a);
          if (const double b = window_sigma(d, u0, v0, 31); b >= 0) s31.push_back(b);
          for (int v = v0; v < v0 + 31; ++v) {
            for (int u = u0; u < u0 + 31; ++u) {
              ++inside;
              const auto mm = d.at(u, v);
              empty += mm == 0 ? 1 : 0;
              if (mm) levels.insert(mm);
            }
          }
        }
      }
    }
    // Level spacing: neighbouring distinct values in the bin's middle.
    std::vector<double> c;
    int prev = -1;
    for (const int l : levels) {
      if (prev > 0 && l - prev > 0) c.push_back((l / 1000.0) * (l / 1000.0) / ((l - prev) / 1000.0));
      prev = l;
    }
    std::printf("%3.1f-%3.1f   | %8.1f %8.1f | %8.1f %8.1f | %6.1f%% %6.1f%% | %.0f (8 f b = %.0f)\n", row.lo, row.hi,
                median(s15), row.sigma15_mm, median(s31), row.sigma31_mm,
                inside ? 100.0 * static_cast<double>(empty) / static_cast<double>(inside) : 0.0, 100.0 * row.invalid,
                median(c), 8.0 * fb);
  }
  return 0;
}
