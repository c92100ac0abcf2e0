#include "stack/core/polygon.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace copilot {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double signed_area(const std::vector<Eigen::Vector2d>& v) {
  double twice = 0.0;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) {
    const auto& p = v[i];
    const auto& q = v[(i + 1) % n];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice;
}

bool on_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

Polygon2::Polygon2(std::vector<Eigen::Vector2d> vertices_m) : vertices_m_(std::move(vertices_m)) {
  assert(vertices_m_.size() >= 3 && "a polygon needs at least three vertices");
  const double a = signed_area(vertices_m_);
  assert(a != 0.0 && "a polygon needs a non-zero area");
  if (a < 0.0) std::reverse(vertices_m_.begin(), vertices_m_.end());
}

Polygon2 Polygon2::convex_hull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return {};
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper hull
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return {};
  return Polygon2(std::move(hull));
}

Polygon2 Polygon2::rectangle(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m) {
  return Polygon2({min_m, {max_m.x(), min_m.y()}, max_m, {min_m.x(), max_m.y()}});
}

double Polygon2::area_m2() const { return empty() ? 0.0 : signed_area(vertices_m_); }

Eigen::Vector2d Polygon2::centroid_m() const {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  const double a = area_m2();
  if (a == 0.0) return c;
  for (std::size_t i = 0, n = vertices_m_.size(); i < n; ++i) {
    const auto& p = vertices_m_[i];
    const auto& q = vertices_m_[(i + 1) % n];
    c += (p + q) * (p.x() * q.y() - q.x() * p.y());
  }
  return c / (6.0 * a);
}

AxisBox2 Polygon2::bounds() const {
  AxisBox2 b;
  if (empty()) return b;
  b.min_m = b.max_m = vertices_m_.front();
  for (const auto& v : vertices_m_) {
    b.min_m = b.min_m.cwiseMin(v);
    b.max_m = b.max_m.cwiseMax(v);
  }
  return b;
}

bool Polygon2::is_convex() const {
  for (std::size_t i = 0, n = vertices_m_.size(); i < n; ++i) {
    if (cross(vertices_m_[i], vertices_m_[(i + 1) % n], vertices_m_[(i + 2) % n]) < 0.0) return false;
  }
  return !empty();
}

bool Polygon2::contains(const Eigen::Vector2d& p) const {
  bool inside = false;
  for (std::size_t i = 0, n = vertices_m_.size(), j = n - 1; i < n; j = i++) {
    const auto& a = vertices_m_[i];
    const auto& b = vertices_m_[j];
    if (std::abs(cross(a, b, p)) <= 1e-12 && on_segment(a, b, p)) return true;  // on the boundary
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

bool Polygon2::intersects(const Polygon2& other) const {
  if (empty() || other.empty()) return false;
  const AxisBox2 a = bounds();
  const AxisBox2 b = other.bounds();
  if ((a.max_m.array() < b.min_m.array()).any() || (b.max_m.array() < a.min_m.array()).any()) return false;
  const auto& u = vertices_m_;
  const auto& w = other.vertices_m_;
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (std::size_t j = 0; j < w.size(); ++j) {
      if (segments_intersect(u[i], u[(i + 1) % u.size()], w[j], w[(j + 1) % w.size()])) return true;
    }
  }
  return contains(w.front()) || other.contains(u.front());
}

Polygon2 Polygon2::simplified(double tolerance_m) const {
  std::vector<Eigen::Vector2d> v = vertices_m_;
  for (bool changed = true; changed && v.size() > 3;) {
    changed = false;
    for (std::size_t i = 0; i < v.size() && v.size() > 3; ++i) {
      const auto& prev = v[(i + v.size() - 1) % v.size()];
      const auto& next = v[(i + 1) % v.size()];
      if (point_segment_distance(v[i], prev, next) <= tolerance_m) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      }
    }
  }
  Polygon2 out;
  out.vertices_m_ = std::move(v);
  return out;
}

double Polygon2::boundary_distance_m(const Eigen::Vector2d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, n = vertices_m_.size(); i < n; ++i) {
    d = std::min(d, point_segment_distance(p, vertices_m_[i], vertices_m_[(i + 1) % n]));
  }
  return d;
}

bool segments_intersect(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                        const Eigen::Vector2d& b1) {
  const double d1 = cross(b0, b1, a0);
  const double d2 = cross(b0, b1, a1);
  const double d3 = cross(a0, a1, b0);
  const double d4 = cross(a0, a1, b1);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && on_segment(b0, b1, a0)) || (d2 == 0 && on_segment(b0, b1, a1)) ||
         (d3 == 0 && on_segment(a0, a1, b0)) || (d4 == 0 && on_segment(a0, a1, b1));
}

}  // namespace copilot
