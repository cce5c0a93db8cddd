// Bad sensor data: both filters take scans with NaN, inf, negative, zero and
// all-max ranges, empty scans, scans with another beam count, and odometry
// that jumps or is not finite, without crashing or producing a NaN pose, and
// still track the robot once good data returns.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <ostream>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "localization/door_filter.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace doornav::localization {
namespace {

using doornav::testing::SourcePath;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Damage {
  const char* name;
  std::function<void(LogRecord*)> apply;
};

void FillRanges(LogRecord* r, double v) {
  for (float& x : r->scan.ranges_m) x = static_cast<float>(v);
}

const std::vector<Damage>& Damages() {
  static const std::vector<Damage> d = {
      {"nan", [](LogRecord* r) { FillRanges(r, kNaN); }},
      {"inf", [](LogRecord* r) { FillRanges(r, kInf); }},
      {"minus_inf", [](LogRecord* r) { FillRanges(r, -kInf); }},
      {"negative", [](LogRecord* r) { FillRanges(r, -1.0); }},
      {"zero", [](LogRecord* r) { FillRanges(r, 0.0); }},
      {"all_max", [](LogRecord* r) { FillRanges(r, r->scan.range_max_m); }},
      {"beyond_max", [](LogRecord* r) { FillRanges(r, 10.0 * r->scan.range_max_m); }},
      {"half_nan",
       [](LogRecord* r) {
         for (size_t i = 0; i < r->scan.ranges_m.size(); i += 2) r->scan.ranges_m[i] = NAN;
       }},
      {"empty", [](LogRecord* r) { r->scan.ranges_m.clear(); }},
      {"other_beam_count",
       [](LogRecord* r) {
         // 100 beams over the same field of view.
         const double fov = r->scan.angle_increment_rad * (r->scan.ranges_m.size() - 1);
         r->scan.ranges_m.resize(100);
         r->scan.angle_increment_rad = fov / 99;
       }},
      {"nan_angles",
       [](LogRecord* r) {
         r->scan.angle_min_rad = kNaN;
         r->scan.angle_increment_rad = kNaN;
       }},
      {"nan_max_range", [](LogRecord* r) { r->scan.range_max_m = kNaN; }},
      {"odometry_jump", [](LogRecord* r) { r->odom.x += 50.0; }},
      {"odometry_spin", [](LogRecord* r) { r->odom.theta = NormalizeAngle(r->odom.theta + 3.0); }},
      {"odometry_nan", [](LogRecord* r) { r->odom = Pose2(kNaN, kNaN, kNaN); }},
      {"odometry_inf", [](LogRecord* r) { r->odom.x = kInf; }},
  };
  return d;
}

bool Finite(const PoseEstimate& e) {
  return std::isfinite(e.pose.x) && std::isfinite(e.pose.y) && std::isfinite(e.pose.theta) &&
         e.covariance.allFinite();
}

enum class Method { kMcl, kDoors };
void PrintTo(Method m, std::ostream* os) { *os << (m == Method::kMcl ? "mcl" : "doors"); }

class BadInputTest : public ::testing::TestWithParam<std::tuple<Method, size_t>> {};

TEST_P(BadInputTest, FilterStaysFiniteAndRecovers) {
  const auto [method, which] = GetParam();
  const Damage& damage = Damages()[which];
  const Scenario s = LoadScenario(SourcePath("maps/corridor-partial.scenario.json"));
  const RosMap map = LoadRosMap(s.map_file);
  MclOptions o;
  o.min_particles = o.max_particles = 500;
  o.adaptive = false;
  o.threads = 1;
  std::unique_ptr<ParticleFilter> f;
  if (method == Method::kMcl) {
    f = std::make_unique<ParticleFilter>(map.grid, o, s.laser.max_range_m, 1);
  } else {
    f = std::make_unique<DoorParticleFilter>(map.grid, s.DoorGeometry(), o, DoorFilterOptions{},
                                             s.laser.max_range_m, 1);
  }
  f->InitGaussian(s.robot.start, 0.1, 0.05, 500);
  sim::Simulator sim(s, map.grid, 1);
  // Good data, then 10 damaged steps, then good data again, driving along
  // the corridor at 0.5 m/s. An odometry jump stays in the odometry
  // afterwards, as a real one would (one jump, not a jump back).
  Pose2 odom_offset;
  for (int step = 0; step < 80; ++step) {
    for (int i = 0; i < 5; ++i) sim.Step(0.5, 0.0, 0.02);
    LogRecord r = sim.Observe();
    const bool damaged = step >= 20 && step < 30;
    if (damaged) {
      damage.apply(&r);
      if (std::string(damage.name) == "odometry_jump" && step == 20) odom_offset = Pose2(50.0, 0.0, 0.0);
    } else {
      r.odom = odom_offset * r.odom;
    }
    f->Update(r.odom, r.scan, r.robot_T_laser, r.t_s);
    const PoseEstimate e = f->Estimate();
    ASSERT_TRUE(Finite(e)) << damage.name << " step " << step << ": " << e.pose.x << " " << e.pose.y;
    for (int i = 0; i < f->size(); ++i) {
      ASSERT_TRUE(std::isfinite(f->particles().x[i]) && std::isfinite(f->particles().theta[i]))
          << damage.name << " step " << step << " particle " << i;
    }
  }
  // Tracking held once good data returned: implausible odometry steps are
  // not taken as motion (MclOptions::max_odom_step_m / _rad).
  const double err = (f->Estimate().pose.translation() - sim.true_pose().translation()).norm();
  EXPECT_LT(err, 0.3) << damage.name;
}

std::string Name(const ::testing::TestParamInfo<std::tuple<Method, size_t>>& info) {
  return std::string(std::get<0>(info.param) == Method::kMcl ? "mcl_" : "doors_") +
         Damages()[std::get<1>(info.param)].name;
}

INSTANTIATE_TEST_SUITE_P(AllDamages, BadInputTest,
                         ::testing::Combine(::testing::Values(Method::kMcl, Method::kDoors),
                                            ::testing::Range<size_t>(0, 16)),
                         Name);

}  // namespace
}  // namespace doornav::localization
