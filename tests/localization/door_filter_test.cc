#include "localization/door_filter.h"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(DoorFilterTest, TabulatedDoorTermMatchesTheEndPointModel) {
  // The importance loop's door term (a table of the end-point model over
  // q + ln(1 + x) / 2) against LikelihoodField's exp and log, with the
  // variance sigma_hit^2 + (d dist / d a)^2 var(a) of Eq. (6).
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
      EXPECT_DOUBLE_EQ(f.door_mean(i, k), 0.01 * parent + k);
      EXPECT_DOUBLE_EQ(f.door_var(i, k), 0.001 * parent);
    }
  }
  EXPECT_EQ(from7, 25);
  EXPECT_EQ(from30, 25);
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
    EXPECT_NEAR(f.door_var(0, k), 0.01 + 0.01 * 2.0, 1e-12);
    EXPECT_DOUBLE_EQ(f.door_mean(0, k), 0.0);
  }
}

}  // namespace
}  // namespace doornav::localization
