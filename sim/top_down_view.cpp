#include "sim/top_down_view.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace copilot::sim {

struct TopDownView::Canvas {
  cv::Mat image;
  AxisBox2 region;
  double scale{80.0};
  int caption_rows{0};

  cv::Point px(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::lround((region.max_m.y() - p.y()) * scale)),
            static_cast<int>(std::lround((region.max_m.x() - p.x()) * scale))};
  }
};

namespace {

cv::Scalar bgr(Rgb c) { return {static_cast<double>(c.b), static_cast<double>(c.g), static_cast<double>(c.r)}; }

Rgb material_colour(worlds::Material m) {
  switch (m) {
    case worlds::Material::kMatte: return {150, 150, 150};
    case worlds::Material::kDark: return {45, 45, 50};
    case worlds::Material::kSpecular: return {170, 185, 210};
    case worlds::Material::kGlass: return {90, 200, 230};
  }
  return {150, 150, 150};
}

}  // namespace

TopDownView::TopDownView(const AxisBox2& region, double px_per_m) : canvas_(std::make_unique<Canvas>()) {
  Canvas& c = *canvas_;
  c.region = region;
  c.region.min_m -= Eigen::Vector2d(0.3, 0.3);
  c.region.max_m += Eigen::Vector2d(0.3, 0.3);
  c.scale = px_per_m;
  // Wide enough for the captions.
  const double min_width_m = 720.0 / px_per_m;
  const double grow = 0.5 * std::max(0.0, min_width_m - c.region.size_m().y());
  c.region.min_m.y() -= grow;
  c.region.max_m.y() += grow;
  const Eigen::Vector2d size = c.region.size_m() * px_per_m;
  c.image = cv::Mat(static_cast<int>(std::ceil(size.x())) + 80, static_cast<int>(std::ceil(size.y())),
                    CV_8UC3, cv::Scalar(255, 255, 255));
  // 1 m grid.
  for (double x = std::ceil(c.region.min_m.x()); x <= c.region.max_m.x(); x += 1.0) {
    cv::line(c.image, c.px({x, c.region.min_m.y()}), c.px({x, c.region.max_m.y()}), cv::Scalar(235, 235, 235), 1);
  }
  for (double y = std::ceil(c.region.min_m.y()); y <= c.region.max_m.y(); y += 1.0) {
    cv::line(c.image, c.px({c.region.min_m.x(), y}), c.px({c.region.max_m.x(), y}), cv::Scalar(235, 235, 235), 1);
  }
}

TopDownView::~TopDownView() = default;

AxisBox2 TopDownView::region_for(const worlds::Scenario& s, const worlds::WorldGeometry& g) {
  AxisBox2 r = g.bounds;
  const auto grow = [&](const Eigen::Vector2d& p, double m) {
    r.min_m = r.min_m.cwiseMin(p - Eigen::Vector2d(m, m));
    r.max_m = r.max_m.cwiseMax(p + Eigen::Vector2d(m, m));
  };
  grow({s.chair.x_m, s.chair.y_m}, 0.8);
  for (const auto& p : s.pedestrians) {
    for (const auto& w : p.path_m) grow(w, p.radius_m);
  }
  // Keep the picture about the approach: at most 6 m either side and 7 m deep.
  r.min_m = r.min_m.cwiseMax(Eigen::Vector2d(s.chair.x_m - 2.0, -6.0));
  r.max_m = r.max_m.cwiseMin(Eigen::Vector2d(7.0, 6.0));
  return r;
}

void TopDownView::draw_polygon(const Polygon2& p, Rgb fill, Rgb edge, double alpha) {
  if (p.empty()) return;
  Canvas& c = *canvas_;
  std::vector<cv::Point> pts;
  for (const auto& v : p.vertices()) pts.push_back(c.px(v));
  if (alpha >= 1.0) {
    cv::fillPoly(c.image, std::vector<std::vector<cv::Point>>{pts}, bgr(fill), cv::LINE_AA);
  } else {
    cv::Mat overlay = c.image.clone();
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{pts}, bgr(fill), cv::LINE_AA);
    cv::addWeighted(overlay, alpha, c.image, 1.0 - alpha, 0.0, c.image);
  }
  cv::polylines(c.image, std::vector<std::vector<cv::Point>>{pts}, true, bgr(edge), 1, cv::LINE_AA);
}

void TopDownView::draw_path(const std::vector<Eigen::Vector2d>& path, Rgb colour, int thickness) {
  Canvas& c = *canvas_;
  for (std::size_t i = 1; i < path.size(); ++i) {
    cv::line(c.image, c.px(path[i - 1]), c.px(path[i]), bgr(colour), thickness, cv::LINE_AA);
  }
}

void TopDownView::draw_marker(const Eigen::Vector2d& p, Rgb colour, const std::string& label) {
  Canvas& c = *canvas_;
  cv::circle(c.image, c.px(p), 5, bgr(colour), -1, cv::LINE_AA);
  if (!label.empty()) {
    cv::putText(c.image, label, c.px(p) + cv::Point(7, -7), cv::FONT_HERSHEY_SIMPLEX, 0.45, bgr(colour), 1, cv::LINE_AA);
  }
}

void TopDownView::draw_arrow(const Eigen::Vector2d& from, const Eigen::Vector2d& to, Rgb colour) {
  Canvas& c = *canvas_;
  cv::arrowedLine(c.image, c.px(from), c.px(to), bgr(colour), 2, cv::LINE_AA, 0, 0.25);
}

void TopDownView::draw_world(const worlds::Scenario& s, const worlds::WorldGeometry& g) {
  // Tall parts over low ones, so table tops and walls read correctly from above.
  std::vector<const worlds::Part*> parts;
  for (const auto& p : g.parts) {
    if (!p.is_floor) parts.push_back(&p);
  }
  std::stable_sort(parts.begin(), parts.end(),
                   [](const worlds::Part* a, const worlds::Part* b) { return a->top_z_m() < b->top_z_m(); });
  for (const auto* p : parts) {
    const Rgb col = material_colour(p->material);
    const bool overhead = p->bottom_z_m() > 1.0;  // a header: draw it faintly, the opening stays visible
    draw_polygon(p->footprint(), col, {60, 60, 60}, p->material == worlds::Material::kGlass ? 0.5 : (overhead ? 0.25 : 1.0));
  }
  if (!g.clear_opening.empty()) draw_polygon(g.clear_opening, {60, 200, 90}, {30, 140, 60}, 0.45);
  for (std::size_t i = 0; i < s.pedestrians.size(); ++i) {
    const auto& p = s.pedestrians[i];
    draw_path(p.path_m, {200, 60, 200}, 1);
    draw_marker(p.path_m.front(), {200, 60, 200}, "pedestrian " + std::to_string(i) + " @" +
                                                      std::to_string(static_cast<int>(p.start_time_s)) + "s");
  }
  char text[200];
  std::snprintf(text, sizeof text, "%s  layout %s  clear width %.3f m  door %s", s.name.empty() ? "scenario" : s.name.c_str(),
                worlds::name(s.layout), s.clear_width_m(), worlds::name(s.door.type));
  caption(text);
}

void TopDownView::caption(const std::string& text) {
  Canvas& c = *canvas_;
  const int y = c.image.rows - 62 + 18 * c.caption_rows++;
  cv::putText(c.image, text, {8, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
}

void TopDownView::write_png(const std::string& path) const {
  bool ok = false;
  try {
    ok = cv::imwrite(path, canvas_->image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write the picture: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the picture");
}

Polygon2 footprint_at(const Polygon2& footprint, double x_m, double y_m, double yaw_rad) {
  return footprint.transformed(Transform2<frame::World, frame::Vehicle>(x_m, y_m, yaw_rad));
}

void write_fused_image(const FusedDepth& d, const std::vector<Eigen::Vector2d>& jambs_vehicle, const std::string& path) {
  if (d.width <= 0) return;
  cv::Mat grey(d.height, d.width, CV_8U, cv::Scalar(0));
  for (int v = 0; v < d.height; ++v) {
    for (int u = 0; u < d.width; ++u) {
      const float x = d.at(u, v);
      if (x > 0.0f) grey.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::clamp(255.0f - 50.0f * x, 1.0f, 255.0f));
    }
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_JET);
  colour.setTo(cv::Scalar(0, 0, 0), grey == 0);
  for (const Eigen::Vector2d& j : jambs_vehicle) {
    const Eigen::Vector2d pF = j - d.origin_vehicle_m.head<2>();
    if (pF.x() <= 0.0) continue;
    const double u = d.column_of(pF.x(), pF.y());
    if (u >= 0 && u < d.width) {
      cv::line(colour, {static_cast<int>(u), 0}, {static_cast<int>(u), d.height - 1}, cv::Scalar(255, 255, 255), 2);
    }
  }
  cv::resize(colour, colour, {}, 2.0, 2.0, cv::INTER_NEAREST);
  if (!cv::imwrite(path, colour)) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace copilot::sim
