#include "core/geometry.h"

#include <gtest/gtest.h>

namespace doornav {
namespace {

TEST(GeometryTest, PointSegmentDistanceInsideAndBeyondEnds) {
  const Segment s{{0, 0}, {2, 0}};
  EXPECT_DOUBLE_EQ(PointSegmentDistance({1, 1}, s), 1.0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({3, 0}, s), 1.0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({-3, 4}, s), 5.0);
  EXPECT_DOUBLE_EQ(PointLineDistance({-3, 4}, s), 4.0);
  const Segment degenerate{{1, 1}, {1, 1}};
  EXPECT_DOUBLE_EQ(PointSegmentDistance({4, 5}, degenerate), 5.0);
}

TEST(GeometryTest, SegmentIntersection) {
  const auto p = SegmentIntersection({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 1.0, 1e-12);
  EXPECT_NEAR(p->y(), 1.0, 1e-12);
  EXPECT_FALSE(SegmentIntersection({{0, 0}, {1, 0}}, {{2, -1}, {2, 1}}));
  EXPECT_FALSE(SegmentIntersection({{0, 0}, {1, 0}}, {{0, 1}, {1, 1}}));  // parallel
  // Touching at an end point counts.
  EXPECT_TRUE(SegmentIntersection({{0, 0}, {1, 0}}, {{1, 0}, {1, 1}}));
}

TEST(GeometryTest, RaySegmentIntersection) {
  const Segment wall{{5, -1}, {5, 1}};
  const auto t = RaySegmentIntersection({0, 0}, {1, 0}, wall);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 5.0, 1e-12);
  EXPECT_FALSE(RaySegmentIntersection({0, 0}, {-1, 0}, wall));  // behind
  EXPECT_FALSE(RaySegmentIntersection({0, 2}, {1, 0}, wall));   // passes above
  const double d = std::sqrt(0.5);
  const auto t2 = RaySegmentIntersection({0, 0}, {d, d}, {{0, 2}, {2, 0}});
  ASSERT_TRUE(t2);
  EXPECT_NEAR(*t2, std::sqrt(2.0), 1e-12);
}

TEST(GeometryTest, RayCircleIntersection) {
  const auto t = RayCircleIntersection({0, 0}, {1, 0}, {3, 0}, 0.5);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.5, 1e-12);
  EXPECT_FALSE(RayCircleIntersection({0, 0}, {0, 1}, {3, 0}, 0.5));
  EXPECT_FALSE(RayCircleIntersection({0, 0}, {-1, 0}, {3, 0}, 0.5));
  EXPECT_DOUBLE_EQ(*RayCircleIntersection({3, 0}, {1, 0}, {3, 0}, 0.5), 0.0);
}

}  // namespace
}  // namespace doornav
