#include "localization/particle_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/odometry_model.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "localization/likelihood_field.h"
#include "navigation/localization_run.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace doornav::localization {
namespace {

using doornav::testing::SourcePath;

// A free 8 m x 5 m room with walls, an inner wall stub and a pillar: no
// symmetry, so global localization has one answer.
OccupancyGrid AsymmetricRoom() {
  OccupancyGrid g(170, 110, 0.05, Pose2(-0.25, -0.25, 0.0));
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const Vec2 p = g.CellToWorld({x, y});
      const bool border = p.x() < 0 || p.y() < 0 || p.x() > 8.0 || p.y() > 5.0;
      const bool stub = p.x() > 3.0 && p.x() < 3.2 && p.y() < 2.5;
      const bool pillar = (p - Vec2(6.0, 3.5)).norm() < 0.3;
      const bool box = p.x() > 0.5 && p.x() < 1.5 && p.y() > 4.0 && p.y() < 4.6;
      g.SetState({x, y}, border || stub || pillar || box ? CellState::kOccupied : CellState::kFree);
    }
  }
  return g;
}

TEST(LikelihoodFieldTest, ValuesFollowTheEndPointModel) {
  const OccupancyGrid g = AsymmetricRoom();
  LikelihoodFieldOptions o;
  const LikelihoodField f(g, o, 30.0);
  const double floor = 0.1 / 30.0;
  // On the wall face: the maximum, log(z_hit + z_rand / z_max).
  EXPECT_NEAR(f.LogLikelihood(-0.01, 2.0), std::log(0.9 + floor), 0.03);
  // 0.2 m from the west wall (x = 0), nothing else near.
  const double d = f.Distance(0.2, 2.0);
  EXPECT_NEAR(d, 0.2, 0.02);
  EXPECT_NEAR(f.LogLikelihood(0.2, 2.0), std::log(0.9 * std::exp(-d * d / 0.02) + floor), 0.03);
  // Far from everything: capped at max_distance; outside the map the same.
  EXPECT_NEAR(f.LogLikelihood(100.0, 100.0), std::log(0.9 * std::exp(-4.0 / 0.02) + floor), 1e-6);
  // The generalised form reduces to the static one at sigma_hit^2.
  EXPECT_NEAR(f.LogLikelihoodOfDistance(0.1, 0.01), f.LogLikelihoodOfDistance(0.1), 1e-12);
  EXPECT_LT(f.LogLikelihoodOfDistance(0.0, 0.04), f.LogLikelihoodOfDistance(0.0));
}

TEST(KldTest, BoundGrowsWithBinsAndMatchesFox) {
  EXPECT_EQ(KldBound(1, 0.05, 2.326), 1);
  // Fox 2003: k = 2 bins, epsilon 0.05, z = 2.326 -> ~ (1 / 0.1) * (1 - 2/9 + sqrt(2/9) 2.326)^3
  const double a = 2.0 / 9.0, b = 1 - a + std::sqrt(a) * 2.326;
  EXPECT_EQ(KldBound(2, 0.05, 2.326), static_cast<int>(std::ceil(10.0 * b * b * b)));
  EXPECT_LT(KldBound(10, 0.01, 2.326), KldBound(100, 0.01, 2.326));
  EXPECT_GT(KldBound(100, 0.01, 2.326), 5000);
}

class TestFilter : public ParticleFilter {
 public:
  using ParticleFilter::ParticleFilter;
  using ParticleFilter::p_;
  using ParticleFilter::RefreshWeights;
  using ParticleFilter::Resample;
};

TEST(ParticleFilterTest, ResamplingKeepsTheWeightedDistribution) {
  const OccupancyGrid g = AsymmetricRoom();
  MclOptions o;
  o.adaptive = false;
  TestFilter f(g, o, 30.0, 3);
  f.InitGaussian(Pose2(4.0, 2.5, 0.0), 1.0, 0.5, 20000);
  // Weight by a Gaussian in x around 4.5 (sigma 0.3): the resampled set's x
  // must have that mean and spread.
  double wsum = 0, wx = 0;
  for (size_t i = 0; i < f.p_.size(); ++i) {
    const double dx = f.p_.x[i] - 4.5;
    f.p_.log_w[i] = -dx * dx / (2 * 0.09);
    wsum += std::exp(f.p_.log_w[i]);
    wx += std::exp(f.p_.log_w[i]) * f.p_.x[i];
  }
  f.RefreshWeights();
  f.Resample(0.0);
  ASSERT_EQ(f.size(), 20000);
  double m = 0, v = 0;
  for (size_t i = 0; i < f.p_.size(); ++i) m += f.p_.x[i];
  m /= f.size();
  for (size_t i = 0; i < f.p_.size(); ++i) v += (f.p_.x[i] - m) * (f.p_.x[i] - m);
  v /= f.size();
  EXPECT_NEAR(m, wx / wsum, 0.01);
  // Product of N(4, 1) and N(4.5, 0.3): variance 1 / (1 + 1 / 0.09).
  EXPECT_NEAR(std::sqrt(v), std::sqrt(1.0 / (1.0 + 1.0 / 0.09)), 0.01);
  for (double lw : f.p_.log_w) EXPECT_EQ(lw, 0.0);
}

TEST(ParticleFilterTest, KldKeepsTheCountWithinBounds) {
  const OccupancyGrid g = AsymmetricRoom();
  MclOptions o;
  o.min_particles = 300;
  o.max_particles = 4000;
  TestFilter f(g, o, 30.0, 3);
  // A concentrated set shrinks to near the minimum, a spread one grows to the maximum.
  f.InitGaussian(Pose2(4.2, 2.7, 0.3), 0.01, 0.01, 4000);  // inside one KLD bin
  f.RefreshWeights();
  f.Resample(0.0);
  EXPECT_GE(f.size(), 300);
  EXPECT_LT(f.size(), 600);
  f.InitGlobal(1000);
  f.RefreshWeights();
  f.Resample(0.0);
  EXPECT_EQ(f.size(), 4000);
}

TEST(ParticleFilterTest, MotionSpreadsParticlesAsTheModelSays) {
  const OccupancyGrid g = AsymmetricRoom();
  MclOptions o;
  o.alpha = {0.0, 0.0, 0.04, 0.0};  // translation noise only: std = 0.2 * trans
  o.adaptive = false;
  o.resample_ess_fraction = 0.0;    // never resample: look at the motion alone
  o.beams = 1;
  TestFilter f(g, o, 30.0, 9);
  f.InitGaussian(Pose2(1.0, 2.5, 0.0), 0.0, 0.0, 20000);
  LaserScan scan;
  scan.range_max_m = 30.0;
  scan.ranges_m = {NAN};  // no usable beam: weights stay uniform
  f.Update(Pose2(0, 0, 0), scan, Pose2(), 0.0);
  f.Update(Pose2(1.0, 0, 0), scan, Pose2(), 1.0);
  double m = 0, v = 0;
  for (size_t i = 0; i < f.p_.size(); ++i) m += f.p_.x[i];
  m /= f.size();
  for (size_t i = 0; i < f.p_.size(); ++i) v += (f.p_.x[i] - m) * (f.p_.x[i] - m);
  EXPECT_NEAR(m, 2.0, 0.01);
  EXPECT_NEAR(std::sqrt(v / f.size()), 0.2, 0.01);
}

TEST(ParticleFilterTest, UpdatesOnlyAfterMinimumMotion) {
  const OccupancyGrid g = AsymmetricRoom();
  MclOptions o;
  TestFilter f(g, o, 30.0, 1);
  f.InitGaussian(Pose2(2.0, 2.0, 0.0), 0.1, 0.05, 500);
  LaserScan scan;
  scan.range_max_m = 30.0;
  scan.ranges_m = {NAN};
  EXPECT_TRUE(f.Update(Pose2(0, 0, 0), scan, Pose2(), 0.0));   // the first scan
  EXPECT_FALSE(f.Update(Pose2(0.05, 0, 0), scan, Pose2(), 0.1));
  EXPECT_FALSE(f.Update(Pose2(0.09, 0, 0.05), scan, Pose2(), 0.2));
  EXPECT_TRUE(f.Update(Pose2(0.11, 0, 0), scan, Pose2(), 0.3));
  EXPECT_TRUE(f.Update(Pose2(0.11, 0, 0.15), scan, Pose2(), 0.4));  // turned 0.15 rad
  // Between updates the estimate follows the odometry.
  const Pose2 before = f.Estimate().pose;
  EXPECT_FALSE(f.Update(Pose2(0.16, 0, 0.15), scan, Pose2(), 0.5));
  const Pose2 expected = before * (Pose2(0.11, 0, 0.15).Inverse() * Pose2(0.16, 0, 0.15));
  EXPECT_NEAR(f.Estimate().pose.x, expected.x, 1e-9);
  EXPECT_NEAR(f.Estimate().pose.y, expected.y, 1e-9);
}

// A scenario in the asymmetric room: the robot drives a loop.
Scenario RoomScenario() {
  Scenario s;
  s.robot.start = {1.0, 1.0, 0.0};
  s.route = {{2.5, 1.0}, {2.5, 3.5}, {4.8, 4.3}, {7.2, 4.3}, {7.2, 1.0}, {4.5, 1.0}};
  s.laser.beams = 271;
  s.seed = 5;
  return s;
}

TEST(ParticleFilterTest, TracksFromAKnownPose) {
  const OccupancyGrid g = AsymmetricRoom();
  navigation::LocalizationRunOptions o;
  o.particles = 2000;
  const auto r = navigation::RunLocalization(RoomScenario(), g, {}, o, 5);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LT(r.mean_error_m, 0.05);
  EXPECT_LT(r.max_error_m, 0.2);
  EXPECT_GT(r.updates, 50);
}

TEST(ParticleFilterTest, LocalizesGloballyInAnAsymmetricRoom) {
  const OccupancyGrid g = AsymmetricRoom();
  navigation::LocalizationRunOptions o;
  o.particles = 10000;
  o.global = true;
  int localized = 0;
  for (uint64_t seed : {1, 2, 3}) {
    const auto r = navigation::RunLocalization(RoomScenario(), g, {}, o, seed);
    localized += r.localized;
    EXPECT_LT(r.final_error_m, 0.3) << seed;
  }
  EXPECT_EQ(localized, 3);
}

TEST(ParticleFilterTest, RecoversFromAKidnapWithInjection) {
  const OccupancyGrid g = AsymmetricRoom();
  Scenario s = RoomScenario();
  MclOptions o;
  o.augmented = true;
  o.max_particles = 5000;
  o.alpha = s.odometry_noise;
  ParticleFilter f(g, o, 30.0, 4);
  f.InitGaussian(s.robot.start, 0.1, 0.05, 2000);
  sim::Simulator sim(s, g, 4);
  sim::RouteFollower follower({s.robot.start.translation(), {2.5, 1.0}, {2.5, 3.5}, {4.8, 4.3},
                               {7.2, 4.3}, {7.2, 1.0}, {4.5, 1.0}, {1.0, 1.0}},
                              0.5);
  double recovered_at = -1, kidnapped_at = -1;
  int kidnapped_update = 0, recovered_update = 0;
  for (int step = 0; step < 900 && !follower.done(); ++step) {
    for (int k = 0; k < 5; ++k) {
      const auto [v, w] = follower.Command(sim.true_pose());
      sim.Step(v, w, 0.02);
    }
    if (step == 150) {
      // Carried from near (2.5, ~2) to the far corner, facing back.
      sim.Teleport(Pose2(7.2, 4.0, -M_PI / 2));
      follower.Reset({{7.2, 4.0}, {7.2, 1.0}, {4.5, 1.0}, {2.0, 1.0}, {2.0, 3.5}, {4.8, 4.3}});
      kidnapped_at = sim.time();
      kidnapped_update = f.updates();
    }
    const LogRecord r = sim.Observe();
    f.Update(r.odom, r.scan, r.robot_T_laser, r.t_s);
    if (std::getenv("DOORNAV_DEBUG")) {
      std::fprintf(stderr, "t %.1f err %.2f conv %d n %d\n", sim.time(),
                   (f.Estimate().pose.translation() - r.truth->pose.translation()).norm(),
                   f.Estimate().converged, f.size());
    }
    const double err = (f.Estimate().pose.translation() - r.truth->pose.translation()).norm();
    if (kidnapped_at > 0 && recovered_at < 0 && err < 0.3 && f.Estimate().converged) {
      recovered_at = sim.time();
      recovered_update = f.updates();
    }
  }
  std::printf("kidnap: relocalised %.1f s and %d filter updates after the teleport\n",
              recovered_at - kidnapped_at, recovered_update - kidnapped_update);
  RecordProperty("updates_to_recover", recovered_update - kidnapped_update);
  ASSERT_GT(kidnapped_at, 0);
  EXPECT_GT(recovered_at, kidnapped_at) << "never relocalized after the kidnap";
  EXPECT_LT(recovered_at - kidnapped_at, 40.0);
}

}  // namespace
}  // namespace doornav::localization
