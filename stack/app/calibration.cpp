#include "stack/app/calibration.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>

#include "stack/core/yaml_params.h"
#include "stack/io/depth_png.h"

namespace copilot {

void load(ParamReader& r, CaptureEntry& c) {
  r.field("file", c.file, Presence::kRequired);
  r.field("distance_m", c.distance_m, Presence::kRequired);
  r.field("tilt_deg", c.tilt_deg);
  r.field("frame", c.frame);
  r.ensure(c.distance_m > 0.2 && c.distance_m < 10.0, "distance_m", "must be in (0.2, 10) m");
}

void load(ParamReader& r, CaptureSet& s) {
  r.field("sensor", s.sensor, Presence::kRequired);
  r.field("serial", s.serial);
  r.field("preset", s.preset);
  r.field("width_px", s.width_px, Presence::kRequired);
  r.field("height_px", s.height_px, Presence::kRequired);
  r.list("captures", s.captures, Presence::kRequired);
  r.ensure(!s.captures.empty(), "captures", "must list at least one capture");
}

CaptureSet load_capture_set(const std::string& dir) {
  CaptureSet s = load_params_file<CaptureSet>(dir + "/captures.yaml");
  s.dir = dir;
  return s;
}

std::vector<WallCapture> wall_captures(std::vector<DepthImage> frames, const std::vector<CaptureEntry>& entries,
                                       const DepthIntrinsics& in, const WallPlaneParams& plane, const std::string& where) {
  if (frames.size() != entries.size()) {
    throw std::invalid_argument(where + ": " + std::to_string(frames.size()) + " frames for " +
                                std::to_string(entries.size()) + " capture entries");
  }
  std::vector<WallCapture> out;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    WallCapture w;
    w.depth = std::move(frames[k]);
    const std::string name = where + "/" + entries[k].file;
    if (w.depth.width != in.width_px || w.depth.height != in.height_px) {
      throw std::runtime_error(name + ": " + std::to_string(w.depth.width) + "x" + std::to_string(w.depth.height) +
                               ", the sensor is " + std::to_string(in.width_px) + "x" + std::to_string(in.height_px));
    }
    try {
      w.normal = fit_wall_plane(w.depth, in, plane).normal;  // the orientation by RANSAC ...
    } catch (const PlaneNotFound& e) {
      throw std::runtime_error(name + ": " + e.what());
    }
    w.offset_m = entries[k].distance_m;  // ... the offset from the tape measure
    out.push_back(std::move(w));
  }
  // The frames of one wall position (same distance and tilt) share its plane: their mean
  // orientation, which averages the per-frame noise out of the fitted normal.
  std::map<std::pair<long, long>, Eigen::Vector3d> mean_normal;
  const auto key = [](const CaptureEntry& c) {
    return std::pair{std::lround(1000.0 * c.distance_m), std::lround(100.0 * c.tilt_deg)};
  };
  for (std::size_t k = 0; k < out.size(); ++k) {
    auto [it, fresh] = mean_normal.try_emplace(key(entries[k]), Eigen::Vector3d::Zero());
    it->second += out[k].normal;
  }
  for (std::size_t k = 0; k < out.size(); ++k) out[k].normal = mean_normal.at(key(entries[k])).normalized();
  return out;
}

std::vector<WallCapture> read_wall_captures(const CaptureSet& set, const DepthIntrinsics& in, const WallPlaneParams& plane) {
  std::vector<DepthImage> frames;
  for (const auto& c : set.captures) frames.push_back(read_depth_png(set.dir + "/" + c.file));
  return wall_captures(std::move(frames), set.captures, in, plane, set.dir);
}

std::vector<DepthErrorRow> depth_errors(const std::vector<WallCapture>& captures, const DepthIntrinsics& in,
                                        const DepthLut* lut) {
  std::map<long, std::vector<const WallCapture*>> by_distance;  // keyed in mm
  for (const auto& c : captures) by_distance[std::lround(1000.0 * c.offset_m)].push_back(&c);
  std::vector<DepthErrorRow> rows;
  for (const auto& [mm, group] : by_distance) {
    double err = 0.0, spread = 0.0;
    int n = 0;
    for (int v = 20; v < in.height_px - 20; v += 3) {
      for (int u = 20; u < in.width_px - 20; u += 3) {
        const auto i = static_cast<std::size_t>(v * in.width_px + u);
        double s1 = 0, s2 = 0;
        int k = 0;
        for (const WallCapture* c : group) {
          if (!c->depth.mm[i]) continue;
          double z = 1e-3 * c->depth.mm[i];
          if (lut) z *= lut->scale(i, z);
          s1 += z;
          s2 += z * z;
          ++k;
        }
        if (k == 0) continue;
        const WallCapture& c0 = *group.front();
        err += std::abs(s1 / k - c0.offset_m / c0.normal.dot(in.unproject(u, v)));
        if (k > 1) spread += std::sqrt(std::max(0.0, (s2 - s1 * s1 / k) / (k - 1)));
        ++n;
      }
    }
    if (n == 0) continue;
    rows.push_back({1e-3 * static_cast<double>(mm), err / n, spread / n, static_cast<int>(group.size())});
  }
  return rows;
}

AlignReading align_reading(const DepthImage& depth, const DepthIntrinsics& in, double tolerance_deg,
                           const WallPlaneParams& plane) {
  AlignReading r;
  try {
    r.plane = fit_wall_plane(depth, in, plane);
  } catch (const PlaneNotFound& e) {
    r.error = e.what();
    return r;
  }
  r.found = true;
  const Eigen::Vector3d& n = r.plane.normal;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  r.angle_deg = optical_axis_angle_rad(r.plane) * kDeg;
  r.turn_right_deg = std::atan2(n.x(), n.z()) * kDeg;
  r.tilt_down_deg = std::atan2(n.y(), n.z()) * kDeg;
  r.aligned = r.angle_deg <= tolerance_deg;
  return r;
}

std::string format_align_line(const AlignReading& r) {
  char line[200];
  if (!r.found) {
    std::snprintf(line, sizeof line, "no wall  (%s)", r.error.c_str());
  } else if (r.aligned) {
    std::snprintf(line, sizeof line, "angle %.2f deg  ALIGNED  (wall %.3f m, %.0f %% inliers)", r.angle_deg,
                  r.plane.offset_m, 100.0 * r.plane.inlier_fraction);
  } else {
    std::snprintf(line, sizeof line, "angle %.2f deg  turn %s %.2f deg, tilt %s %.2f deg  (wall %.3f m, %.0f %% inliers)",
                  r.angle_deg, r.turn_right_deg >= 0.0 ? "right" : "left", std::abs(r.turn_right_deg),
                  r.tilt_down_deg >= 0.0 ? "down" : "up", std::abs(r.tilt_down_deg), r.plane.offset_m,
                  100.0 * r.plane.inlier_fraction);
  }
  return line;
}

void draw_calibration_report(const std::vector<DepthErrorRow>& before, const std::vector<DepthErrorRow>& after,
                             const std::string& title, const std::string& path) {
  const int W = 900, H = 420, panel_w = 400, panel_h = 300, top = 60, left0 = 60;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {20, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  double max_d = 0.0;
  for (const auto& r : before) max_d = std::max(max_d, r.distance_m);
  max_d = std::ceil(max_d + 0.25);
  for (int panel = 0; panel < 2; ++panel) {
    const int x0 = left0 + panel * (panel_w + 60);
    double max_y = 1e-3;
    for (const auto* rows : {&before, &after}) {
      for (const auto& r : *rows) max_y = std::max(max_y, panel == 0 ? r.mean_abs_error_m : r.std_m);
    }
    max_y *= 1.15;
    const auto pt = [&](double d, double y) {
      return cv::Point(x0 + static_cast<int>(panel_w * d / max_d), top + panel_h - static_cast<int>(panel_h * y / max_y));
    };
    cv::rectangle(img, {x0, top}, {x0 + panel_w, top + panel_h}, cv::Scalar(180, 180, 180));
    for (double d = 0.5; d < max_d; d += 0.5) {
      char lbl[16];
      std::snprintf(lbl, sizeof lbl, "%.1f", d);
      cv::putText(img, lbl, pt(d, 0) + cv::Point(-10, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(60, 60, 60), 1);
    }
    for (int k = 1; k <= 4; ++k) {
      char lbl[16];
      std::snprintf(lbl, sizeof lbl, "%.0f", 1000.0 * max_y * k / 4);
      cv::putText(img, lbl, pt(0, max_y * k / 4) + cv::Point(-35, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(60, 60, 60), 1);
    }
    cv::putText(img, panel == 0 ? "mean |depth error| (mm) vs depth (m)" : "std. deviation (mm) vs depth (m)",
                {x0, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    for (int s = 0; s < 2; ++s) {
      const auto& rows = s == 0 ? before : after;
      const cv::Scalar colour = s == 0 ? cv::Scalar(40, 40, 220) : cv::Scalar(40, 160, 40);
      std::vector<cv::Point> line;
      for (const auto& r : rows) line.push_back(pt(r.distance_m, panel == 0 ? r.mean_abs_error_m : r.std_m));
      cv::polylines(img, line, false, colour, 2, cv::LINE_AA);
      for (const auto& p : line) cv::circle(img, p, 3, colour, -1, cv::LINE_AA);
    }
  }
  cv::putText(img, "red: raw   green: LUT-corrected", {left0, H - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write the report");
}

}  // namespace copilot
