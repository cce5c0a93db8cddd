#include "core/laser_scan.h"

#include <gtest/gtest.h>

namespace doornav {
namespace {

LaserScan ThreeBeams() {
  LaserScan s;
  s.angle_min_rad = -M_PI / 2;
  s.angle_increment_rad = M_PI / 2;
  s.range_min_m = 0.05;
  s.range_max_m = 10.0;
  s.ranges_m = {1.0f, 2.0f, 3.0f};
  return s;
}

TEST(LaserScanTest, EndpointsInGivenFrame) {
  const LaserScan s = ThreeBeams();
  const Pose2 map_T_laser(1.0, 0.0, M_PI / 2);
  const Vec2 right = s.Endpoint(0, map_T_laser);  // beam at -90 deg in the laser frame
  EXPECT_NEAR(right.x(), 2.0, 1e-6);
  EXPECT_NEAR(right.y(), 0.0, 1e-6);
  const Vec2 ahead = s.Endpoint(1, map_T_laser);
  EXPECT_NEAR(ahead.x(), 1.0, 1e-6);
  EXPECT_NEAR(ahead.y(), 2.0, 1e-6);
}

TEST(LaserScanTest, InvalidReadingsAreFlaggedAndSkipped) {
  LaserScan s = ThreeBeams();
  s.ranges_m = {NAN, INFINITY, -1.0f, 0.0f, 0.01f, 10.0f, 12.0f, 5.0f};
  const bool expected_valid[] = {false, false, false, false, false, false, false, true};
  const bool expected_max[] = {false, false, false, false, false, true, true, false};
  for (int i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.IsValid(i), expected_valid[i]) << i;
    EXPECT_EQ(s.IsMaxRange(i), expected_max[i]) << i;
  }
  std::vector<Vec2> points;
  s.ValidEndpoints(Pose2(), &points);
  EXPECT_EQ(points.size(), 1u);
}

}  // namespace
}  // namespace doornav
