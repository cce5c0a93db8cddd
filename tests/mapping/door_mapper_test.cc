#include "mapping/door_mapper.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/door_map_io.h"
#include "core/file_util.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace doornav::mapping {
namespace {

using doornav::testing::RunDoornav;
using doornav::testing::SourcePath;

std::vector<LogRecord> Simulate(const Scenario& s, const OccupancyGrid& grid) {
  std::vector<LogRecord> log;
  sim::RunScenario(s, grid, s.seed, [&](const LogRecord& r) { log.push_back(r); });
  return log;
}

DoorMapper MapLog(const std::vector<LogRecord>& log, const OccupancyGrid& truth,
                  const MapperOptions& o = {}) {
  DoorMapper m(truth.MinCorner(), truth.MaxCorner(), o);
  for (const LogRecord& r : log) m.AddScan(r.truth->pose * r.robot_T_laser, r.scan);
  return m;
}

double SpuriousFraction(const OccupancyGrid& ours, const OccupancyGrid& truth) {
  long occupied = 0, spurious = 0;
  for (int i = 0; i < ours.width() * ours.height(); ++i) {
    if (ours.State(i) != CellState::kOccupied) continue;
    ++occupied;
    spurious += truth.StateAt(ours.CellToWorld({i % ours.width(), i / ours.width()})) == CellState::kFree;
  }
  return occupied ? double(spurious) / occupied : 1.0;
}

TEST(DoorMapperTest, MeasurementsInTransientCellsAreDynamicAndDoNotMark) {
  // A 4 m room seen from its middle: free space becomes transient; a board
  // that then appears in it is dynamic and leaves the cells free.
  OccupancyGrid truth(80, 80, 0.05, Pose2());
  MapperOptions o;
  DoorMapper m(Vec2(0, 0), Vec2(4, 4), o);
  LaserScan scan;
  scan.angle_min_rad = -M_PI / 4;
  scan.angle_increment_rad = (M_PI / 2) / 90;
  scan.range_max_m = 30.0;
  scan.ranges_m.assign(91, 0.0f);
  const Pose2 laser(0.5, 2.0, 0.0);
  auto set_wall = [&](double x) {
    for (int i = 0; i < 91; ++i) {
      const double a = scan.BeamAngle(i);
      const double r = (x - laser.x) / std::cos(a);
      const double y = laser.y + r * std::sin(a);
      scan.ranges_m[i] = (y > 0.05 && y < 3.95) ? static_cast<float>(r) : 30.0f;
    }
  };
  set_wall(3.5);
  for (int k = 0; k < 10; ++k) m.AddScan(laser, scan);
  EXPECT_EQ(m.stats().dynamic_points, 0);
  const CellIndex mid = m.grid().WorldToCell({2.0, 2.0});
  EXPECT_EQ(m.grid().State(mid), CellState::kFree);
  EXPECT_EQ(m.grid().State(m.grid().WorldToCell({3.52, 2.0})), CellState::kOccupied);
  set_wall(2.0);  // something appears at x = 2 where all was free
  m.AddScan(laser, scan);
  EXPECT_GT(m.stats().dynamic_points, 20);
  EXPECT_EQ(m.grid().State(m.grid().WorldToCell({2.02, 2.0})), CellState::kFree);
}

TEST(DoorMapperTest, StaticWorldWithAWalkingPersonMapsCleanlyAndHasNoDoors) {
  Scenario s = LoadScenario(SourcePath("maps/corridor-closed.scenario.json"));
  s.doors.clear();
  s.people = {{0.25, 0.6, {{4.0, 0.4}, {20.0, 0.4}}}};
  const RosMap truth = LoadRosMap(s.map_file);
  const DoorMapper m = MapLog(Simulate(s, truth.grid), truth.grid);
  const DoorMap dm = m.Finish();
  EXPECT_TRUE(dm.doors.empty());
  EXPECT_LT(SpuriousFraction(dm.grid, truth.grid), 0.01);
  // The walls are there: the corridor's north wall at x = 10.
  EXPECT_EQ(dm.grid.StateAt({10.0, 2.02}), CellState::kOccupied);
  EXPECT_GT(m.stats().dynamic_points, 0);  // the person was seen as dynamic
}

TEST(DoorMapperTest, MappingRunFindsADoorThatMovedInViewAndNoFalseDoors) {
  const Scenario s = LoadScenario(SourcePath("maps/corridor-mapping.scenario.json"));
  const RosMap truth = LoadRosMap(s.map_file);
  const DoorMap dm = MapLog(Simulate(s, truth.grid), truth.grid).Finish();
  // d8 swings into the corridor and moves (0.5 -> 0 rad) while in view.
  const Door& d8 = s.doors[7].door;
  ASSERT_EQ(d8.id, "d8");
  int matched = 0, false_doors = 0;
  for (const Door& d : dm.doors) {
    bool is_true = false;
    for (const ScenarioDoor& t : s.doors) is_true |= (t.door.hinge - d.hinge).norm() < 0.15;
    false_doors += !is_true;
    if ((d.hinge - d8.hinge).norm() < 0.15) {
      ++matched;
      EXPECT_NEAR(d.length_m, d8.length_m, 0.1);
      EXPECT_NEAR(std::abs(d.opening_max_rad - d.opening_min_rad), 0.5, 0.1);
    }
  }
  EXPECT_EQ(matched, 1);
  EXPECT_EQ(false_doors, 0);
}

TEST(DoorMapperTest, MapCommandWritesLoadableFilesAndAReport) {
  const std::string dir = ::testing::TempDir() + "doornav_map_cmd";
  const std::string log = dir + "_run.jsonl";
  ASSERT_EQ(RunDoornav("simulate " + SourcePath("maps/corridor-mapping.scenario.json") + " --out " + log).code, 0);
  const auto r = RunDoornav("map " + log + " --out " + dir + "/m --truth " +
                            SourcePath("maps/corridor-mapping.scenario.json") + " --json " + dir + "/r.json");
  ASSERT_EQ(r.code, 0) << r.out;
  const DoorMap dm = LoadDoorMap(dir + "/m.doors.json");
  EXPECT_EQ(dm.map_file, "m.yaml");
  EXPECT_GT(dm.grid.width(), 100);
  const auto report = nlohmann::json::parse(ReadFile(dir + "/r.json"));
  for (const char* key : {"true_doors", "detectable_doors", "matched", "missed", "false_doors",
                          "hinge_error_m", "length_error_m", "range_error_rad",
                          "spurious_occupied_fraction"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  EXPECT_EQ(report["true_doors"], 10);
  EXPECT_EQ(RunDoornav("map /nonexistent.jsonl --out " + dir + "/x").code, 2);
}

}  // namespace
}  // namespace doornav::mapping
