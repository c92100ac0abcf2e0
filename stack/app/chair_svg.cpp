#include "stack/app/chair_svg.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace copilot {
namespace {

// Drawing frame: vehicle x up the page, y to the left; 1 m = 200 px.
constexpr double kScale = 200.0;
constexpr double kOriginX = 450.0;  // page x of the vehicle origin
constexpr double kOriginY = 820.0;  // page y of the vehicle origin

std::string pt(const Eigen::Vector2d& p_vehicle) {
  char b[48];
  std::snprintf(b, sizeof b, "%.1f,%.1f", kOriginX - kScale * p_vehicle.y(), kOriginY - kScale * p_vehicle.x());
  return b;
}

}  // namespace

std::string chair_svg(const ChairModel& m, double door_distance_m) {
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='900' height='960' viewBox='0 0 900 960' "
       "font-family='sans-serif' font-size='14'>\n<rect width='900' height='960' fill='white'/>\n";
  // Grid every 0.5 m.
  for (int i = -4; i <= 4; ++i) {
    const double y = 0.5 * i;
    s << "<line x1='" << kOriginX - kScale * y << "' y1='40' x2='" << kOriginX - kScale * y
      << "' y2='940' stroke='#eee'/>\n";
  }
  for (int i = -1; i <= 8; ++i) {
    const double x = 0.5 * i;
    s << "<line x1='40' y1='" << kOriginY - kScale * x << "' x2='860' y2='" << kOriginY - kScale * x
      << "' stroke='#eee'/>\n";
  }
  // Reference doorway: 82 cm clear opening in a wall at door_distance_m.
  const double half = 0.41;
  for (double side : {-1.0, 1.0}) {
    s << "<polyline fill='#bbb' stroke='#666' points='" << pt({door_distance_m, side * half}) << " "
      << pt({door_distance_m, side * 2.0}) << " " << pt({door_distance_m + 0.12, side * 2.0}) << " "
      << pt({door_distance_m + 0.12, side * half}) << "'/>\n";
  }
  s << "<text x='" << kOriginX + 6 << "' y='" << kOriginY - kScale * door_distance_m - 20
    << "' text-anchor='middle' fill='#444'>82 cm door</text>\n";
  // Sensor horizontal fields of view (in the ground plane), to 3.5 m.
  for (const auto& sensor : m.sensors) {
    const Eigen::Vector2d o = sensor.T_vehicle_sensor.translation().head<2>();
    const auto& in = sensor.intrinsics;
    s << "<polygon fill='rgba(30,120,220,0.10)' stroke='rgba(30,120,220,0.6)' points='" << pt(o);
    // Horizontal extent: the image axis that stays horizontal after the roll.
    const Eigen::Vector3d ax = sensor.T_vehicle_sensor.rotate(Eigen::Vector3d::UnitX());
    const bool rows_vertical = std::abs(ax.z()) > 0.7;  // portrait: u runs up/down
    const int n = 24;
    const double half_fov = std::atan(rows_vertical ? 0.5 * in.height_px / in.fy_px : 0.5 * in.width_px / in.fx_px);
    const Eigen::Vector3d axis = sensor.T_vehicle_sensor.rotate(Eigen::Vector3d::UnitZ());
    const double yaw = std::atan2(axis.y(), axis.x());
    for (int i = 0; i <= n; ++i) {
      const double a = yaw - half_fov + 2.0 * half_fov * i / n;
      s << " " << pt(o + 3.5 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    s << "'/>\n";
    char label[96];
    std::snprintf(label, sizeof label, "%s (%.0f&#176; wide)", sensor.link.c_str(), 2.0 * half_fov * 180.0 / std::numbers::pi);
    const Eigen::Vector2d tip = o + 3.6 * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    s << "<text x='" << kOriginX - kScale * tip.y() << "' y='" << kOriginY - kScale * tip.x()
      << "' text-anchor='middle' fill='#1e78dc'>" << label << "</text>\n";
  }
  // Footprint, wheels, casters, origin.
  s << "<polygon fill='rgba(255,160,0,0.35)' stroke='#c60' stroke-width='2' points='";
  for (const auto& v : m.footprint.vertices()) s << pt(v) << " ";
  s << "'/>\n";
  for (const auto* w : {&m.left_wheel, &m.right_wheel}) {
    const Eigen::Vector2d c = w->center_m.head<2>();
    s << "<polygon fill='#222' points='" << pt(c + Eigen::Vector2d(-w->radius_m, -0.5 * w->width_m)) << " "
      << pt(c + Eigen::Vector2d(w->radius_m, -0.5 * w->width_m)) << " "
      << pt(c + Eigen::Vector2d(w->radius_m, 0.5 * w->width_m)) << " "
      << pt(c + Eigen::Vector2d(-w->radius_m, 0.5 * w->width_m)) << "'/>\n";
  }
  for (const auto& c : m.casters) {
    s << "<circle r='4' fill='#555' cx='" << kOriginX - kScale * c.swivel_m.y() << "' cy='"
      << kOriginY - kScale * c.swivel_m.x() << "'/>\n";
    s << "<line stroke='#555' stroke-width='6' x1='" << kOriginX - kScale * c.wheel_center_m.y() << "' y1='"
      << kOriginY - kScale * (c.wheel_center_m.x() - c.wheel_radius_m) << "' x2='"
      << kOriginX - kScale * c.wheel_center_m.y() << "' y2='"
      << kOriginY - kScale * (c.wheel_center_m.x() + c.wheel_radius_m) << "'/>\n";
  }
  s << "<circle r='5' fill='red' cx='" << kOriginX << "' cy='" << kOriginY << "'/>\n";
  const AxisBox2 b = m.footprint.bounds();
  char caption[200];
  std::snprintf(caption, sizeof caption, "%s: %.2f m x %.2f m footprint, wheels %.2f m apart (r %.3f m); grid 0.5 m",
                m.name.c_str(), b.size_m().x(), b.size_m().y(), m.wheel_separation_m, m.wheel_radius_m);
  s << "<text x='450' y='950' text-anchor='middle'>" << caption << "</text>\n</svg>\n";
  return s.str();
}

}  // namespace copilot
