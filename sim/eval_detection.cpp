#include "sim/eval_detection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include "sim/render/depth_renderer.h"
#include "sim/top_down_view.h"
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

const char* rejection_name(DoorRejection r) {
  static constexpr const char* kWhy[] = {"door", "narrow", "wide", "yaw", "blocked", "no wall", "unseen edge", "low jamb", "view edge", "faded wall"};
  return kWhy[static_cast<int>(r)];
}

// The pose seen from above (path.png) and I_D with the candidates' jambs (path_fused.png): the world, the chair, every column's boundary
// (orange), and each opening found (green if it validated, red otherwise).
void draw_pose(const worlds::Scenario& s, const worlds::WorldGeometry& g, const ChairModel& chair,
               const Transform2<frame::World, frame::Vehicle>& T, const FusedDepth& fused,
               const std::vector<ColumnBoundary>& columns, const std::vector<DoorCandidate>& candidates,
               const std::string& path, const PoseResult& r) {
  TopDownView view(TopDownView::region_for(s, g), 120.0);
  view.draw_world(s, g);
  view.draw_polygon(footprint_at(chair.footprint, T.translation_m.x(), T.translation_m.y(), T.yaw_rad),
                    {90, 140, 220}, {30, 60, 160}, 0.5);
  const Eigen::Vector2d origin = fused.origin_vehicle_m.head<2>();
  for (const int u : {0, fused.width - 1}) {  // the fused view's edges, out to 4 m
    const Eigen::Vector2d far(4.0, fused.y_at(u, 4.0));
    view.draw_path({T * origin, T * (far + origin)}, {150, 150, 220}, 1);
  }
  std::vector<Eigen::Vector2d> run;
  const auto flush = [&] {
    if (run.size() > 1) view.draw_path(run, {245, 140, 0}, 2);
    run.clear();
  };
  for (const ColumnBoundary& b : columns) {
    if (!b.valid) {
      flush();
      continue;
    }
    run.push_back(T * (Eigen::Vector2d(b.x_m, b.y_m) + origin));
  }
  flush();
  for (const DoorCandidate& c : candidates) {
    const bool ok = c.rejection == DoorRejection::kNone;
    const Rgb colour = ok ? Rgb{20, 170, 40} : Rgb{210, 30, 30};
    view.draw_path({T * c.door.left_m, T * c.door.right_m}, colour, 3);
    char label[48];
    std::snprintf(label, sizeof label, "%s %.2f m", rejection_name(c.rejection), c.door.width_m);
    view.draw_marker(T * c.door.centre_m, colour, label);
  }
  char caption[160];
  std::snprintf(caption, sizeof caption, "%s  %.2f m out, door normal %+.0f deg off the heading: %s", s.name.c_str(),
                r.distance_m, r.relative_yaw_rad * 180.0 / std::numbers::pi,
                r.correct ? "found" : (r.detected ? "wrong opening" : "missed"));
  view.caption(caption);
  view.write_png(path + ".png");
  std::vector<Eigen::Vector2d> jambs;
  for (const DoorCandidate& c : candidates) {
    jambs.push_back(c.door.left_m);
    jambs.push_back(c.door.right_m);
  }
  write_fused_image(fused, jambs, path + "_fused.png");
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
  for (std::size_t k = 0; k < params.luts.size() && k < chair.sensors.size(); ++k) {
    if (params.luts[k]) fuse.set_lut(k, &*params.luts[k]);
  }
  const HistogramParams& hp = params.histogram;
  FeatureDetector features;
  const DoorValidationParams& vp = params.validation;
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
                   std::abs(r.relative_yaw_rad) <= DoorValidationParams{}.max_yaw_rad;  // the goal's +-45 deg, whatever the config
      // Visible: each jamb edge, and the wall beside it, seen by some sensor over most of its height.
      if (!g.clear_opening.empty()) {
        const AxisBox2 b = g.clear_opening.bounds();
        r.visible = true;
        for (const double y : {b.min_m.y(), b.max_m.y(), b.min_m.y() - params.wall_beside_m,
                               b.max_m.y() + params.wall_beside_m}) {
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
        for (const auto& c : candidates) {
          char buf[48];
          std::snprintf(buf, sizeof buf, "%s%s %.3f m", r.why.empty() ? "" : ", ", rejection_name(c.rejection),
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
      const bool missed = (positive && r.in_range && r.visible && !r.correct) || (!positive && r.detected) ||
                          (r.correct && (std::abs(r.width_error_m) > params.picture_error_m || r.centre_error_m > params.picture_error_m ||
                                         std::abs(r.yaw_error_rad) > 5.0 * std::numbers::pi / 180.0));
      if (missed && !params.pictures_dir.empty()) {
        // The boundaries the detector that ran found: the feature detector's own column surfaces.
        const std::vector<ColumnBoundary>& drawn = params.detector == Detector::kFeatures ? features.result().columns : columns;
        draw_pose(s, g, chair, T2, fused, drawn, candidates,
                  params.pictures_dir + "/" + s.name + "_" + std::to_string(frame - 1), r);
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
      if (r.correct && std::abs(r.width_error_m) <= kWidthWithin_m) ++s.true_positives_within_width;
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
    << ",\n  \"width_within_m\": " << kWidthWithin_m << ",\n  \"true_positives_within_width\": " << s.true_positives_within_width
    << ",\n  \"recall_within_width\": " << s.recall_within_width()
    << ",\n  \"false_positives\": " << s.false_positives << ",\n  \"negatives\": " << s.negatives
    << ",\n  \"negatives_offered\": " << s.negatives_offered << ",\n  \"median_width_error_m\": " << s.median_width_error_m
    << ",\n  \"median_centre_error_m\": " << s.median_centre_error_m
    << ",\n  \"median_yaw_error_deg\": " << s.median_yaw_error_rad * 180.0 / std::numbers::pi << ",\n  \"results\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    o << "    {\"scenario\": \"" << r.scenario << "\", \"distance_m\": " << r.distance_m << ", \"in_range\": " << (r.in_range ? "true" : "false")
      << ", \"relative_yaw_deg\": " << r.relative_yaw_rad * 180.0 / std::numbers::pi
      << ", \"visible\": " << (r.visible ? "true" : "false") << ", \"expected\": "
      << (r.expected ? "true" : "false") << ", \"detected\": " << (r.detected ? "true" : "false")
      << ", \"correct\": " << (r.correct ? "true" : "false") << ", \"width_error_m\": " << r.width_error_m
      << ", \"centre_error_m\": " << r.centre_error_m << ", \"yaw_error_deg\": "
      << r.yaw_error_rad * 180.0 / std::numbers::pi << ", \"why\": \"" << r.why << "\"}" << (i + 1 < results.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
}

}  // namespace copilot::sim
