#include "sim/eval_detection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/perception/door_validation.h"
#include "stack/perception/feature_detector.h"
#include "stack/perception/occupancy_histogram.h"
#include "stack/perception/warp_fuse.h"
#include "worlds/generator.h"
#include "worlds/world_geometry.h"

namespace copilot::sim {
namespace {

double median_abs(std::vector<double> v) {
  if (v.empty()) return 0.0;
  for (auto& x : v) x = std::abs(x);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

Detector parse_detector(const std::string& n, const std::string& flag) {
  if (n == "histogram") return Detector::kHistogram;
  if (n == "features") return Detector::kFeatures;
  throw std::invalid_argument(flag + " '" + n + "': expected 'histogram' or 'features'");
}

const char* name(Detector d) { return d == Detector::kFeatures ? "features" : "histogram"; }

std::vector<PoseResult> evaluate_detection(const std::vector<worlds::Scenario>& scenarios, const ChairModel& chair,
                                           const EvalDetectionParams& params) {
  std::vector<PoseResult> results;
  WarpFuse fuse(chair.sensors);
  const HistogramParams hp;
  FeatureDetector features;
  const DoorValidationParams vp;
  FusedDepth fused;
  std::vector<ColumnBoundary> columns;
  for (const worlds::Scenario& s : scenarios) {
    const worlds::WorldGeometry g = worlds::build_world(s);
    RendererOptions ro;
    ro.glass_visible = s.glass_returns == worlds::GlassReturns::kNone;
    DepthRenderer renderer(s, g, &chair, ro);
    std::vector<std::unique_ptr<SimulatedDepthSensor>> sensors;
    for (const auto& m : chair.sensors) sensors.push_back(std::make_unique<SimulatedDepthSensor>(renderer, m, params.sensor, s.seed));
    const bool positive = s.layout == worlds::Layout::kDoorway && s.clear_width_m() >= worlds::kAdaMinWidth_m &&
                          s.beyond.type != worlds::Beyond::kObstruction;
    const Eigen::Vector2d true_centre = g.clear_opening.empty() ? Eigen::Vector2d::Zero()
                                                                 : Eigen::Vector2d(0.0, g.clear_opening.centroid_m().y());
    std::uint64_t frame = 0;
    for (const double f : params.approach_fractions) {
      const double yaw = f * s.chair.yaw_deg * std::numbers::pi / 180.0;
      const Transform3<frame::World, frame::Vehicle> T(rotation_from_rpy(0, 0, yaw),
                                                       Eigen::Vector3d(f * s.chair.x_m, f * s.chair.y_m, 0.0));
      std::vector<DepthImage> frames(sensors.size());
      std::vector<const DepthImage*> ptrs;
      for (std::size_t k = 0; k < sensors.size(); ++k) {
        sensors[k]->capture(T, 0.0, frame, frames[k]);
        ptrs.push_back(&frames[k]);
      }
      ++frame;
      fuse.fuse(ptrs, fused);
      const double floor_z = -fused.origin_vehicle_m.z();
      std::vector<DoorwayGap> gaps;
      if (params.detector == Detector::kFeatures) {
        gaps = features.detect(fused, floor_z).gaps;
      } else {
        occupancy_histogram(fused, hp, floor_z, columns);
        gaps = find_gaps(columns, hp);
      }
      const auto candidates = validate_doors(gaps, fused, vp, floor_z);
      const auto door = nearest_door(candidates);

      PoseResult r;
      r.scenario = s.name;
      const Transform2<frame::World, frame::Vehicle> T2 = T.planar();
      r.distance_m = (true_centre - T2.translation_m).norm();
      r.relative_yaw_rad = wrap_angle(-T2.yaw_rad);  // the true normal is world +x
      r.in_range = r.distance_m >= params.min_distance_m && r.distance_m <= params.max_distance_m &&
                   std::abs(r.relative_yaw_rad) <= DoorValidationParams{}.max_yaw_rad;
      // Visible: each jamb edge seen by some sensor over most of its height.
      if (!g.clear_opening.empty()) {
        const AxisBox2 b = g.clear_opening.bounds();
        r.visible = true;
        for (const double y : {b.min_m.y(), b.max_m.y()}) {
          int seen = 0;
          for (double z = 0.3; z <= 1.5; z += 0.1) {
            bool any = false;
            for (const auto& m : chair.sensors) {
              const Eigen::Vector3d p_sensor = (T * m.T_vehicle_sensor).inverse() * Eigen::Vector3d(0.0, y, z);
              any = any || (p_sensor.z() > m.intrinsics.min_range_m && m.intrinsics.project(p_sensor).has_value());
            }
            seen += any ? 1 : 0;
          }
          r.visible = r.visible && seen >= 8;
        }
      }
      r.expected = positive;
      r.detected = door.has_value();
      if (!door) {
        static constexpr const char* kWhy[] = {"", "narrow", "wide", "yaw", "blocked", "no wall"};
        for (const auto& c : candidates) {
          char buf[48];
          std::snprintf(buf, sizeof buf, "%s%s %.3f m", r.why.empty() ? "" : ", ", kWhy[static_cast<int>(c.rejection)],
                        c.door.width_m);
          r.why += buf;
        }
        if (r.why.empty()) r.why = "no opening";
      }
      if (door) {
        const Eigen::Vector2d c = T2 * door->centre_m;
        r.centre_error_m = (c - true_centre).norm();
        r.correct = positive && r.centre_error_m < params.match_m;
        r.width_error_m = door->width_m - s.clear_width_m();
        r.yaw_error_rad = wrap_angle(door->yaw_rad + T2.yaw_rad);
      }
      results.push_back(r);
    }
  }
  return results;
}

EvalSummary summarize(const std::vector<PoseResult>& results) {
  EvalSummary s;
  std::vector<double> w, c, y;
  for (const auto& r : results) {
    ++s.poses;
    if (r.expected && r.in_range && r.visible) {
      ++s.positives_in_range;
      if (r.correct) ++s.true_positives;
    }
    if (r.detected && !r.correct) ++s.false_positives;
    if (!r.expected) {
      ++s.negatives;
      if (r.detected) ++s.negatives_offered;
    }
    if (r.correct && r.in_range && r.visible) {
      w.push_back(r.width_error_m);
      c.push_back(r.centre_error_m);
      y.push_back(r.yaw_error_rad);
    }
  }
  s.median_width_error_m = median_abs(w);
  s.median_centre_error_m = median_abs(c);
  s.median_yaw_error_rad = median_abs(y);
  return s;
}

void write_eval_json(std::ostream& o, const EvalSummary& s, const std::vector<PoseResult>& results) {
  o << "{\n  \"poses\": " << s.poses << ",\n  \"positives_in_range\": " << s.positives_in_range
    << ",\n  \"true_positives\": " << s.true_positives << ",\n  \"recall\": " << s.recall()
    << ",\n  \"false_positives\": " << s.false_positives << ",\n  \"negatives\": " << s.negatives
    << ",\n  \"negatives_offered\": " << s.negatives_offered << ",\n  \"median_width_error_m\": " << s.median_width_error_m
    << ",\n  \"median_centre_error_m\": " << s.median_centre_error_m
    << ",\n  \"median_yaw_error_deg\": " << s.median_yaw_error_rad * 180.0 / std::numbers::pi << ",\n  \"results\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    o << "    {\"scenario\": \"" << r.scenario << "\", \"distance_m\": " << r.distance_m << ", \"visible\": " << (r.visible ? "true" : "false") << ", \"expected\": "
      << (r.expected ? "true" : "false") << ", \"detected\": " << (r.detected ? "true" : "false")
      << ", \"correct\": " << (r.correct ? "true" : "false") << ", \"width_error_m\": " << r.width_error_m
      << ", \"centre_error_m\": " << r.centre_error_m << ", \"yaw_error_deg\": "
      << r.yaw_error_rad * 180.0 / std::numbers::pi << ", \"why\": \"" << r.why << "\"}" << (i + 1 < results.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
}

}  // namespace copilot::sim
