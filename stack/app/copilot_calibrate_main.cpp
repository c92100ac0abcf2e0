// copilot-calibrate: intrinsic depth calibration from flat-wall captures, and
// live alignment feedback while squaring a sensor to a wall (CoPilot §4.1).

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <numbers>

#include "stack/app/calibration.h"
#include "stack/core/chair_model.h"
#include "stack/io/depth_source.h"

int main(int argc, char** argv) {
  using namespace copilot;
  CLI::App app{"copilot-calibrate: per-pixel depth LUTs from flat-wall captures (CoPilot §4.1, eq. 1)"};
  app.require_subcommand(1);
  std::string urdf = COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf";
  std::string captures;
  std::string out;
  auto* intrinsic = app.add_subcommand("intrinsic", "fit the LUTs: plane orientation from each capture, offset from the tape measure");
  intrinsic->add_option("--captures", captures, "folder with captures.yaml and the depth PNGs")->required()->check(CLI::ExistingDirectory);
  intrinsic->add_option("--out", out, "LUT file (OpenCV FileStorage: .yml, .yml.gz, .xml)")->required();
  intrinsic->add_option("--urdf", urdf, "chair URDF (for the sensor's intrinsics)")->capture_default_str()->check(CLI::ExistingFile);
  std::string lut_path;
  auto* report = app.add_subcommand("report", "before/after mean error and spread against depth (the paper's Fig. 2) as a PNG");
  report->add_option("--captures", captures, "folder with captures.yaml (new walls, not the training ones)")
      ->required()->check(CLI::ExistingDirectory);
  report->add_option("--lut", lut_path, "LUT file from `intrinsic`")->required()->check(CLI::ExistingFile);
  report->add_option("--out", out, "PNG to write")->required();
  report->add_option("--urdf", urdf, "chair URDF")->capture_default_str()->check(CLI::ExistingFile);
  std::string depth_uri;
  std::string sensor_link;
  int max_frames = 0;
  double tolerance_deg = 1.0;
  auto* align = app.add_subcommand("align", "live feedback while squaring the sensor to a flat wall: per frame the wall plane "
                                             "by RANSAC and the angle between the optical axis and the wall normal");
  align->add_option("--depth", depth_uri, "depth source: png://DIR, openni2://[DEVICE], oni://FILE")->required();
  align->add_option("--frames", max_frames, "stop after this many frames (0: when the source is finished)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  align->add_option("--sensor", sensor_link, "the sensor's link on the chair, for its intrinsics (default: the first sensor)");
  align->add_option("--tolerance-deg", tolerance_deg, "aligned when the angle is at most this")->capture_default_str()
      ->check(CLI::Range(0.01, 45.0));
  align->add_option("--urdf", urdf, "chair URDF (for the sensor's intrinsics)")->capture_default_str()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    if (*align) {
      const ChairModel chair = load_chair_model(urdf);
      if (chair.sensors.empty()) throw std::runtime_error(urdf + ": the chair has no sensors");
      const SensorMount& mount = sensor_link.empty() ? chair.sensors.front() : chair.sensor(sensor_link);
      const DepthIntrinsics& in = mount.intrinsics;
      auto source = open_depth_source(depth_uri);
      std::printf("aligning %s (%dx%d) from %s; aligned within %.2f deg\n", mount.link.c_str(), in.width_px, in.height_px,
                  depth_uri.c_str(), tolerance_deg);
      int frames = 0, aligned = 0, waited_s = 0;
      DepthImage img;
      while (max_frames == 0 || frames < max_frames) {
        if (!source->poll(img, 1.0)) {
          if (source->finished()) break;
          if (++waited_s >= 10) throw std::runtime_error(depth_uri + ": no frame for 10 s");
          continue;
        }
        waited_s = 0;
        if (img.width != in.width_px || img.height != in.height_px) {
          throw std::runtime_error(depth_uri + ": frame " + std::to_string(frames) + " is " + std::to_string(img.width) +
                                   "x" + std::to_string(img.height) + ", " + mount.link + " is " +
                                   std::to_string(in.width_px) + "x" + std::to_string(in.height_px));
        }
        const AlignReading r = align_reading(img, in, tolerance_deg);
        aligned += r.aligned ? 1 : 0;
        std::printf("frame %4d  %s\n", frames, format_align_line(r).c_str());
        std::fflush(stdout);
        ++frames;
      }
      std::printf("%d frames, %d aligned\n", frames, aligned);
      return 0;
    }
    const CaptureSet set = load_capture_set(captures);
    const ChairModel chair = load_chair_model(urdf);
    const DepthIntrinsics& in = chair.sensor(set.sensor).intrinsics;
    const auto walls = read_wall_captures(set, in);
    if (*intrinsic) {
      const DepthLut lut = fit_depth_lut(walls, in);
      save_depth_lut(lut, out);
      for (std::size_t k = 0; k < walls.size(); ++k) {
        const double tilt = std::acos(std::min(1.0, walls[k].normal.z())) * 180.0 / std::numbers::pi;
        std::printf("  %-36s %.2f m, wall normal %.1f deg off the optical axis\n", set.captures[k].file.c_str(),
                    walls[k].offset_m, tilt);
      }
      std::printf("fitted %dx%d LUTs for %s (serial %s) from %zu captures -> %s\n", lut.width, lut.height,
                  set.sensor.c_str(), lut.serial.c_str(), walls.size(), out.c_str());
    } else {
      const DepthLut lut = load_depth_lut(lut_path);
      if (lut.serial != in.serial) {
        std::fprintf(stderr, "copilot-calibrate: warning: LUT serial %s, sensor serial %s\n", lut.serial.c_str(), in.serial.c_str());
      }
      const auto before = depth_errors(walls, in, nullptr);
      const auto after = depth_errors(walls, in, &lut);
      std::printf("%8s %16s %16s %12s %12s\n", "depth_m", "mean_err_mm raw", "mean_err_mm lut", "std_mm raw", "std_mm lut");
      for (std::size_t k = 0; k < before.size() && k < after.size(); ++k) {
        std::printf("%8.2f %16.1f %16.1f %12.1f %12.1f\n", before[k].distance_m, 1e3 * before[k].mean_abs_error_m,
                    1e3 * after[k].mean_abs_error_m, 1e3 * before[k].std_m, 1e3 * after[k].std_m);
      }
      draw_calibration_report(before, after, "intrinsic calibration of " + set.sensor + " #" + in.serial, out);
      std::printf("report: %s\n", out.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "copilot-calibrate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
