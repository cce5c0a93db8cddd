#include "sim/laser_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace doornav::sim {
namespace {

// A 10 m x 4 m room at 0.05 m: walls along the border, free inside.
OccupancyGrid Room() {
  OccupancyGrid g(200, 80, 0.05, Pose2(0.0, 0.0, 0.0));
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const bool wall = x < 2 || y < 2 || x >= g.width() - 2 || y >= g.height() - 2;
      g.SetState({x, y}, wall ? CellState::kOccupied : CellState::kFree);
    }
  }
  return g;
}

Vec2 Dir(double a) { return {std::cos(a), std::sin(a)}; }

TEST(LaserSimTest, GridRangesMatchWallGeometry) {
  const OccupancyGrid g = Room();
  const LaserSimulator sim(g);
  const Vec2 o(3.0, 1.7);
  // East wall face at x = 9.9, west at x = 0.1, north at y = 3.9, south at 0.1.
  EXPECT_NEAR(sim.CastGrid(o, Dir(0.0), 30.0), 6.9, 1e-6);
  EXPECT_NEAR(sim.CastGrid(o, Dir(M_PI), 30.0), 2.9, 1e-6);
  EXPECT_NEAR(sim.CastGrid(o, Dir(M_PI / 2), 30.0), 2.2, 1e-6);
  EXPECT_NEAR(sim.CastGrid(o, Dir(-M_PI / 2), 30.0), 1.6, 1e-6);
  // Oblique beams hit the north wall at (3 + 2.2 / tan a, 3.9).
  for (double a : {0.3, 0.7, 1.1, 2.0, 2.9}) {
    const double expected = 2.2 / std::sin(a);
    const double x_hit = o.x() + expected * std::cos(a);
    if (x_hit < 0.1 || x_hit > 9.9) continue;
    EXPECT_NEAR(sim.CastGrid(o, Dir(a), 30.0), expected, 1e-6) << a;
  }
  // Out of range: nothing within 1 m.
  EXPECT_TRUE(std::isinf(sim.CastGrid(o, Dir(0.0), 1.0)));
  // From outside the grid the ray enters it and hits the west wall's outer face.
  EXPECT_NEAR(sim.CastGrid(Vec2(-2.0, 2.0), Dir(0.0), 30.0), 2.0, 1e-6);
  // From inside a wall: zero.
  EXPECT_DOUBLE_EQ(sim.CastGrid(Vec2(0.05, 2.0), Dir(0.0), 30.0), 0.0);
}

TEST(LaserSimTest, DoorLeafAndPersonRangesMatchGeometry) {
  const OccupancyGrid g = Room();
  const LaserSimulator sim(g);
  DynamicObstacles obstacles;
  // A 0.9 m leaf hinged at (6, 0.1) standing at 90 deg: its west face is x = 5.98.
  obstacles.leaves.push_back({{6.0, 0.1}, {6.0, 1.0}});
  const Vec2 o(3.0, 0.5);
  EXPECT_NEAR(sim.Cast(o, Dir(0.0), 30.0, obstacles), 2.98, 1e-6);
  // Above the leaf the beam reaches the east wall.
  EXPECT_NEAR(sim.Cast(Vec2(3.0, 1.5), Dir(0.0), 30.0, obstacles), 6.9, 1e-6);
  // A leaf at 45 deg: the board's face is the leaf line shifted by 2 cm.
  DynamicObstacles diagonal;
  const Vec2 hinge(6.0, 0.1);
  diagonal.leaves.push_back({hinge, hinge + 0.9 * Dir(M_PI / 4)});
  // Beam along y = 0.5: the leaf line y - 0.1 = x - 6 meets it at x = 6.4, and
  // the face toward the beam lies 0.02 * sqrt(2) earlier in x.
  EXPECT_NEAR(sim.Cast(o, Dir(0.0), 30.0, diagonal), 3.4 - 0.02 * std::sqrt(2.0), 1e-6);
  // A person of radius 0.25 at (5, 2): the beam along y = 2 hits at x = 4.75.
  DynamicObstacles person;
  person.people.push_back({{5.0, 2.0}, 0.25});
  EXPECT_NEAR(sim.Cast(Vec2(1.0, 2.0), Dir(0.0), 30.0, person), 3.75, 1e-6);
}

TEST(LaserSimTest, ScanNoiseShortReadingsAndDropoutsFollowTheirRates) {
  const OccupancyGrid g = Room();
  const LaserSimulator sim(g);
  LaserConfig laser;
  laser.beams = 541;
  laser.sigma_m = 0.0;
  std::mt19937_64 rng(7);
  LaserScan clean;
  const Pose2 pose(5.0, 2.0, 0.3);
  sim.Scan(pose, laser, {}, &rng, &clean);
  ASSERT_EQ(clean.size(), 541);
  EXPECT_NEAR(clean.angle_min_rad, -4.712 / 2, 1e-12);
  EXPECT_NEAR(clean.angle_increment_rad, 4.712 / 540, 1e-12);
  for (int i = 0; i < clean.size(); ++i) {
    const Vec2 dir = Dir(pose.theta + clean.BeamAngle(i));
    EXPECT_NEAR(clean.ranges_m[i], sim.CastGrid(pose.translation(), dir, 30.0), 1e-5);
  }

  laser.sigma_m = 0.02;
  double sum = 0, sum2 = 0;
  int n = 0;
  LaserScan noisy;
  for (int k = 0; k < 40; ++k) {
    sim.Scan(pose, laser, {}, &rng, &noisy);
    for (int i = 0; i < noisy.size(); ++i) {
      const double e = noisy.ranges_m[i] - clean.ranges_m[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.001);

  laser.sigma_m = 0.0;
  laser.dropout_rate = 0.2;
  laser.short_rate = 0.1;
  int dropped = 0, shorter = 0;
  n = 0;
  for (int k = 0; k < 40; ++k) {
    sim.Scan(pose, laser, {}, &rng, &noisy);
    for (int i = 0; i < noisy.size(); ++i, ++n) {
      if (noisy.IsMaxRange(i)) ++dropped;
      else if (noisy.ranges_m[i] < clean.ranges_m[i] - 1e-4) ++shorter;
    }
  }
  EXPECT_NEAR(double(dropped) / n, 0.2, 0.01);
  EXPECT_NEAR(double(shorter) / n, 0.8 * 0.1, 0.01);
}

TEST(LaserSimTest, NoHitReadsMaxRange) {
  OccupancyGrid g(100, 100, 0.05, Pose2());
  const LaserSimulator sim(g);  // all unknown: nothing to hit
  LaserConfig laser;
  laser.beams = 10;
  laser.sigma_m = 0.01;
  std::mt19937_64 rng(1);
  LaserScan s;
  sim.Scan(Pose2(2.5, 2.5, 0.0), laser, {}, &rng, &s);
  for (int i = 0; i < s.size(); ++i) {
    EXPECT_FLOAT_EQ(s.ranges_m[i], 30.0f);
    EXPECT_TRUE(s.IsMaxRange(i));
  }
}

}  // namespace
}  // namespace doornav::sim
