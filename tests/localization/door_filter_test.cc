#include "localization/door_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <set>
#include <map>
#include <random>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "localization/likelihood_field.h"
#include "navigation/localization_run.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace doornav::localization {
namespace {

using doornav::testing::SourcePath;

struct Corridor {
  Scenario scenario;
  RosMap map;
  explicit Corridor(const std::string& name)
      : scenario(LoadScenario(SourcePath("maps/" + name + ".scenario.json"))),
        map(LoadRosMap(scenario.map_file)) {}
  int DoorIndex(const std::string& id) const {
    for (size_t k = 0; k < scenario.doors.size(); ++k) {
      if (scenario.doors[k].door.id == id) return static_cast<int>(k);
    }
    return -1;
  }
  // A noise-free scan from `pose` with the scenario's doors at their angles.
  LogRecord ScanAt(const Pose2& pose) const {
    Scenario s = scenario;
    s.robot.start = pose;
    s.laser.sigma_m = 0.0;
    sim::Simulator sim(s, map.grid, 1);
    return sim.Observe();
  }
};

class ProbeFilter : public DoorParticleFilter {
 public:
  using DoorParticleFilter::DoorParticleFilter;
  using DoorParticleFilter::p_;
  using DoorParticleFilter::RefreshWeights;
  using DoorParticleFilter::Resample;
  mutable double first_log_lik = 0.0;
  void AccumulateLogLikelihood(int b, int e, double* log_lik) const override {
    DoorParticleFilter::AccumulateLogLikelihood(b, e, log_lik);
    if (b == 0) first_log_lik = log_lik[0];
  }
};

class ProbeMcl : public ParticleFilter {
 public:
  using ParticleFilter::ParticleFilter;
  mutable double first_log_lik = 0.0;
  void AccumulateLogLikelihood(int b, int e, double* log_lik) const override {
    ParticleFilter::AccumulateLogLikelihood(b, e, log_lik);
    if (b == 0) first_log_lik = log_lik[0];
  }
};

MclOptions SmallOptions(int n) {
  MclOptions o;
  o.min_particles = o.max_particles = n;
  o.adaptive = false;
  o.threads = 1;
  return o;
}

TEST(DoorFilterTest, TaylorVarianceUsesTheTrueDerivative) {
  const Corridor c("corridor-partial");
  const DoorParticleFilter f(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(1), {}, 30.0, 1);
  const int k = c.DoorIndex("d2");
  const Door& d = f.doors()[k];
  const double a = 0.7;
  // Points beside the leaf's middle, beyond its free end, and off the hinge.
  for (const Vec2& p : {Vec2(d.FreeEnd(a) * 0.5 + d.hinge * 0.5 + Vec2(0.1, -0.2)),
                        Vec2(d.FreeEnd(a) + Vec2(0.15, 0.1)), Vec2(d.hinge + Vec2(-0.3, 0.05))}) {
    double analytic;
    f.LeafDistance(k, a, p, &analytic);
    const double h = 1e-6;
    const double numeric =
        (f.LeafDistance(k, a + h, p, nullptr) - f.LeafDistance(k, a - h, p, nullptr)) / (2 * h);
    EXPECT_NEAR(analytic, numeric, 1e-5) << p.transpose();
  }
}

TEST(DoorTermTest, PolynomialFunctionsMatchLibm) {
  double worst_log = 0, worst_exp = 0, worst_cos = 0, worst_sin = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double y = 1e-3 * std::pow(1e6, i / 2000.0);  // 1e-3 .. 1e3
    worst_log = std::max(worst_log, std::abs(FastLog(static_cast<float>(y)) - std::log(y)));
    const double z = 30.0 * i / 2000.0;
    worst_exp = std::max(worst_exp, std::abs(FastExpNeg(static_cast<float>(z)) / std::exp(-z) - 1.0));
    const double a = M_PI * (2.0 * i / 2000.0 - 1.0);
    float c, s;
    CosSin(static_cast<float>(a), &c, &s);
    worst_cos = std::max(worst_cos, std::abs(c - std::cos(a)));
    worst_sin = std::max(worst_sin, std::abs(s - std::sin(a)));
  }
  EXPECT_LT(worst_log, 1e-5);  // absolute
  EXPECT_LT(worst_exp, 1e-5);  // relative
  EXPECT_LT(worst_cos, 2e-5);
  EXPECT_LT(worst_sin, 2e-5);
  // Far beyond 3 sigma the exponential stays a normal number (no slow
  // subnormal arithmetic).
  EXPECT_GT(FastExpNeg(1e4f), 0.0f);
  EXPECT_EQ(std::fpclassify(FastExpNeg(1e4f)), FP_NORMAL);
}

TEST(DoorFilterTest, BranchFreeLeafGeometryMatchesLeafDistance) {
  // The importance loop's distance and lever arm (LeafGeometry, no
  // branches) against LeafDistance's exact cases, before the hinge, beside
  // the leaf and beyond its free end, at several angles.
  const Corridor c("corridor-partial");
  const DoorParticleFilter f(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(1), {}, 30.0, 1);
  const int k = c.DoorIndex("d2");
  const Door& d = f.doors()[k];
  const float half = 0.5f * static_cast<float>(DoorFilterOptions{}.leaf_thickness_m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> offset(-1.5, 1.5);
  int compared = 0;
  for (const double a : {0.0, 0.4, 0.9, 1.6}) {
    const double phi = d.closed_heading_rad + a;
    for (int i = 0; i < 300; ++i) {
      const Vec2 p = d.hinge + Vec2(offset(rng), offset(rng));
      double dd;
      const double dist = f.LeafDistance(k, a, p, &dd);
      if (dist <= 1e-3) continue;  // inside the board LeafDistance zeroes the derivative
      float g_dist, g_dd2;
      LeafGeometry(static_cast<float>(p.x() - d.hinge.x()), static_cast<float>(p.y() - d.hinge.y()),
                   static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)),
                   static_cast<float>(d.length_m), half, &g_dist, &g_dd2);
      EXPECT_NEAR(g_dist, dist, 1e-5) << p.transpose() << " at " << a;
      EXPECT_NEAR(g_dd2, dd * dd, 1e-4) << p.transpose() << " at " << a;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(DoorFilterTest, FloatDoorTermMatchesTheEndPointModel) {
  // The importance loop's door term (DoorTermModel: float, polynomial exp
  // and log) against LikelihoodField's, with the variance
  // sigma_hit^2 + (d dist / d a)^2 var(a) of Eq. (6).
  const Corridor c("corridor-partial");
  const MclOptions o = SmallOptions(1);
  const DoorParticleFilter f(c.map.grid, c.scenario.DoorGeometry(), o, {}, 30.0, 1);
  const LikelihoodField field(c.map.grid, o.field, 30.0);
  const double s2 = o.field.sigma_hit_m * o.field.sigma_hit_m;
  int compared = 0;
  for (double dist : {0.0, 0.02, 0.05, 0.1, 0.2, 0.3}) {
    for (double dd : {0.0, 0.2, 0.5, 0.9}) {
      for (double var_a : {1e-6, 1e-3, 0.03, 0.5}) {
        const double var = s2 + dd * dd * var_a;
        if (dist * dist > 9.0 * var) continue;  // beyond 3 sigma: never evaluated
        EXPECT_NEAR(f.DoorTermLogLikelihood(dist, dd, var_a), field.LogLikelihoodOfDistance(dist, var),
                    1e-4)
            << dist << " " << dd << " " << var_a;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 60);
  // A leaf believed at its angle explains a beam on it (0.9 m along the leaf)
  // far better than one believed anywhere in a wide range.
  EXPECT_GT(f.DoorTermLogLikelihood(0.0, 0.9, 1e-4), f.DoorTermLogLikelihood(0.0, 0.9, 0.5) + 1.5);
}

// Keeps every particle's log-likelihood of the last update.
class LogLikFilter : public DoorParticleFilter {
 public:
  using DoorParticleFilter::DoorParticleFilter;
  using DoorParticleFilter::beam_points;
  using DoorParticleFilter::p_;
  mutable std::vector<double> log_lik;
  void AccumulateLogLikelihood(int b, int e, double* ll) const override {
    DoorParticleFilter::AccumulateLogLikelihood(b, e, ll);
    log_lik.resize(size());
    std::copy(ll + b, ll + e, log_lik.begin() + b);
  }
};

// Eq. (4) by brute force for one particle at `pose` with door means and
// variances `mean`, `var`: per beam the better of the static term and each
// door's (LeafDistance, the field's own model), the door term counted only
// off the walls and within 3 sigma (with door variances this small, 3 sigma
// is the filter's association margin).
double BruteForceLogLikelihood(const DoorParticleFilter& f, const LikelihoodField& field,
                               const std::vector<Vec2>& beams, const Pose2& pose,
                               const std::vector<double>& mean, const std::vector<double>& var) {
  const double near_max = field.LogLikelihoodOfDistance(0.0) - DoorFilterOptions{}.skip_door_below_max;
  const double s2 = field.options().sigma_hit_m * field.options().sigma_hit_m;
  double sum = 0.0;
  for (const Vec2& q : beams) {
    const Vec2 e = pose * q;
    const double stat = field.LogLikelihood(e.x(), e.y());
    double best = stat;
    int ix, iy;
    if (field.Locate(e.x(), e.y(), &ix, &iy) && stat < near_max) {
      for (int k = 0; k < f.num_doors(); ++k) {
        double dd;
        const double dist = f.LeafDistance(k, mean[k], e, &dd);
        const double v = s2 + dd * dd * var[k];
        if (dist * dist / (2.0 * v) > 4.5) continue;
        best = std::max(best, field.LogLikelihoodOfDistance(dist, v));
      }
    }
    sum += best;
  }
  return sum;
}

TEST(DoorFilterTest, ImportanceMatchesABruteForceSumOverBeamsAndDoors) {
  // The importance loop splits beams by a plan over the whole cloud, batches
  // door terms over blocks of particles and evaluates them in float: for a
  // tracking cloud (the plan prunes beams) and a spread-out one (it cannot),
  // every particle's log-likelihood must match Eq. (4) computed plainly.
  const Corridor c("corridor-partial");
  const Pose2 truth(12.0, 1.0, 0.1);
  const LogRecord r = c.ScanAt(truth);
  const LikelihoodField field(c.map.grid, SmallOptions(1).field, 30.0);
  std::mt19937 rng(7);
  for (const double spread : {0.1, 3.0}) {
    const int n = 150;
    LogLikFilter f(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(n), {}, 30.0, 1);
    f.InitGaussian(truth, spread, spread * 0.5, n);
    // Each particle believes every door at its own angle in the range (a
    // third of them at the true angles).
    std::vector<std::vector<double>> means(n), vars(n);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < f.num_doors(); ++k) {
        const Door& d = f.doors()[k];
        std::uniform_real_distribution<double> a(d.opening_min_rad, d.opening_max_rad);
        means[i].push_back(i % 3 == 0 ? c.scenario.doors[k].angle_rad : a(rng));
        vars[i].push_back(1e-6);
        f.SetDoorState(i, k, means[i][k], vars[i][k]);
      }
    }
    const ParticleArrays before = f.particles();
    f.Update(r.odom, r.scan, r.robot_T_laser, 0.0);  // the first update: no motion
    ASSERT_EQ(f.log_lik.size(), static_cast<size_t>(n));
    int with_door_terms = 0;
    for (int i = 0; i < n; ++i) {
      const Pose2 pose(before.x[i], before.y[i], before.theta[i]);
      const double expected = BruteForceLogLikelihood(f, field, f.beam_points(), pose, means[i], vars[i]);
      EXPECT_NEAR(f.log_lik[i], expected, 5e-3) << "spread " << spread << " particle " << i;
      double static_only = 0.0;
      for (const Vec2& q : f.beam_points()) {
        const Vec2 e = pose * q;
        static_only += field.LogLikelihood(e.x(), e.y());
      }
      with_door_terms += expected > static_only + 0.5;
    }
    // The comparison means something: doors explain beams for many particles.
    EXPECT_GT(with_door_terms, n / 4) << "spread " << spread;
  }
}

TEST(DoorFilterTest, AssociationChoosesTheDoorWhenItIsNearer) {
  // d7 stands 57 deg into the corridor: beams ending on it are far from any
  // wall cell, so the door term must explain them and beat the static map.
  const Corridor c("corridor-partial");
  const Pose2 pose(17.5, 1.0, 0.0);
  const LogRecord r = c.ScanAt(pose);
  ProbeFilter doors(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(1), {}, 30.0, 1);
  ProbeMcl mcl(c.map.grid, SmallOptions(1), 30.0, 1);
  doors.InitGaussian(pose, 0.0, 0.0, 1);
  mcl.InitGaussian(pose, 0.0, 0.0, 1);
  for (size_t k = 0; k < c.scenario.doors.size(); ++k) {
    doors.SetDoorState(0, static_cast<int>(k), c.scenario.doors[k].angle_rad, 1e-4);
  }
  doors.Update(r.odom, r.scan, r.robot_T_laser, 0.0);
  mcl.Update(r.odom, r.scan, r.robot_T_laser, 0.0);
  EXPECT_GT(doors.first_log_lik, mcl.first_log_lik + 5.0);
  // With the door believed wide open instead, the leaf explains less.
  ProbeFilter wrong(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(1), {}, 30.0, 1);
  wrong.InitGaussian(pose, 0.0, 0.0, 1);
  for (size_t k = 0; k < c.scenario.doors.size(); ++k) {
    wrong.SetDoorState(0, static_cast<int>(k), c.scenario.doors[k].angle_rad, 1e-4);
  }
  wrong.SetDoorState(0, c.DoorIndex("d7"), 0.0, 1e-4);
  wrong.Update(r.odom, r.scan, r.robot_T_laser, 0.0);
  EXPECT_LT(wrong.first_log_lik, doors.first_log_lik - 2.0);
}

TEST(DoorFilterTest, KalmanUpdateConvergesToTheTrueAngles) {
  const Corridor c("corridor-partial");
  navigation::LocalizationRunOptions o;
  o.method = navigation::LocalizationMethod::kDoors;
  o.particles = 1000;
  const auto r = navigation::RunLocalization(c.scenario, c.map.grid, c.scenario.DoorGeometry(), o, 2);
  ASSERT_EQ(r.final_door_angles.size(), c.scenario.doors.size());
  for (size_t k = 0; k < c.scenario.doors.size(); ++k) {
    EXPECT_NEAR(r.final_door_angles[k], c.scenario.doors[k].angle_rad, 0.05)
        << c.scenario.doors[k].door.id;
  }
  EXPECT_LT(r.door_angle_rmse_rad, 0.05);
  EXPECT_GT(r.door_state_accuracy, 0.95);
  EXPECT_LT(r.mean_error_m, 0.05);
}

TEST(DoorFilterTest, FlushClosedDoorIsMeasuredByTheFallback) {
  // d7 is hung flush with the corridor wall: closed, it merges with the wall
  // into one long segment.
  Corridor c("corridor-closed");
  const Pose2 pose(17.0, 1.2, 0.0);
  const LogRecord r = c.ScanAt(pose);
  DoorParticleFilter f(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(1), {}, 30.0, 1);
  f.InitGaussian(pose, 0.0, 0.0, 1);
  f.Update(r.odom, r.scan, r.robot_T_laser, 0.0);
  const Pose2 map_T_laser = pose * r.robot_T_laser;
  const int k = c.DoorIndex("d7");
  const Door& d = f.doors()[k];
  // No segment of about the leaf's length starts at the hinge...
  for (const ScanSegment& s : f.segments()) {
    const Vec2 h = map_T_laser.Inverse() * d.hinge;
    const bool ends_at_hinge = (s.a - h).norm() < 0.15 || (s.b - h).norm() < 0.15;
    EXPECT_FALSE(ends_at_hinge && s.length() < 1.25 * d.length_m);
  }
  // ...yet the door is observed, closed.
  double angle = -1;
  ASSERT_TRUE(f.ObserveDoor(k, map_T_laser, 0.8, &angle));
  EXPECT_NEAR(angle, 0.0, 0.03);
}

TEST(DoorFilterTest, WallPastAnOpenDoorDoesNotReadAsClosed) {
  Corridor c("corridor-open");
  const Pose2 pose(6.0, 1.0, M_PI);
  const LogRecord r = c.ScanAt(pose);
  DoorParticleFilter f(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(1), {}, 30.0, 1);
  f.InitGaussian(pose, 0.0, 0.0, 1);
  f.Update(r.odom, r.scan, r.robot_T_laser, 0.0);
  const int k = c.DoorIndex("d1");  // open into its room, 3 m ahead
  double angle = 0.0;
  if (f.ObserveDoor(k, pose * r.robot_T_laser, -0.8, &angle)) {
    EXPECT_NEAR(angle, c.scenario.doors[k].angle_rad, 0.1);
  }
}

TEST(DoorFilterTest, ResamplingCarriesEachParentsDoorStates) {
  const Corridor c("corridor-closed");
  ProbeFilter f(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(50), {}, 30.0, 1);
  f.InitGaussian(Pose2(5.0, 1.0, 0.0), 0.1, 0.05, 50);
  for (int i = 0; i < 50; ++i) {
    for (int k = 0; k < f.num_doors(); ++k) f.SetDoorState(i, k, 0.01 * i + k, 0.001 * i);
    f.p_.log_w[i] = (i == 7 || i == 30) ? 0.0 : -1e9;
  }
  const double x7 = f.p_.x[7], x30 = f.p_.x[30];
  f.RefreshWeights();
  f.Resample(0.0);
  ASSERT_EQ(f.size(), 50);
  int from7 = 0, from30 = 0;
  for (int i = 0; i < 50; ++i) {
    const int parent = f.p_.x[i] == x7 ? 7 : f.p_.x[i] == x30 ? 30 : -1;
    ASSERT_GE(parent, 0);
    (parent == 7 ? from7 : from30)++;
    for (int k = 0; k < f.num_doors(); ++k) {
      // (Door states are stored in float.)
      EXPECT_FLOAT_EQ(f.door_mean(i, k), 0.01 * parent + k);
      EXPECT_FLOAT_EQ(f.door_var(i, k), 0.001 * parent);
    }
  }
  EXPECT_EQ(from7, 25);
  EXPECT_EQ(from30, 25);
}

TEST(DoorFilterTest, AResamplingUpdateGivesEachChildItsParentsUpdatedDoors) {
  // When an update resamples, the door state update runs once per parent
  // drawn: each child must hold exactly what its parent's own update gives
  // (here: a filter that never resamples, from the same particles).
  const Corridor c("corridor-partial");
  const Pose2 truth(12.0, 1.0, 0.1);
  const LogRecord r = c.ScanAt(truth);
  MclOptions always = SmallOptions(200), never = SmallOptions(200);
  always.resample_ess_fraction = 2.0;  // the ESS is at most the count
  never.resample_ess_fraction = 0.0;
  ProbeFilter a(c.map.grid, c.scenario.DoorGeometry(), always, {}, 30.0, 1);
  ProbeFilter b(c.map.grid, c.scenario.DoorGeometry(), never, {}, 30.0, 1);
  a.InitGaussian(truth, 0.05, 0.02, 200);
  b.InitGaussian(truth, 0.0, 0.0, 200);
  b.p_ = a.p_;
  a.Update(r.odom, r.scan, r.robot_T_laser, 0.0);  // the first update: no motion
  b.Update(r.odom, r.scan, r.robot_T_laser, 0.0);
  std::map<std::tuple<double, double, double>, int> by_pose;
  for (int i = 0; i < b.size(); ++i) by_pose[{b.p_.x[i], b.p_.y[i], b.p_.theta[i]}] = i;
  int observed = 0;
  std::set<int> parents;
  for (int i = 0; i < a.size(); ++i) {
    const auto it = by_pose.find({a.p_.x[i], a.p_.y[i], a.p_.theta[i]});
    ASSERT_NE(it, by_pose.end()) << "child " << i << " has no parent";
    parents.insert(it->second);
    for (int k = 0; k < a.num_doors(); ++k) {
      EXPECT_EQ(a.door_mean(i, k), b.door_mean(it->second, k)) << "child " << i << " door " << k;
      EXPECT_EQ(a.door_var(i, k), b.door_var(it->second, k)) << "child " << i << " door " << k;
      observed += a.door_var(i, k) < 0.01;
    }
  }
  // Resampling happened (children share parents) and the scan updated doors.
  EXPECT_LT(parents.size(), 180u);
  EXPECT_GT(observed, 200);
}

TEST(DoorFilterTest, PreselectedCandidatesGiveTheSameDoorUpdatesAsThePerParticleSearch) {
  // The door state update pre-selects, for a tracking cloud, the segments
  // that can match each door for some particle; it must change nothing: the
  // same filter searching each particle's segments (pre-selection off) ends
  // every update with the same door filters.
  const Corridor c("corridor-partial");
  std::vector<LogRecord> records;
  sim::RunOptions run;
  run.max_time_s = 30.0;
  sim::RunScenario(c.scenario, c.map.grid, 1, [&](const LogRecord& r) { records.push_back(r); }, run);
  MclOptions mcl = SmallOptions(1000);
  mcl.alpha = c.scenario.odometry_noise;
  DoorFilterOptions off;
  off.prefilter_max_spread_m = -1.0;
  DoorParticleFilter a(c.map.grid, c.scenario.DoorGeometry(), mcl, {}, 30.0, 7);
  DoorParticleFilter b(c.map.grid, c.scenario.DoorGeometry(), mcl, off, 30.0, 7);
  const size_t first = records.size() / 2;
  a.InitGaussian(records[first].truth->pose, 0.2, 0.05, 1000);
  b.InitGaussian(records[first].truth->pose, 0.2, 0.05, 1000);
  int preselected = 0, observed = 0;
  for (size_t k = first; k < records.size(); k += 3) {
    const LogRecord& r = records[k];
    a.Update(r.odom, r.scan, r.robot_T_laser, r.t_s);
    b.Update(r.odom, r.scan, r.robot_T_laser, r.t_s);
    ASSERT_FALSE(b.preselected());
    preselected += a.preselected();
    ASSERT_EQ(a.size(), b.size());
    for (int i = 0; i < a.size(); ++i) {
      for (int d = 0; d < a.num_doors(); ++d) {
        ASSERT_EQ(a.door_mean(i, d), b.door_mean(i, d)) << "record " << k << " particle " << i << " door " << d;
        ASSERT_EQ(a.door_var(i, d), b.door_var(i, d)) << "record " << k << " particle " << i << " door " << d;
      }
    }
    for (const DoorEstimate& e : a.door_estimates()) observed += e.observed_weight > 0.5;
  }
  EXPECT_GT(preselected, 20);
  EXPECT_GT(observed, 40);
}

TEST(DoorFilterTest, UnobservedDoorsOnlyGrowInVariance) {
  const Corridor c("corridor-closed");
  DoorFilterOptions o;
  o.sigma_d_rad = 0.1;
  DoorParticleFilter f(c.map.grid, c.scenario.DoorGeometry(), SmallOptions(20), o, 30.0, 1);
  f.InitGaussian(Pose2(2.0, 1.0, 0.0), 0.05, 0.02, 20);
  for (int i = 0; i < 20; ++i) {
    for (int k = 0; k < f.num_doors(); ++k) f.SetDoorState(i, k, 0.0, 0.01);
  }
  LaserScan empty;
  empty.range_max_m = 30.0;
  empty.ranges_m.assign(541, NAN);
  f.Update(Pose2(0, 0, 0), empty, Pose2(), 0.0);
  f.Update(Pose2(0.5, 0, 0), empty, Pose2(), 2.0);  // 2 s later
  for (int k = 0; k < f.num_doors(); ++k) {
    EXPECT_NEAR(f.door_var(0, k), 0.01 + 0.01 * 2.0, 1e-8);  // stored in float
    EXPECT_EQ(f.door_mean(0, k), 0.0);
  }
}

}  // namespace
}  // namespace doornav::localization
