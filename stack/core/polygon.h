#pragma once
// A simple planar polygon (the chair footprint, a door's clear opening, an
// obstacle outline). Vertices are in counter-clockwise order once normalised.

#include <Eigen/Core>

#include <vector>

#include "stack/core/pose.h"

namespace copilot {

struct AxisBox2 {
  Eigen::Vector2d min_m{Eigen::Vector2d::Zero()};
  Eigen::Vector2d max_m{Eigen::Vector2d::Zero()};
  Eigen::Vector2d size_m() const { return max_m - min_m; }
};

class Polygon2 {
 public:
  Polygon2() = default;
  // Takes the vertices in either winding; stores them counter-clockwise.
  // Asserts at least three vertices and a non-zero area.
  explicit Polygon2(std::vector<Eigen::Vector2d> vertices_m);

  // The convex hull of a point set (Andrew's monotone chain); collinear points dropped.
  static Polygon2 convex_hull(std::vector<Eigen::Vector2d> points_m);
  // An axis-aligned rectangle.
  static Polygon2 rectangle(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m);

  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_m_; }
  std::size_t size() const { return vertices_m_.size(); }
  bool empty() const { return vertices_m_.empty(); }

  double area_m2() const;
  Eigen::Vector2d centroid_m() const;
  AxisBox2 bounds() const;
  bool is_convex() const;

  // True if p lies inside or on the boundary.
  bool contains(const Eigen::Vector2d& p_m) const;
  // True if the two polygons overlap or touch (boundary intersection or containment).
  bool intersects(const Polygon2& other) const;
  // Distance from p to the boundary; 0 on it (positive inside and outside).
  double boundary_distance_m(const Eigen::Vector2d& p_m) const;

  // The same outline without vertices that lie within tolerance_m of the
  // segment joining their neighbours (e.g. a sampled circle's straight runs).
  Polygon2 simplified(double tolerance_m) const;

  // Every vertex mapped by T (e.g. the footprint placed at a pose).
  template <class To, class From>
  Polygon2 transformed(const Transform2<To, From>& t) const {
    Polygon2 out;
    out.vertices_m_.reserve(vertices_m_.size());
    for (const auto& v : vertices_m_) out.vertices_m_.push_back(t * v);
    return out;
  }

 private:
  std::vector<Eigen::Vector2d> vertices_m_;
};

// True if segments [a0, a1] and [b0, b1] intersect or touch.
bool segments_intersect(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                        const Eigen::Vector2d& b1);

}  // namespace copilot
