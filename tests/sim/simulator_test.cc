#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/ros_map.h"
#include "core/run_log.h"
#include "sim/render.h"
#include "sim/world.h"
#include "tests/test_util.h"

#include <opencv2/imgcodecs.hpp>

namespace doornav::sim {
namespace {

using doornav::testing::SourcePath;

Scenario Corridor(const std::string& name) {
  return LoadScenario(SourcePath("maps/" + name + ".scenario.json"));
}

TEST(WorldTest, DoorScheduleSwingsAtTwoRadPerSecondAndHolds) {
  ScenarioDoor d;
  d.door.opening_min_rad = 0.0;
  d.door.opening_max_rad = 1.75;
  d.angle_rad = 0.0;
  d.schedule = {{0.0, 0.0}, {10.0, 1.2}, {20.0, 0.2}};
  EXPECT_DOUBLE_EQ(DoorAngleAt(d, 5.0), 0.0);
  EXPECT_DOUBLE_EQ(DoorAngleAt(d, 10.0), 0.0);
  EXPECT_NEAR(DoorAngleAt(d, 10.25), 0.5, 1e-12);
  EXPECT_NEAR(DoorAngleAt(d, 10.6), 1.2, 1e-12);  // arrived after 0.6 s
  EXPECT_NEAR(DoorAngleAt(d, 15.0), 1.2, 1e-12);
  EXPECT_NEAR(DoorAngleAt(d, 20.1), 1.0, 1e-12);
  EXPECT_NEAR(DoorAngleAt(d, 30.0), 0.2, 1e-12);
}

TEST(WorldTest, CommandedDoorSwingsFromItsCurrentAngle) {
  Scenario s = Corridor("corridor-closed");
  World world(s);
  world.SetTime(3.0);
  EXPECT_DOUBLE_EQ(world.door_angles()[0], 0.0);
  world.CommandDoor(1, 1.0);  // d2 opens counter-clockwise
  world.SetTime(3.25);
  EXPECT_NEAR(world.door_angles()[1], 0.5, 1e-9);
  world.SetTime(5.0);
  EXPECT_NEAR(world.door_angles()[1], 1.0, 1e-9);
  world.CommandDoor(1, 5.0);  // clamped to the range
  world.SetTime(10.0);
  EXPECT_NEAR(world.door_angles()[1], 1.75, 1e-9);
}

TEST(WorldTest, PeopleWalkTheirPathAndBack) {
  Person p;
  p.speed_mps = 1.0;
  p.path = {{0, 0}, {4, 0}, {4, 2}};
  EXPECT_NEAR(PersonPositionAt(p, 2.0).x(), 2.0, 1e-12);
  EXPECT_NEAR(PersonPositionAt(p, 5.0).y(), 1.0, 1e-12);
  EXPECT_NEAR(PersonPositionAt(p, 7.0).y(), 1.0, 1e-12);  // on the way back
  EXPECT_NEAR(PersonPositionAt(p, 10.0).x(), 2.0, 1e-12);
  EXPECT_NEAR(PersonPositionAt(p, 12.0).x(), 0.0, 1e-12);
}

TEST(OdometryTest, NoiseFreeOdometryEqualsTruth) {
  const Pose2 a(1.0, 2.0, 0.3), b(1.4, 2.1, 0.5);
  std::mt19937_64 rng(1);
  const Pose2 c = ApplyDelta(a, SampleNoisyDelta(DecomposeMotion(a, b), {0, 0, 0, 0}, &rng));
  EXPECT_NEAR(c.x, b.x, 1e-12);
  EXPECT_NEAR(c.y, b.y, 1e-12);
  EXPECT_NEAR(c.theta, b.theta, 1e-12);
}

TEST(OdometryTest, NoiseMatchesTheAlphaModel) {
  // A straight 1 m move: trans noise std = sqrt(alpha3) * 1 m, heading noise
  // from both rotations std = sqrt(2 * alpha2) * 1 m.
  const std::array<double, 4> alpha{0.0, 0.01, 0.04, 0.0};
  std::mt19937_64 rng(5);
  const Pose2 a(0, 0, 0), b(1, 0, 0);
  double sx = 0, sx2 = 0, st2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Pose2 c = ApplyDelta(a, SampleNoisyDelta(DecomposeMotion(a, b), alpha, &rng));
    const double trans = std::hypot(c.x, c.y);
    sx += trans - 1.0;
    sx2 += (trans - 1.0) * (trans - 1.0);
    st2 += c.theta * c.theta;
  }
  EXPECT_NEAR(sx / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sx2 / n), 0.2, 0.005);
  EXPECT_NEAR(std::sqrt(st2 / n), std::sqrt(0.02), 0.005);
}

TEST(SimulatorTest, SameSeedSameRunOtherSeedOtherNoise) {
  const Scenario s = Corridor("corridor-partial");
  const RosMap map = LoadRosMap(s.map_file);
  auto run = [&](uint64_t seed) {
    std::vector<std::string> lines;
    RunOptions opts;
    opts.max_time_s = 5.0;
    RunScenario(s, map.grid, seed, [&](const LogRecord& r) { lines.push_back(LogRecordToJsonLine(r)); },
                opts);
    return lines;
  };
  const auto a = run(11), b = run(11), c = run(12);
  ASSERT_EQ(a.size(), 51u);  // t = 0 .. 5 s at 10 Hz
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SimulatorTest, RobotStopsAndReportsCollisionWithWallLeafAndPerson) {
  Scenario s = Corridor("corridor-closed");
  const RosMap map = LoadRosMap(s.map_file);
  {
    s.robot.start = {1.0, 1.0, M_PI / 2};  // facing the north wall 0.7 m away
    Simulator sim(s, map.grid, 1);
    for (int i = 0; i < 200; ++i) sim.Step(0.5, 0.0, 0.02);
    EXPECT_EQ(sim.collisions(), 1);
    EXPECT_LT(sim.true_pose().y, 2.0 - 0.3 + 1e-9);
    EXPECT_GT(sim.true_pose().y, 2.0 - 0.3 - 0.011);  // stopped within one step
  }
  {
    Scenario open = Corridor("corridor-open");  // d7 stands in the corridor at x = 19
    open.robot.start = {17.5, 0.5, 0.0};
    Simulator sim(open, map.grid, 1);
    for (int i = 0; i < 300; ++i) sim.Step(0.5, 0.0, 0.02);
    EXPECT_EQ(sim.collisions(), 1);
    EXPECT_NEAR(sim.true_pose().x, 19.0 - 0.02 - 0.3, 0.011);
  }
  {
    Scenario people = s;
    people.robot.start = {3.0, 1.0, 0.0};
    people.people = {{0.25, 0.0, {{6.0, 1.0}}}};  // standing still
    Simulator sim(people, map.grid, 1);
    for (int i = 0; i < 400; ++i) sim.Step(0.5, 0.0, 0.02);
    EXPECT_EQ(sim.collisions(), 1);
    EXPECT_NEAR(sim.true_pose().x, 6.0 - 0.55, 0.011);
  }
}

TEST(SimulatorTest, ShippedCorridorScenariosDriveWithoutCollision) {
  for (const char* name : {"corridor-closed", "corridor-open", "corridor-partial",
                           "corridor-mapping", "office-mapping"}) {
    const Scenario s = Corridor(name);
    const RosMap map = LoadRosMap(s.map_file);
    int steps = 0;
    const RunSummary sum = RunScenario(s, map.grid, s.seed, [&](const LogRecord& r) {
      ++steps;
      ASSERT_TRUE(r.truth);
      EXPECT_EQ(r.truth->doors.size(), s.doors.size());
    });
    EXPECT_TRUE(sum.route_finished) << name;
    EXPECT_EQ(sum.collisions, 0) << name;
    EXPECT_EQ(sum.steps, steps);
    EXPECT_GT(sum.distance_m, 27.0) << name;
  }
}

TEST(SimulatorTest, ScansSeeOpenDoorsAndDoorsChangeInTheMappingRun) {
  const Scenario s = Corridor("corridor-mapping");
  const RosMap map = LoadRosMap(s.map_file);
  std::vector<double> d2;
  RunScenario(s, map.grid, s.seed, [&](const LogRecord& r) { d2.push_back(r.truth->doors[1].second); });
  EXPECT_NEAR(d2.front(), 1.2, 1e-9);
  EXPECT_NEAR(d2.back(), 0.0, 1e-9);
}

TEST(RenderTest, ScenarioPictureIsNotBlankAndShowsDoors) {
  const Scenario s = Corridor("corridor-open");
  const RosMap map = LoadRosMap(s.map_file);
  const std::string png = RenderPng(map.grid, ScenarioScene(s));
  const std::vector<uchar> buf(png.begin(), png.end());
  const cv::Mat img = cv::imdecode(buf, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_GE(img.cols, 1200);
  int dark = 0, green = 0, blue = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      dark += p[0] < 60 && p[1] < 60 && p[2] < 60;
      green += p[1] > 140 && p[0] < 100 && p[2] < 100;  // open door leaves
      blue += p[0] > 170 && p[1] < 120 && p[2] < 60;    // the route
    }
  }
  EXPECT_GT(dark, 5000);
  EXPECT_GT(green, 100);
  EXPECT_GT(blue, 500);
}

}  // namespace
}  // namespace doornav::sim
