#include "stack/core/polygon.h"

#include <gtest/gtest.h>

#include <numbers>

namespace copilot {
namespace {

Polygon2 unit_square() { return Polygon2::rectangle({0.0, 0.0}, {1.0, 1.0}); }

TEST(Polygon2, AreaCentroidBoundsOfRectangle) {
  const Polygon2 r = Polygon2::rectangle({-0.495, -0.305}, {0.495, 0.305});
  EXPECT_NEAR(r.area_m2(), 0.99 * 0.61, 1e-12);
  EXPECT_TRUE(r.centroid_m().isZero(1e-12));
  EXPECT_NEAR(r.bounds().size_m().x(), 0.99, 1e-12);
  EXPECT_TRUE(r.is_convex());
}

TEST(Polygon2, ClockwiseInputIsNormalisedCounterClockwise) {
  const Polygon2 cw({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
  EXPECT_GT(cw.area_m2(), 0.0);
  EXPECT_NEAR(cw.area_m2(), 1.0, 1e-12);
}

TEST(Polygon2, ContainsInsideBoundaryNotOutside) {
  const Polygon2 sq = unit_square();
  EXPECT_TRUE(sq.contains({0.5, 0.5}));
  EXPECT_TRUE(sq.contains({1.0, 0.5}));  // on an edge
  EXPECT_TRUE(sq.contains({0.0, 0.0}));  // a vertex
  EXPECT_FALSE(sq.contains({1.0001, 0.5}));
  EXPECT_FALSE(sq.contains({-0.5, -0.5}));
  // A concave L: the notch is outside.
  const Polygon2 l({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_FALSE(l.is_convex());
  EXPECT_FALSE(l.contains({1.5, 1.5}));
  EXPECT_TRUE(l.contains({0.5, 1.5}));
  EXPECT_NEAR(l.area_m2(), 3.0, 1e-12);
}

TEST(Polygon2, IntersectsOverlapTouchContainmentAndNot) {
  const Polygon2 sq = unit_square();
  EXPECT_TRUE(sq.intersects(Polygon2::rectangle({0.5, 0.5}, {1.5, 1.5})));  // overlap
  EXPECT_TRUE(sq.intersects(Polygon2::rectangle({1.0, 0.2}, {2.0, 0.8})));  // touching edge
  EXPECT_TRUE(sq.intersects(Polygon2::rectangle({0.2, 0.2}, {0.4, 0.4})));  // contained
  EXPECT_TRUE(Polygon2::rectangle({0.2, 0.2}, {0.4, 0.4}).intersects(sq));  // containing
  EXPECT_FALSE(sq.intersects(Polygon2::rectangle({1.01, 0.0}, {2.0, 1.0})));
  // Crossing without any vertex inside the other (a plus sign).
  EXPECT_TRUE(Polygon2::rectangle({-1, -0.1}, {1, 0.1}).intersects(Polygon2::rectangle({-0.1, -1}, {0.1, 1})));
}

TEST(Polygon2, ConvexHullDropsInteriorAndCollinearPoints) {
  std::vector<Eigen::Vector2d> pts = {{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}, {0.5, 1.5}, {0, 1}};
  const Polygon2 hull = Polygon2::convex_hull(pts);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(hull.area_m2(), 4.0, 1e-12);
  EXPECT_TRUE(hull.is_convex());
  EXPECT_TRUE(Polygon2::convex_hull({{0, 0}, {1, 1}, {2, 2}}).empty());  // degenerate
}

TEST(Polygon2, SimplifiedDropsOnlyNearCollinearVertices) {
  const Polygon2 p({{0, 0}, {0.5, 1e-9}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_EQ(p.simplified(1e-6).size(), 4u);
  const Polygon2 q({{0, 0}, {0.5, -0.01}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_EQ(q.simplified(1e-6).size(), 5u);
}

TEST(Polygon2, TransformedPlacesFootprintAtPose) {
  const Polygon2 fp = Polygon2::rectangle({-0.5, -0.3}, {0.5, 0.3});
  const Transform2<frame::Odom, frame::Vehicle> T(2.0, 1.0, std::numbers::pi / 2);
  const Polygon2 placed = fp.transformed(T);
  EXPECT_NEAR(placed.area_m2(), fp.area_m2(), 1e-12);
  const AxisBox2 b = placed.bounds();
  EXPECT_NEAR(b.min_m.x(), 1.7, 1e-12);
  EXPECT_NEAR(b.max_m.y(), 1.5, 1e-12);
  EXPECT_TRUE(placed.contains({2.0, 1.45}));
  EXPECT_FALSE(placed.contains({2.45, 1.0}));
}

TEST(Polygon2, BoundaryDistance) {
  const Polygon2 sq = unit_square();
  EXPECT_NEAR(sq.boundary_distance_m({0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(sq.boundary_distance_m({2.0, 0.5}), 1.0, 1e-12);
  EXPECT_NEAR(sq.boundary_distance_m({2.0, 2.0}), std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace copilot
