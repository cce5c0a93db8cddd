#include "core/line_extraction.h"

#include <gtest/gtest.h>

#include <cmath>

namespace doornav {
namespace {

// 181 beams over 180 deg, 1 deg apart; a wall 2 m ahead (x = 2 in the laser
// frame) for beams 45-135 (-45 to 45 deg), nothing elsewhere.
LaserScan WallAhead() {
  LaserScan s;
  s.angle_min_rad = -M_PI / 2;
  s.angle_increment_rad = M_PI / 180;
  s.range_max_m = 30.0;
  s.ranges_m.assign(181, 30.0f);
  for (int b = 45; b <= 135; ++b) s.ranges_m[b] = static_cast<float>(2.0 / std::cos(s.BeamAngle(b)));
  return s;
}

TEST(LineExtractorTest, ASegmentKnowsTheBeamsOfItsEnds) {
  LineExtractor extractor;
  std::vector<ScanSegment> segments;
  extractor.Extract(WallAhead(), &segments);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].first_beam, 45);
  EXPECT_EQ(segments[0].last_beam, 135);
  EXPECT_EQ(segments[0].points, 91);
  EXPECT_NEAR(segments[0].a.x(), 2.0, 1e-6);
  EXPECT_NEAR(segments[0].a.y(), -2.0, 1e-6);
  EXPECT_NEAR(segments[0].length(), 4.0, 1e-6);
}

TEST(LineExtractorTest, MissingBeamsSplitTheWallAndEachPieceKeepsItsBeams) {
  LaserScan s = WallAhead();
  for (int b = 89; b <= 91; ++b) s.ranges_m[b] = 30.0f;  // three max-range beams: a gap in the run
  LineExtractor extractor;
  std::vector<ScanSegment> segments;
  extractor.Extract(s, &segments);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].first_beam, 45);
  EXPECT_EQ(segments[0].last_beam, 88);
  EXPECT_EQ(segments[1].first_beam, 92);
  EXPECT_EQ(segments[1].last_beam, 135);
}

}  // namespace
}  // namespace doornav
