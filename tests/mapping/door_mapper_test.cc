#include "mapping/door_mapper.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/door_map_io.h"
#include "core/file_util.h"
#include "core/geometry.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "mapping/evaluation.h"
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

// The whole log, as `doornav map` does (two passes unless o.two_pass is off).
DoorMapper MapLog(const std::vector<LogRecord>& log, const OccupancyGrid& truth,
                  const MapperOptions& o = {}) {
  DoorMapper m(truth.MinCorner(), truth.MaxCorner(), o);
  m.MapAll(log);
  return m;
}

struct MappedWorld {
  Scenario scenario;
  RosMap truth;
  std::vector<LogRecord> log;
  DoorMap map;
  MappingEvaluation eval;
};

// The registration error the issue mimics: 2 cm and 0.5 deg of Gaussian
// noise on every pose.
MapperOptions WithPoseNoise() {
  MapperOptions o;
  o.pose_noise_xy_m = 0.02;
  o.pose_noise_theta_rad = 0.0087;
  return o;
}

// With pose noise and the registration this mapper had before (60 beams, a
// gain of 0.1 and a prior of 0.05 per beam), which left most noisy poses
// where they were: its maps carry most of the noise. The rules for what
// registration error does to a map were found with it, and the tests show
// them with it; the registration now leaves less error to show them on.
MapperOptions WithPoseNoiseCoarselyRegistered() {
  MapperOptions o = WithPoseNoise();
  o.match_beams = 60;
  o.match_min_gain = 0.1;
  o.match_prior_weight = 0.05;
  return o;
}

// And with returns marked along the beam (MapperOptions::mark_normal_beams
// 0), as when the finished grid's own layer and the wider cut were found:
// marks along the surface's normal leave fewer cells for them to mend.
MapperOptions WithPoseNoiseCoarselyRegisteredMarkedAlongBeams() {
  MapperOptions o = WithPoseNoiseCoarselyRegistered();
  o.mark_normal_beams = 0;
  return o;
}

// Simulates the scenario's log and maps it, evaluated against its truth.
MappedWorld MapScenario(Scenario scenario, const MapperOptions& o) {
  MappedWorld w{std::move(scenario), {}, {}, {}, {}};
  w.truth = LoadRosMap(w.scenario.map_file);
  w.log = Simulate(w.scenario, w.truth.grid);
  w.map = MapLog(w.log, w.truth.grid, o).Finish();
  w.eval = Evaluate(w.map, w.scenario, w.truth.grid, w.log, o.min_angle_diff_rad);
  return w;
}

MappedWorld MapWorld(const std::string& scenario, const MapperOptions& o = {}) {
  return MapScenario(LoadScenario(SourcePath(scenario)), o);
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

TEST(DoorMapperTest, MaxRangeBeamsClearUpToAKnownWallButNotThroughIt) {
  // A wall at x = 3.5 is mapped; then its beams return nothing (a dark
  // surface): they clear the room in front of it, the wall stays.
  DoorMapper m(Vec2(0, 0), Vec2(6, 4));
  LaserScan scan;
  scan.angle_min_rad = -0.2;
  scan.angle_increment_rad = 0.4 / 20;
  scan.range_max_m = 30.0;
  const Pose2 laser(0.5, 2.01, 0.0);
  scan.ranges_m.resize(21);
  for (int i = 0; i < 21; ++i) scan.ranges_m[i] = static_cast<float>(3.0 / std::cos(scan.BeamAngle(i)));
  for (int k = 0; k < 5; ++k) m.AddScan(laser, scan);
  // On the middle beam's row of cells.
  const Vec2 wall(3.52, 2.01), behind(4.5, 2.01), room(2.0, 2.01);
  ASSERT_EQ(m.grid().StateAt(wall), CellState::kOccupied);
  std::fill(scan.ranges_m.begin(), scan.ranges_m.end(), 30.0f);
  for (int k = 0; k < 20; ++k) m.AddScan(laser, scan);
  EXPECT_EQ(m.grid().StateAt(wall), CellState::kOccupied);
  EXPECT_EQ(m.grid().StateAt(behind), CellState::kUnknown);
  EXPECT_EQ(m.grid().StateAt(room), CellState::kFree);
  // Without the wall they clear (up to max_range_clear_m).
  DoorMapper empty(Vec2(0, 0), Vec2(6, 4));
  for (int k = 0; k < 5; ++k) empty.AddScan(laser, scan);
  EXPECT_EQ(empty.grid().StateAt(behind), CellState::kFree);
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

// The targets on both shipped mapping worlds, with and without pose
// noise (2 cm / 0.5 deg on every pose): every detectable door matched, no
// false door, hinge and length within 5 cm, spurious occupied cells at most
// 1 %.
struct WorldCase {
  const char* scenario;
  bool noise;
};

void PrintTo(const WorldCase& c, std::ostream* os) { *os << c.scenario << (c.noise ? " with pose noise" : ""); }

class MappingWorldTest : public ::testing::TestWithParam<WorldCase> {};

TEST_P(MappingWorldTest, EveryDetectableDoorMatchedNoFalseDoorErrorsWithinFiveCentimetres) {
  const MappedWorld w = MapWorld(GetParam().scenario, GetParam().noise ? WithPoseNoise() : MapperOptions{});
  EXPECT_GE(w.eval.detectable_doors, 6);
  EXPECT_EQ(w.eval.missed, 0);
  EXPECT_EQ(w.eval.false_doors, 0);
  for (const DoorRow& row : w.eval.doors) {
    if (row.detectable) {
      EXPECT_FALSE(row.found.empty()) << row.id;
    }
    if (row.found.empty()) continue;
    EXPECT_LE(row.hinge_error_m, 0.05) << row.id;
    EXPECT_LE(row.length_error_m, 0.05) << row.id;
    EXPECT_LE(row.range_error_rad, 0.1) << row.id;
    // Doors seen only open (d3, d6) too: the closed heading is where the wall lines up.
    EXPECT_LE(row.closed_heading_error_rad, 0.1) << row.id;
  }
  EXPECT_LE(w.eval.spurious_occupied_fraction, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Worlds, MappingWorldTest,
                         ::testing::Values(WorldCase{"maps/corridor-mapping.scenario.json", false},
                                           WorldCase{"maps/corridor-mapping.scenario.json", true},
                                           WorldCase{"maps/office-mapping.scenario.json", false},
                                           WorldCase{"maps/office-mapping.scenario.json", true}),
                         [](const auto& info) {
                           std::string name = info.param.scenario;
                           name = name.substr(5, name.find('.') - 5);
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name + (info.param.noise ? "_pose_noise" : "");
                         });

// A world of maps/make_worlds.py --random SEED, written to the test's
// temporary directory, mapped as MapWorld maps a shipped one.
// rotate_deg (whole degrees) turns the building (make_worlds.py --rotate).
MappedWorld MapRandomWorld(int seed, const MapperOptions& o = {}, int rotate_deg = 0) {
  const std::string name =
      "random-" + std::to_string(seed) + (rotate_deg ? "-rot" + std::to_string(rotate_deg) : std::string());
  const std::string dir = ::testing::TempDir() + "doornav_" + name;
  std::filesystem::create_directories(dir);
  const std::string cmd = "python3 " + SourcePath("maps/make_worlds.py") + " --random " + std::to_string(seed) +
                          " --rotate " + std::to_string(rotate_deg) + " --out " + dir + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return MapScenario(LoadScenario(dir + "/" + name + ".scenario.json"), o);
}

// The largest of one error (a DoorRow member) over the doors found.
double WorstError(const MappingEvaluation& e, double DoorRow::*error) {
  double worst = 0.0;
  for (const DoorRow& row : e.doors) {
    if (!row.found.empty()) worst = std::max(worst, row.*error);
  }
  return worst;
}

// The row of the true door `id`.
DoorRow RowOf(const MappingEvaluation& e, const std::string& id) {
  for (const DoorRow& row : e.doors) {
    if (row.id == id) return row;
  }
  ADD_FAILURE() << "no door " << id;
  return DoorRow{};
}

// The targets on one world: every detectable door matched, no false
// door, hinges and lengths within 5 cm, spurious cells at most 1 %.
void ExpectEveryTarget(const MappingEvaluation& e) {
  EXPECT_EQ(e.missed, 0);
  EXPECT_EQ(e.false_doors, 0);
  EXPECT_LE(WorstError(e, &DoorRow::hinge_error_m), 0.05);
  EXPECT_LE(WorstError(e, &DoorRow::length_error_m), 0.05);
  EXPECT_LE(e.spurious_occupied_fraction, 0.01);
}

// Two maps of one log with the same doors: hinges and lengths equal (a
// rule of the finished grid alone leaves the detector's doors as they are).
void ExpectSameDoors(const DoorMap& a, const DoorMap& b) {
  ASSERT_EQ(a.doors.size(), b.doors.size());
  for (size_t k = 0; k < a.doors.size(); ++k) {
    EXPECT_EQ(a.doors[k].hinge, b.doors[k].hinge) << k;
    EXPECT_EQ(a.doors[k].length_m, b.doors[k].length_m) << k;
  }
}

// One true door of a world: detectable, found, hinge and length within 5 cm.
void ExpectFoundWithinFiveCentimetres(const MappingEvaluation& e, const std::string& id) {
  const DoorRow row = RowOf(e, id);
  EXPECT_TRUE(row.detectable) << id;
  EXPECT_FALSE(row.found.empty()) << id;
  EXPECT_LT(row.hinge_error_m, 0.05) << id;
  EXPECT_LT(row.length_error_m, 0.05) << id;
}

TEST(DoorMapperTest, APieceOfWallAtTheHingeIsNotALeafAngle) {
  // Doors seen only open, at two angles, with the wall behind the hinge in
  // view: a leaf-long piece of that wall seen from the hinge is a candidate
  // angle ~2.5 rad from the leaf's. In random-42 the wall's face, a few
  // centimetres in front of the hinge, was tested for running on along the
  // line from the hinge (which leaves the wall) instead of its own; in
  // random-78 the piece, between two doorways, came with the leaf's own
  // angle in 4 of 40 scans (max_shared_scans 0.1 took it). Either way the
  // hinge moved 5-9 cm, the closed heading was the wall's and the wall was
  // cut out of the grid.
  for (const int seed : {42, 78}) {
    const MappedWorld w = MapRandomWorld(seed);
    EXPECT_EQ(w.eval.missed, 0) << seed;
    EXPECT_EQ(w.eval.false_doors, 0) << seed;
    for (const DoorRow& row : w.eval.doors) {
      if (row.found.empty()) continue;
      EXPECT_LE(row.hinge_error_m, 0.05) << seed << " " << row.id;
      EXPECT_LE(row.length_error_m, 0.05) << seed << " " << row.id;
      // (The wall's heading was 0.7-0.8 rad off; random-78's r3, never
      // seen nearer closed than 0.11 rad, has its closed heading that far off.)
      EXPECT_LE(row.closed_heading_error_rad, 0.3) << seed << " " << row.id;
    }
  }
  // (With the hidden rest of leaves read as leaf views, or with the swap of
  // angles seen together, or with pieces of wall as wall edges through the
  // hinge, the hinge stays within 1 cm even so: the rule is checked with
  // all three off.)
  MapperOptions lenient;
  lenient.max_shared_scans = 0.1;
  lenient.hidden_leaf_rest = false;
  lenient.swap_by_closed_score = false;
  lenient.wall_pieces_as_wall_edges = false;
  lenient.held_cells_min_fraction = 0;  // (the held-cells rule sets this right too)
  EXPECT_GT(WorstError(MapRandomWorld(78, lenient).eval, &DoorRow::hinge_error_m), 0.05);
}

TEST(DoorMapperTest, TheWallBehindTheHingeComesAfterTheLeafsViews) {
  // random-65's r4 with pose noise, never seen closed: the wall behind its
  // hinge, as wall edges through it, is seen in more scans than the leaf at
  // its second angle, and was taken first; the leaf's angle then shared
  // scans with it and was dropped, so the wall's heading became the closed
  // one and the hinge moved toward it.
  const MappedWorld w = MapRandomWorld(65, WithPoseNoise());
  ExpectEveryTarget(w.eval);
  for (const DoorRow& row : w.eval.doors) EXPECT_LE(row.closed_heading_error_rad, 0.1) << row.id;
  // (Swapping an angle for one seen together with it when the door then
  // lines up with its wall, alone, also mends it, and so do pieces of wall
  // as wall edges through the hinge: both are off here too.)
  MapperOptions by_count = WithPoseNoise();
  by_count.rank_by_leaf_views = false;
  by_count.swap_by_closed_score = false;
  by_count.wall_pieces_as_wall_edges = false;
  EXPECT_GT(WorstError(MapRandomWorld(65, by_count).eval, &DoorRow::hinge_error_m), 0.05);
}

TEST(DoorMapperTest, OfTwoAnglesSeenTogetherTheOneThatLinesUpTheDoorIsTheLeaf) {
  // random-191's r1 is hinged 1 m from the corridor's end and never seen
  // closed: the wall behind its hinge is a leaf-long polygon edge, seen in
  // more scans than the leaf's second angle and together with it. Taken
  // first, it became the closed angle, 3.1 rad off, and moved the hinge.
  const MappedWorld w = MapRandomWorld(191);
  ExpectEveryTarget(w.eval);
  for (const DoorRow& row : w.eval.doors) {
    if (!row.found.empty()) {
      EXPECT_LE(row.closed_heading_error_rad, 0.1) << row.id;
    }
  }
  // (Pieces of wall as wall edges through the hinge, alone, also mend it:
  // off here too.)
  MapperOptions first_stays;
  first_stays.swap_by_closed_score = false;
  first_stays.wall_pieces_as_wall_edges = false;
  first_stays.held_cells_min_fraction = 0;  // (the held-cells rule sets this right too)
  EXPECT_GT(WorstError(MapRandomWorld(191, first_stays).eval, &DoorRow::hinge_error_m), 0.05);
}

TEST(DoorMapperTest, AnAngleTheDoorLinesUpWorseWithIsLeftOut) {
  // random-429 turned 30 deg: r5 is seen open at 0.89 and 1.53 rad, never
  // closed, and the 1.06 m of wall between its hinge and the next doorway's
  // is seen from the corridor as leaf-length polygon edges ending in that
  // doorway, never with the leaf. Taken as a third angle, 2.25 rad from the
  // first, it made the range's far extreme; the closed heading came out
  // 0.91 rad off, the length 0.23 m, and 18 cells of the pier were cut
  // out. Without it the door lines up with its wall beyond its first
  // angle, as it stands.
  const MappedWorld w = MapRandomWorld(429, {}, 30);
  ExpectFoundWithinFiveCentimetres(w.eval, "r5");
  EXPECT_LE(RowOf(w.eval, "r5").closed_heading_error_rad, 0.1);
  EXPECT_LE(RowOf(w.eval, "r5").range_error_rad, 0.1);
  ExpectEveryTarget(w.eval);
  MapperOptions kept;
  kept.drop_by_closed_score = false;
  kept.held_cells_min_fraction = 0;  // (the held-cells rule sets this right too)
  kept.wall_heading_max_turn_rad = 0;  // (and the wall's line turns it 0.48 rad back)
  const DoorRow without = RowOf(MapRandomWorld(429, kept, 30).eval, "r5");
  EXPECT_GT(without.length_error_m, 0.1);
  EXPECT_GT(without.closed_heading_error_rad, 0.5);
  // The angles left must still make a door: random-275's r5 (pose noise),
  // seen open in 9 views and closed in 40, with one view each of its swing
  // between, keeps its open angle (hinge 13 mm off; left out, 27 mm, the
  // range then made by the swing's single views).
  const DoorRow r5 = RowOf(MapRandomWorld(275, WithPoseNoise()).eval, "r5");
  EXPECT_FALSE(r5.found.empty());
  EXPECT_LT(r5.hinge_error_m, 0.02);
}

TEST(DoorMapperTest, AStrayAngleOfTwoViewsBarelyMovesTheHinge) {
  // random-155's r1: besides its two angles (128 and 216 views) a third of 2
  // dynamic views, beyond its range, whose lines pass 6 cm from the hinge.
  // Weighed as much as each of the others, it moved the hinge 5 cm.
  auto r1_hinge_error = [](const MappedWorld& w) {
    const DoorRow r1 = RowOf(w.eval, "r1");
    return r1.found.empty() ? 1.0 : r1.hinge_error_m;
  };
  const MappedWorld w = MapRandomWorld(155);
  ExpectEveryTarget(w.eval);
  EXPECT_LE(r1_hinge_error(w), 0.02);
  MapperOptions alike;
  alike.angle_weight_exponent = 0.0;
  EXPECT_GT(r1_hinge_error(MapRandomWorld(155, alike)), 0.04);
}

TEST(DoorMapperTest, TheHiddenRestOfALeafIsNoWallAndGivesNoLength) {
  // random-190's r2 (0.9 m) stood open, seen over 0.51-0.67 m in 5 of its 6
  // views there, the rest hidden behind its frame and mapped occupied.
  auto r2 = [](const MappedWorld& w) { return RowOf(w.eval, "r2"); };
  const MappedWorld w = MapRandomWorld(190);
  ExpectEveryTarget(w.eval);
  EXPECT_FALSE(r2(w).found.empty());
  // Taken for a piece of wall (the wall test alone), those views leave the
  // door one angle: missed. (The leaf seen swinging, FindSwing, then gives
  // the second angle alone, and so do pieces of wall as wall edges through
  // the hinge: both off too.)
  MapperOptions wall_test;
  wall_test.hidden_leaf_rest = false;
  wall_test.swing_min_views = 0;
  wall_test.wall_pieces_as_wall_edges = false;
  EXPECT_TRUE(r2(MapRandomWorld(190, wall_test)).found.empty());
  // Read for its length, they make it 0.64 m. (None of them was seen to its
  // end in its own scan either, which alone also keeps them out.)
  MapperOptions every_view;
  every_view.length_from_free_ends = false;
  every_view.free_past_in_own_scan = false;
  const DoorRow short_leaf = r2(MapRandomWorld(190, every_view));
  ASSERT_FALSE(short_leaf.found.empty());
  EXPECT_GT(short_leaf.length_error_m, 0.2);
}

TEST(DoorMapperTest, OfTheWallsOnEitherSideOfTheHingeTheLeafsIsTheOneOnceSeenFree) {
  // random-222's r3 (draw 1) stood open, then closed in its wall's line.
  // The wall on either side of its hinge came as edges through it, the wall
  // beyond the hinge in one polygon edge more, and was taken for the closed
  // leaf: the wall was cut out and the leaf left in. The doorway's cells
  // were seen free while the door stood open; the wall's never were.
  const MapperOptions noisy = WithPoseNoise();
  // (Pieces of wall as wall edges through the hinge, alone, also mend it:
  // off here too.)
  MapperOptions by_views = noisy;
  by_views.rank_ever_free_first = false;
  by_views.wall_pieces_as_wall_edges = false;
  by_views.held_cells_min_fraction = 0;  // (the held-cells rule sets this right too)
  const MappedWorld w = MapRandomWorld(222, noisy);
  EXPECT_LT(RowOf(w.eval, "r3").closed_heading_error_rad, 0.1);
  ExpectEveryTarget(w.eval);
  const MappedWorld wrong = MapRandomWorld(222, by_views);
  EXPECT_GT(RowOf(wrong.eval, "r3").closed_heading_error_rad, 3.0);
  EXPECT_GT(wrong.eval.spurious_occupied_fraction, 0.01);
}

TEST(DoorMapperTest, AWallOnceSeenFreeInAFewCellsIsNoDoorwayBesideOneSeenFreeInMore) {
  // random-435 turned 30 deg, draw 1: r5 stood open, then closed in its
  // wall's line. Its doorway was seen free in 4-5 of the cells counted, the
  // wall behind its hinge in 2 (pose noise); both counted as once free, and
  // the wall, seen in more leaf views, was taken for the closed leaf.
  const MappedWorld w = MapRandomWorld(435, WithPoseNoise(), 30);
  EXPECT_LT(RowOf(w.eval, "r5").closed_heading_error_rad, 0.1);
  ExpectEveryTarget(w.eval);
  MapperOptions any_count = WithPoseNoise();
  any_count.ever_free_fraction = 0.0;
  any_count.held_cells_min_fraction = 0;  // (the held-cells rule sets this right too)
  const MappedWorld wrong = MapRandomWorld(435, any_count, 30);
  EXPECT_GT(RowOf(wrong.eval, "r5").closed_heading_error_rad, 3.0);
  EXPECT_GT(wrong.eval.spurious_occupied_fraction, 0.02);  // the leaf left in
}

TEST(DoorMapperTest, ALeafThatSwungIntoCellsNoBeamHadReachedIsNoWall) {
  // random-477's r1 and random-469's r2 open away from the corridor and
  // swung further open, behind where they had stood, into cells no beam had
  // reached: the leaf's new angle is static in the grid. Near the hinge it
  // lies within 2 cells of the old angle's dynamic lines for a quarter of a
  // metre, and those were taken for a wall seen with registration error
  // (MapperOptions::wall_search_cells 2): the door was missed in every run
  // and its leaf stayed in the grid.
  for (const auto& [seed, id] : {std::pair<int, const char*>{477, "r1"}, {469, "r2"}}) {
    const MappedWorld w = MapRandomWorld(seed);
    ExpectFoundWithinFiveCentimetres(w.eval, id);
    ExpectEveryTarget(w.eval);
    MapperOptions wider;
    wider.wall_search_cells = 2;
    const MappedWorld missed = MapRandomWorld(seed, wider);
    EXPECT_TRUE(RowOf(missed.eval, id).found.empty()) << seed;
    EXPECT_GT(missed.eval.spurious_occupied_fraction, 0.01) << seed;
  }
}

TEST(DoorMapperTest, AnAngleWithDynamicViewsMayTakeTheWallBehindTheHingesPlace) {
  // random-428 turned 45 deg, draw 1: r3's second angle has 5 dynamic
  // views, the wall behind its hinge none but more leaf views; the wall was
  // taken first, the leaf's angle (seen with it) left out and not weighed
  // for a swap, and the closed heading was the wall's.
  const MappedWorld w = MapRandomWorld(428, WithPoseNoise(), 45);
  ExpectFoundWithinFiveCentimetres(w.eval, "r3");
  EXPECT_LT(RowOf(w.eval, "r3").closed_heading_error_rad, 0.1);
  ExpectEveryTarget(w.eval);
  MapperOptions static_only = WithPoseNoise();
  static_only.swap_dynamic_by_closed_score = false;
  static_only.held_cells_min_fraction = 0;  // (the held-cells rule sets this right too)
  EXPECT_GT(RowOf(MapRandomWorld(428, static_only, 45).eval, "r3").closed_heading_error_rad, 3.0);
}

TEST(DoorMapperTest, NoHingeWhereAnotherDoorsLeafSwung) {
  // random-455, draw 1: a person walked through r4's open leaf, and lines
  // from the leaf's free end made a door there, 0.68 m from r4's hinge and
  // on its leaf's most open angle.
  const MappedWorld w = MapRandomWorld(455, WithPoseNoise());
  ExpectEveryTarget(w.eval);
  MapperOptions anywhere = WithPoseNoise();
  anywhere.swept_hinge_margin_m = 0.0;
  const MappedWorld two = MapRandomWorld(455, anywhere);
  EXPECT_EQ(two.eval.false_doors, 1);
  EXPECT_EQ(two.map.doors.size(), w.map.doors.size() + 1);
}

TEST(DoorMapperTest, AClosedFlushLeafSeenInAFewScansIsAnAngleBesideOneThatMovedMuch) {
  // random-417's r1 stood closed flush in the corridor's end wall, seen
  // reaching its hinge in 5 scans at the log's start, then open into the
  // corridor in about 90 (its closed cells hidden behind it, held occupied
  // in the grid). Its closed lines run on into the frame and the end wall:
  // wall pieces, which made no hinge hypothesis, and an angle of wall edges
  // in fewer than min_wall_edge_scans scans.
  const MappedWorld w = MapRandomWorld(417);
  ExpectFoundWithinFiveCentimetres(w.eval, "r1");
  ExpectEveryTarget(w.eval);
  MapperOptions many_scans;
  many_scans.few_wall_edges_min_dynamic = 0;
  MapperOptions no_piece_hypotheses;
  no_piece_hypotheses.wall_piece_flush_hypotheses = false;
  for (const MapperOptions& o : {many_scans, no_piece_hypotheses}) {
    const MappedWorld missed = MapRandomWorld(417, o);
    EXPECT_TRUE(RowOf(missed.eval, "r1").found.empty());
    EXPECT_GT(missed.eval.spurious_occupied_fraction, 0.01);
  }
  // Not so an angle along whose cells beams once passed: the room's face of
  // random-414's r3, a recessed door never seen closed, in 8 scans apart
  // from its open angle (turned 30 deg, draw 2), which pulled the hinge 10
  // cm along the wall.
  MapperOptions draw2 = WithPoseNoise();
  draw2.seed = 2;
  ExpectFoundWithinFiveCentimetres(MapRandomWorld(414, draw2, 30).eval, "r3");
  // And the pieces' hypotheses come after the wall edges' (random-389's
  // r2, draw 2: its flush hypothesis, joined by theirs, moved 7 cm, to
  // where its open angle, seen in 3 scans, was not gathered).
  ExpectFoundWithinFiveCentimetres(MapRandomWorld(389, draw2).eval, "r2");
}

TEST(DoorMapperTest, WallEdgesAcrossAnOpenDoorwayAreNoClosedLeaf) {
  // random-527's r6 stood at -1.34 rad, then at -0.41 (seen -0.54..-0.41:
  // not detectable). Seen from far along the corridor while it stood open,
  // the scans' polygon ran straight across its doorway, near frame to far
  // jamb: wall edges through the hinge in 25 scans, none of which had a
  // return in the doorway. They run along the corridor's face of the wall:
  // as the closed angle, they placed the hinge where the leaf's line (its
  // one angle) crosses that face, 15 cm off.
  const MappedWorld w = MapRandomWorld(527);
  const DoorRow r6 = RowOf(w.eval, "r6");
  EXPECT_FALSE(r6.detectable);
  EXPECT_TRUE(r6.found.empty());
  ExpectEveryTarget(w.eval);
  MapperOptions off;
  off.wall_edge_min_return_fraction = 0.0;
  EXPECT_GT(RowOf(MapRandomWorld(527, off).eval, "r6").hinge_error_m, 0.1);
  // random-535's r3, never closed (seen 0.94..1.16 rad), with draw 3: 3
  // such edges, 2.2 rad from its open angle, the hinge 11 cm off (17 of
  // them, 7 cm, with no noise).
  MapperOptions draw3 = WithPoseNoise();
  draw3.seed = 3;
  const MappedWorld noisy = MapRandomWorld(535, draw3);
  EXPECT_TRUE(RowOf(noisy.eval, "r3").found.empty());
  ExpectEveryTarget(noisy.eval);
}

TEST(DoorMapperTest, TheWallBehindAHingeIsNoClosedFlushLeafForAHypothesis) {
  // random-470's r6 turned 45 deg is seen at one angle only (not
  // detectable). With pose noise (draw 1) its dynamic lines meet the wall
  // behind its hinge, a wall piece, 2.5 rad away; as a flush hypothesis
  // joined with the wall edges' (before the pieces' hypotheses were a kind
  // of their own) that made a door of its angle and the wall, 19 cm off its
  // hinge. (With the kinds apart, the bound at pi makes no false door here
  // either; the bound stays, for the reason MapperOptions gives.)
  const MappedWorld w = MapRandomWorld(470, WithPoseNoise(), 45);
  EXPECT_EQ(w.eval.false_doors, 0);
  EXPECT_EQ(w.eval.missed, 0);
  MapperOptions any_turn = WithPoseNoise();
  any_turn.wall_piece_max_turn_rad = M_PI;
  EXPECT_EQ(MapRandomWorld(470, any_turn, 45).eval.false_doors, 0);
}

TEST(DoorMapperTest, DynamicLinesThatRunPastTheFrameDoNotPlaceTheHingeAlone) {
  // random-240's r1 is flush with its wall. Two dynamic lines at its closed
  // angle run 0.3 m past its frame along the wall's face, tilted 0.06 rad
  // from the 125 wall edges through the hinge, and the hinge was fitted to
  // them alone (their direction differs from the static lines', as a
  // polygon edge bridging a leaf and its wall's face would).
  const MappedWorld w = MapRandomWorld(240);
  ExpectFoundWithinFiveCentimetres(w.eval, "r1");
  EXPECT_LT(RowOf(w.eval, "r1").hinge_error_m, 0.02);
  ExpectEveryTarget(w.eval);
  MapperOptions untested;
  untested.wall_end_m = 0.0;
  EXPECT_GT(RowOf(MapRandomWorld(240, untested).eval, "r1").hinge_error_m, 0.08);
}

TEST(DoorMapperTest, TheWallsFarFaceThroughTheHingeDoesNotPlaceIt) {
  // random-414's r3 is recessed in its wall, its hinge near the room's
  // face, and seen open in the room only (0.78 rad, and one view of its
  // swing at 0.97). The corridor's face, 6 cm from the hinge, runs through
  // it as wall edges in 35 scans, seen from the corridor.
  const MappedWorld w = MapRandomWorld(414);
  ExpectFoundWithinFiveCentimetres(w.eval, "r3");
  EXPECT_LT(RowOf(w.eval, "r3").hinge_error_m, 0.03);
  ExpectEveryTarget(w.eval);
  MapperOptions every_face;
  every_face.fit_far_faces = true;
  // (Those edges also run across its open doorway, no return there:
  // wall_edge_min_return_fraction keeps them out of the fit as well.)
  every_face.wall_edge_min_return_fraction = 0.0;
  const DoorRow pulled = RowOf(MapRandomWorld(414, every_face).eval, "r3");
  ASSERT_FALSE(pulled.found.empty());
  EXPECT_GT(pulled.hinge_error_m, 0.06);
}

TEST(DoorMapperTest, ADoorsTwoAnglesAreEachSeenInMoreThanOneView) {
  // random-301: views of r2's leaf that do not reach its hinge cross, at
  // its free end, one dynamic line 0.62 rad away; that one line made a
  // second angle and a false door there.
  MapperOptions one_view;
  one_view.min_angle_views = 1;
  const MappedWorld w = MapRandomWorld(301);
  EXPECT_EQ(w.eval.false_doors, 0);
  EXPECT_EQ(w.eval.missed, 0);
  EXPECT_EQ(MapRandomWorld(301, one_view).eval.false_doors, 1);
}

TEST(DoorMapperTest, ALeafSeenSwingingGivesTheAngleItSwungFrom) {
  // random-313's r3 stood open at 1.53 rad, out of view, and swung to
  // 0.44 rad as the robot passed: its leaf was seen in three scans in a row
  // at 0.93, 0.73 and 0.53 rad, one view each, then at 0.44 rad to the end.
  MapperOptions no_swing;
  no_swing.swing_min_views = 0;
  const MappedWorld w = MapRandomWorld(313);
  ExpectFoundWithinFiveCentimetres(w.eval, "r3");
  EXPECT_EQ(w.eval.false_doors, 0);
  EXPECT_TRUE(RowOf(MapRandomWorld(313, no_swing).eval, "r3").found.empty());
}

TEST(DoorMapperTest, ALeafSeenSwingingInPolygonEdgesAloneHasAHinge) {
  // random-314's r1 stood at 0.52 rad, then at 1.06 in cells never seen
  // before: no cell of it turned transient, no dynamic line met at its
  // hinge, only the scans' polygon edges saw it, swinging too (draw 1).
  const MapperOptions noisy = WithPoseNoise();
  MapperOptions dynamic_only = noisy;
  dynamic_only.swing_hypotheses = false;
  // (With the wall test 2 cells wide, as when the rule was found: 1 keeps
  // more dynamic lines, and those find the door without the rule.)
  dynamic_only.wall_search_cells = 2;
  const MappedWorld w = MapRandomWorld(314, noisy);
  ExpectFoundWithinFiveCentimetres(w.eval, "r1");
  EXPECT_EQ(w.eval.false_doors, 0);
  EXPECT_TRUE(RowOf(MapRandomWorld(314, dynamic_only).eval, "r1").found.empty());
}

TEST(DoorMapperTest, AClosedFlushLeafSeenAsAPieceOfWallIsAWallEdgeThroughTheHinge) {
  // random-262's r3, by the corridor's start, stood closed in its wall's
  // line for the log's first 23 scans and open later. Its closed views are
  // polygon edges that run on into the wall past its far end (pieces of
  // wall, no leaf views), and the wall edges through its hinge there were
  // seen in 4 scans, too few for an angle of wall edges alone. (Unless
  // another angle moved much, few_wall_edges_min_dynamic: that finds r3
  // from those 4 scans as well, so the mutation runs without it, as when
  // this rule was found.)
  MapperOptions leaves_only;
  leaves_only.wall_pieces_as_wall_edges = false;
  leaves_only.few_wall_edges_min_dynamic = 0;
  const MappedWorld w = MapRandomWorld(262);
  ExpectFoundWithinFiveCentimetres(w.eval, "r3");
  EXPECT_LT(RowOf(w.eval, "r3").closed_heading_error_rad, 0.1);
  ExpectEveryTarget(w.eval);
  EXPECT_TRUE(RowOf(MapRandomWorld(262, leaves_only).eval, "r3").found.empty());
}

TEST(DoorMapperTest, AnOpenLeafsLengthComesFromViewsSeenToTheirEndInTheirOwnScan) {
  // random-257's r2 (0.8 m) swung open late in the log and was seen at its
  // open angle in 5 scans, about half of it each time: the cells past those
  // views' ends had been seen free before the leaf swung in, never by the
  // views' own scans. The length comes from its closed angle instead.
  MapperOptions grid_only;
  grid_only.free_past_in_own_scan = false;
  const MappedWorld w = MapRandomWorld(257);
  EXPECT_LT(RowOf(w.eval, "r2").length_error_m, 0.05);
  ExpectEveryTarget(w.eval);
  EXPECT_GT(RowOf(MapRandomWorld(257, grid_only).eval, "r2").length_error_m, 0.2);
}

TEST(DoorMapperTest, TheHingeIsFittedToTheObservationsNearTheFittedHinge) {
  // random-40's r2 with pose noise (draw 3): a piece of its closed leaf 7 cm
  // off the line seeds the hypothesis 16 cm off the hinge, and only the
  // wall edges on that side of the wall pass near the seed.
  MapperOptions noisy = WithPoseNoise();
  noisy.seed = 3;
  const MappedWorld w = MapRandomWorld(40, noisy);
  ExpectEveryTarget(w.eval);
  MapperOptions seed_only = noisy;
  seed_only.hinge_refits = 0;
  EXPECT_GT(WorstError(MapRandomWorld(40, seed_only).eval, &DoorRow::hinge_error_m), 0.08);
}

TEST(DoorMapperTest, AHypothesisItsObservationsDoNotMeetAtMakesNoDoor) {
  // random-139's r4 turns 0.32 rad, too little to tell from a board that
  // stood still. With pose noise, from a hypothesis 19 cm along its leaf the
  // turn looked like 0.40 rad, and the views gathered there fit a hinge
  // farther off than hinge_match_m.
  const MappedWorld w = MapRandomWorld(139, WithPoseNoise());
  EXPECT_EQ(w.eval.false_doors, 0);
  EXPECT_EQ(w.eval.missed, 0);
  MapperOptions keep = WithPoseNoise();
  keep.drop_far_fits = false;
  // (With angle_span_tolerance_rad, random-139 shows no false door with the
  // rule off either; the rule is checked as it was made, without it.)
  keep.angle_span_tolerance_rad = 0.0;
  EXPECT_EQ(MapRandomWorld(139, keep).eval.false_doors, 1);
}

TEST(DoorMapperTest, ALeafHalfHiddenInMostViewsIsAsLongAsItsLongestGroupOfViews) {
  // random-12's r2 (1.0 m) with pose noise: most views end at 0.75-0.82 m
  // (the far part hidden), the rest at 0.93-1.01; the upper quartile of all
  // fell between the groups (0.94 m), the longest group's median does not.
  const MappedWorld w = MapRandomWorld(12, WithPoseNoise());
  EXPECT_EQ(w.eval.missed, 0);
  EXPECT_EQ(w.eval.false_doors, 0);
  EXPECT_LE(WorstError(w.eval, &DoorRow::length_error_m), 0.05);
  // (With the hidden rest of leaves read as leaf views, the quartile is
  // 0.040 m off, and so it is with pieces of wall as wall edges through the
  // hinge: the rule is checked with both off; and its long views are
  // static ones past the dynamic ones, which static_past_dynamic_m reads
  // too: off as well.)
  MapperOptions quartile = WithPoseNoise();
  quartile.length_group_fraction = 0.0;
  quartile.static_past_dynamic_m = 0.0;
  quartile.hidden_leaf_rest = false;
  quartile.wall_pieces_as_wall_edges = false;
  EXPECT_GT(WorstError(MapRandomWorld(12, quartile).eval, &DoorRow::length_error_m), 0.05);
}

TEST(DoorMapperTest, ALeafWhoseDynamicViewsStopShortIsAsLongAsItsStaticViewsPastThem) {
  // random-466's r5 (1.0 m) swings from 1.02 to 0.42 rad open as the robot
  // turns at the route's end. At 0.42 rad its last 0.3 m fell in cells that
  // no beam had crossed before, which never turned transient: its dynamic
  // views end at 0.70 m, its 12 static views (the grid's polygon edges)
  // at 0.84-1.00, and the upper quartile of all fell among the dynamic ones
  // (0.2 m short).
  const MappedWorld w = MapRandomWorld(466);
  ExpectFoundWithinFiveCentimetres(w.eval, "r5");
  ExpectEveryTarget(w.eval);
  // Turned 10 deg with pose noise (draw 3): 5 long static views of 53, too
  // few for the group rule.
  MapperOptions draw3 = WithPoseNoise();
  draw3.seed = 3;
  ExpectFoundWithinFiveCentimetres(MapRandomWorld(466, draw3, 10).eval, "r5");
  MapperOptions off;
  off.static_past_dynamic_m = 0.0;
  EXPECT_GT(RowOf(MapRandomWorld(466, off).eval, "r5").length_error_m, 0.15);
  MapperOptions off3 = draw3;
  off3.static_past_dynamic_m = 0.0;
  EXPECT_GT(RowOf(MapRandomWorld(466, off3, 10).eval, "r5").length_error_m, 0.15);
  // Not a few stray long views: random-420's r2 turned 45 deg with draw 2
  // has 6 static views past its dynamic ones, at 0.76-1.21 m, which made it
  // 0.31 m too long (it is 5.4 cm off with them left out, 1.8 cm with
  // angle_span_tolerance_rad, which takes another of its angles; the rule
  // is checked without that).
  MapperOptions draw2 = WithPoseNoise();
  draw2.seed = 2;
  EXPECT_LT(RowOf(MapRandomWorld(420, draw2, 45).eval, "r2").length_error_m, 0.05);
  MapperOptions any_spread = draw2;
  any_spread.static_past_spread_m = 1.0;
  any_spread.angle_span_tolerance_rad = 0.0;
  EXPECT_GT(RowOf(MapRandomWorld(420, any_spread, 45).eval, "r2").length_error_m, 0.25);
}

TEST(DoorMapperTest, ALeafSeenAtAGrazingAngleIsADynamicCandidateFromItsPolygonEdge) {
  // random-475's r2 turned 10 deg stands at its first angle for 10 scans
  // seen 14 deg off its face from 2 m: its 5-10 dynamic returns per scan lie
  // about 8 cm apart, farther than cluster_eps_m, and Eq. (1) lines none of
  // them. The scan's polygon keeps them one edge (adaptive breakpoints),
  // mostly dynamic: a dynamic candidate. At its second angle it is seen in
  // static views only.
  const MappedWorld w = MapRandomWorld(475, {}, 10);
  ExpectFoundWithinFiveCentimetres(w.eval, "r2");
  ExpectEveryTarget(w.eval);
  MapperOptions off;
  off.dynamic_edge_min_fraction = 0.0;
  const MappedWorld lost = MapRandomWorld(475, off, 10);
  EXPECT_EQ(lost.eval.missed, 1);
  EXPECT_TRUE(RowOf(lost.eval, "r2").found.empty());
  EXPECT_GT(lost.eval.spurious_occupied_fraction, 0.01);  // its leaf at the second angle stays a wall
}

TEST(DoorMapperTest, TheWallBehindAHingeHeldItsCellsWhileTheLeafStoodOpen) {
  // random-435's r5 turned 10 deg stands open in scans 0-28, then closes
  // flush with its wall, seen as wall edges from scan 442 on. The wall
  // behind its hinge is seen as edges only in scans 446-519, so by the
  // polygon's scans the two wall angles are both apart from the open leaf;
  // the wall's cells were once free more often and it was taken for the
  // closed leaf (3.14 rad off, the leaf left in the grid). Its cells
  // returned hits in 25 of the 28 scans that saw the leaf open.
  const MappedWorld w = MapRandomWorld(435, {}, 10);
  ExpectEveryTarget(w.eval);
  EXPECT_LT(RowOf(w.eval, "r5").closed_heading_error_rad, 0.05);
  MapperOptions edges_only;
  edges_only.held_cells_min_fraction = 0;
  const MappedWorld flipped = MapRandomWorld(435, edges_only, 10);
  EXPECT_GT(RowOf(flipped.eval, "r5").closed_heading_error_rad, 3.0);
  EXPECT_GT(flipped.eval.spurious_occupied_fraction, 0.02);
}

TEST(DoorMapperTest, AWallSeenAsAnEdgeThroughAHingeHeldItsCellsWhileTheLeafStoodThere) {
  // random-470's r6 turned 30 deg never closes: seen at one angle in 85
  // scans, only 9 of its views dynamic. The wall behind its hinge, seen as
  // wall edges through it, was taken for the closed leaf and hinged a door
  // 10 cm off; its cells returned hits in 60 of the leaf's 85 scans.
  const MappedWorld w = MapRandomWorld(470, {}, 30);
  ExpectEveryTarget(w.eval);
  MapperOptions edges_only;
  edges_only.held_cells_min_fraction = 0;
  const MappedWorld off = MapRandomWorld(470, edges_only, 30);
  EXPECT_GT(RowOf(off.eval, "r6").hinge_error_m, 0.08);
}

TEST(DoorMapperTest, ADynamicPolygonEdgeIsNoLeafWhenItRunsOnOverAWallOrPeopleMakeIt) {
  // Without the end-return test, random-308's closed leaf with the wall
  // face beside it (its returns 0.8-1.0 dynamic, the wall's end static)
  // hinged a false door at the wall 1.4 m on; without counting such edges
  // out of the two-dynamic-lines exception, two people side by side in
  // random-317's corridor (15 returns within 3 cm of a 0.53 m chord, in two
  // scans) made a false door with the corridor's wall. Both were found on
  // seeds 1-400 run with the rule's first form.
  for (const int seed : {308, 317}) {
    const MappedWorld w = MapRandomWorld(seed);
    EXPECT_EQ(w.eval.false_doors, 0) << seed;
    EXPECT_EQ(w.eval.missed, 0) << seed;
  }
  // Sparse edges: with pose noise (draw 1), random-212's r1, which moves
  // 0.25 rad (not detectable), gave 4-5-return edges over 0.5-0.8 m whose
  // headings strayed by 0.1 rad; their crossing hinged a false door 0.24 m
  // along its leaf. The floor of 6 returns removed it, and so does the test
  // of the beams past an edge's ends (added for the Intel log, below) with
  // the floor at 4.
  MapperOptions noisy = WithPoseNoise();
  EXPECT_EQ(MapRandomWorld(212, noisy).eval.false_doors, 0);
  noisy.dynamic_edge_min_returns = 4;
  EXPECT_EQ(MapRandomWorld(212, noisy).eval.false_doors, 0);
}

TEST(DoorMapperTest, ADoorSeenClosedFromAfarAndThenOpenIsFoundFromItsFreedCells) {
  // random-59's r2 stands closed in a doorway the first pass saw free, so in
  // the second pass its returns are dynamic from the first scan and its
  // cells never seen-occupied; seen from afar, 4-9 returns per scan lie
  // farther apart than cluster_eps_m and line in no scan. Its cells' own
  // dynamic log-odds rose and, when it opened, fell: the freed set lines it.
  const MappedWorld w = MapRandomWorld(59);
  EXPECT_EQ(w.eval.detectable_doors, 4);
  ExpectEveryTarget(w.eval);
  MapperOptions without;
  without.dynamic_freed = false;
  without.moved_min_views = 0;  // (seen closed, then open, and seen through: that finds it too)
  const MappedWorld lost = MapRandomWorld(59, without);
  EXPECT_EQ(lost.eval.missed, 1);
  EXPECT_GT(lost.eval.spurious_occupied_fraction, 0.01);  // its leaf stays a wall
}

TEST(DoorMapperTest, APersonsTrackInTheFreedSetIsNoLeaf) {
  // People crossing the corridor hold transient cells for a few scans each,
  // one after another: their cells freed in a row form a leaf-long line. A
  // freed transient cell must have held its dynamic hits for
  // freed_min_held_scans; without that, random-39 with pose noise had a
  // false door where a person's track met the corridor wall (the wall's
  // edges through that point gave the other angle).
  const MappedWorld w = MapRandomWorld(39, WithPoseNoiseCoarselyRegistered());
  EXPECT_EQ(w.eval.missed, 0);
  EXPECT_EQ(w.eval.false_doors, 0);
  MapperOptions brief = WithPoseNoiseCoarselyRegistered();
  brief.freed_min_held_scans = 0;
  brief.held_cells_min_fraction = 0;  // (the held-cells rule sets this right too)
  EXPECT_EQ(MapRandomWorld(39, brief).eval.false_doors, 1);
}

TEST(DoorMapperTest, ADoorThatStoodLongAtOneAngleNeedsFewerDynamicViewsAtTheNext) {
  // random-68's r5 opened into a room the robot had not seen: its first
  // angle is static to the mapper (31 scans of polygon edges). It moved at
  // the end of the log, and its second angle gives 2 dynamic views.
  const MappedWorld w = MapRandomWorld(68);
  ExpectEveryTarget(w.eval);
  MapperOptions strict;
  strict.min_dynamic_observations_after_long = strict.min_dynamic_observations;
  strict.wall_search_cells = 2;  // (as then: 1 keeps more dynamic views)
  EXPECT_EQ(MapRandomWorld(68, strict).eval.missed, 1);
}

TEST(DoorMapperTest, ALeafMeasuredOnlyClosedReachesOnToItsFrame) {
  // random-82's r4 (1.0 m) is seen open in 3 scans only, so its length comes
  // from its closed angle; there its dynamic views end 0.91 m from the
  // hinge, where the cells beside the frame stop turning transient.
  const MappedWorld w = MapRandomWorld(82);
  ExpectEveryTarget(w.eval);
  MapperOptions views_only;
  views_only.closed_frame_search_m = 0.0;
  EXPECT_GT(WorstError(MapRandomWorld(82, views_only).eval, &DoorRow::length_error_m), 0.05);
}

TEST(DoorMapperTest, AnOpenLeafSeenToItsEndInAFewViewsIsCheckedAgainstItsClosedAngle) {
  // random-515's r2 (1.0 m) turned 30 deg, draw 2: its open angle's views
  // that end in free space, 2 of them seen to their end, stop 0.56 m out;
  // the closed angle, seen as a leaf in 38 dynamic views, reaches 0.985 m.
  MapperOptions draw2 = WithPoseNoise();
  draw2.seed = 2;
  ExpectFoundWithinFiveCentimetres(MapRandomWorld(515, draw2, 30).eval, "r2");
  MapperOptions open_only = draw2;
  open_only.closed_check_seen_to_end = 0;
  EXPECT_GT(RowOf(MapRandomWorld(515, open_only, 30).eval, "r2").length_error_m, 0.3);
  // The check reads the closed angle's views alone, not on to the frame:
  // random-420's r3 (draw 1), whose frame's first cell pose noise once saw
  // free, came out 5.6 cm long that way.
  MapperOptions draw1 = WithPoseNoise();
  draw1.seed = 1;
  ExpectFoundWithinFiveCentimetres(MapRandomWorld(420, draw1).eval, "r3");
}

TEST(DoorMapperTest, ADoorOpenedJustPastTheDistinguishableAngleIsFoundWithPoseNoise) {
  // random-551's r2 stood closed, then opened 0.353 rad, just past
  // min_angle_diff_rad (0.35): detectable. With draw 2 its two angles read
  // 0.3497 rad apart; taken at min_angle_diff_rad exactly, the door was
  // missed and its open leaf stayed in the grid (1.76 % spurious).
  MapperOptions draw2 = WithPoseNoise();
  draw2.seed = 2;
  const MappedWorld w = MapRandomWorld(551, draw2);
  ExpectFoundWithinFiveCentimetres(w.eval, "r2");
  EXPECT_EQ(w.eval.false_doors, 0);
  EXPECT_LE(w.eval.spurious_occupied_fraction, 0.01);
  MapperOptions exact = draw2;
  exact.angle_span_tolerance_rad = 0.0;
  const MappedWorld missed = MapRandomWorld(551, exact);
  EXPECT_TRUE(RowOf(missed.eval, "r2").found.empty());
  EXPECT_GT(missed.eval.spurious_occupied_fraction, 0.01);
  // A swing's farthest view is one view, not a mean: no tolerance there.
  // random-560's r3 (draw 3) was seen swinging to 0.16 rad (not detectable)
  // with one view at 0.35; with the tolerance for it too, a door came out
  // there with its hinge 0.13 m off.
  MapperOptions draw3 = WithPoseNoise();
  draw3.seed = 3;
  const DoorRow swung = RowOf(MapRandomWorld(560, draw3).eval, "r3");
  EXPECT_FALSE(swung.detectable);
  if (!swung.found.empty()) {
    EXPECT_LE(swung.hinge_error_m, 0.05);
  }
}

TEST(DoorMapperTest, PolygonEdgesAcrossTheWallFaceDoNotPlaceTheHinge) {
  // random-120's r5, closed in a wall thicker than the leaf: three polygon
  // edges run from the wall face's corner to the leaf, 0.13 rad off its two
  // dynamic lines; fitted with them, the hinge slid 6 cm along the open leaf.
  const MappedWorld w = MapRandomWorld(120);
  ExpectEveryTarget(w.eval);
  // (With the hidden rest of leaves read as leaf views, every line puts it
  // 0.027 m off, and with pieces of wall as wall edges through the hinge
  // 0.036 m: the rule is checked with both off.)
  MapperOptions every_line;
  every_line.max_static_dynamic_angle_rad = M_PI;
  every_line.hidden_leaf_rest = false;
  every_line.wall_pieces_as_wall_edges = false;
  EXPECT_GT(WorstError(MapRandomWorld(120, every_line).eval, &DoorRow::hinge_error_m), 0.05);
}

TEST(DoorMapperTest, TheSecondPassFindsTheDoorsOnePassMissesAndLeavesNoTrace) {
  MapperOptions one;
  one.two_pass = false;
  const MappedWorld single = MapWorld("maps/corridor-mapping.scenario.json", one);
  const MappedWorld two = MapWorld("maps/corridor-mapping.scenario.json");
  // One pass (as online): a door seen first open and then closed gives
  // dynamic points only where the doorway had been seen free before.
  EXPECT_LT(single.eval.matched, two.eval.matched);
  EXPECT_EQ(two.eval.matched, two.eval.detectable_doors);
  EXPECT_LT(two.eval.spurious_occupied_fraction, single.eval.spurious_occupied_fraction);
}

TEST(DoorMapperTest, RegistrationThinsTheWallsThatPoseNoiseThickens) {
  // Every pose 2 cm / 0.5 deg off: matched against where the first pass's
  // returns piled up, the second pass's walls come out thinner.
  MapperOptions noisy = WithPoseNoise();
  MapperOptions unregistered = noisy;
  unregistered.match_window_m = unregistered.match_window_rad = 0.0;
  const MappedWorld with = MapWorld("maps/corridor-mapping.scenario.json", noisy);
  const MappedWorld without = MapWorld("maps/corridor-mapping.scenario.json", unregistered);
  EXPECT_LT(with.eval.spurious_occupied_fraction, 0.01);
  EXPECT_GT(without.eval.spurious_occupied_fraction, 2 * with.eval.spurious_occupied_fraction);
  EXPECT_EQ(with.eval.missed, 0);
}

TEST(DoorMapperTest, CellsBeamsMostlyCrossedAreFreeWhateverTheirLastHits) {
  // random-89 with pose noise (draw 3): the robot ends its run close to an
  // end wall, and its last scans, half a cell off, left 8 cells in front of
  // the wall occupied that over 100 beams had crossed. Under a fifth of
  // their beams ended in them: they are freed, and no truly occupied cell
  // with them.
  MapperOptions noisy = WithPoseNoiseCoarselyRegistered();
  noisy.seed = 3;
  MapperOptions last_word = noisy;
  last_word.min_hit_fraction = 0.0;
  // (The finished grid's own layer, alone, mends it too: off here.)
  noisy.grid_hit_log_odds = last_word.grid_hit_log_odds = 0.0;
  const MappedWorld counted = MapRandomWorld(89, noisy);
  const MappedWorld clamped = MapRandomWorld(89, last_word);
  EXPECT_LE(counted.eval.spurious_occupied_fraction, 0.01);
  EXPECT_GT(clamped.eval.spurious_occupied_fraction, 0.015);
  int freed = 0;
  for (int i = 0; i < counted.map.grid.width() * counted.map.grid.height(); ++i) {
    if (clamped.map.grid.State(i) != CellState::kOccupied || counted.map.grid.State(i) == CellState::kOccupied) continue;
    ++freed;
    const CellIndex c{i % counted.map.grid.width(), i / counted.map.grid.width()};
    EXPECT_NE(counted.truth.grid.StateAt(counted.map.grid.CellToWorld(c)), CellState::kOccupied) << c.x << ", " << c.y;
  }
  EXPECT_GE(freed, 8);
  ExpectEveryTarget(counted.eval);
}

TEST(DoorMapperTest, TheFinishedGridWeighsAHitAsAMissSoTurnedWallsStayThin) {
  // random-402 turned 30 deg, with pose noise: its walls lie across the
  // cells, and registration error moves end points around the corners of
  // their staircase into the free cells beside it. In the detector's layer
  // a cell is occupied once 41 % of its beams end in it; in the finished
  // grid's own layer, once its returns outnumber the beams crossing it.
  // The doors are the detector's either way.
  const MapperOptions layered = WithPoseNoiseCoarselyRegisteredMarkedAlongBeams();
  MapperOptions one_layer = layered;
  one_layer.grid_hit_log_odds = 0.0;
  const MappedWorld thin = MapRandomWorld(402, layered, 30);
  const MappedWorld thick = MapRandomWorld(402, one_layer, 30);
  EXPECT_GT(thick.eval.spurious_occupied_fraction, 0.01);
  EXPECT_LE(thin.eval.spurious_occupied_fraction, 0.01);
  EXPECT_LT(thin.eval.spurious_occupied_fraction, 0.8 * thick.eval.spurious_occupied_fraction);
  ExpectSameDoors(thin.map, thick.map);
  ExpectEveryTarget(thin.eval);
}

TEST(DoorMapperTest, AReturnMarksAlongItsSurfacesNormalSoTurnedWallsStayThin) {
  // random-411 turned 45 deg, with pose noise: along the beam, a return
  // seen at a grazing angle marks hardly deeper than its end point, and
  // with registration error such returns marked the free cells at the
  // corners of a wall's staircase. Only the finished grid's layer marks
  // along the normal: the doors are the detector's either way.
  const MappedWorld normal = MapRandomWorld(411, WithPoseNoise(), 45);
  MapperOptions along_beam = WithPoseNoise();
  along_beam.mark_normal_beams = 0;
  const MappedWorld beam = MapRandomWorld(411, along_beam, 45);
  EXPECT_GT(beam.eval.spurious_occupied_fraction, 0.01);
  EXPECT_LE(normal.eval.spurious_occupied_fraction, 0.009);
  EXPECT_LT(normal.eval.spurious_occupied_fraction, 0.8 * beam.eval.spurious_occupied_fraction);
  ExpectSameDoors(normal.map, beam.map);
  ExpectEveryTarget(normal.eval);
}

TEST(DoorMapperTest, AGrazingWallsNormalComesFromNearerBeams) {
  // random-430 turned 45 deg, with pose noise: a wall seen at a grazing
  // angle spreads the returns 3 beams either side over more than
  // mark_normal_span_m, and with only those its returns marked along the
  // beam, hardly deeper than their end points.
  const MappedWorld nearer = MapRandomWorld(430, WithPoseNoise(), 45);
  MapperOptions three_only = WithPoseNoise();
  three_only.mark_normal_min_beams = three_only.mark_normal_beams;
  const MappedWorld three = MapRandomWorld(430, three_only, 45);
  EXPECT_GT(three.eval.spurious_occupied_fraction, 0.01);
  EXPECT_LE(nearer.eval.spurious_occupied_fraction, 0.008);
  ExpectEveryTarget(nearer.eval);
}

TEST(DoorMapperTest, ACellOnlyAGlimpseOfAWallMarkedIsNotKnownOccupied) {
  // random-434 turned 45 deg, with pose noise: returns whose neighbours in
  // the scan show no surface (a wall 3-5 m off glimpsed through gaps a few
  // beams wide, between returns from 1.4 m off) mark along the beam, where
  // registration error puts them in the free cells in front of the wall
  // often. A cell that only one such return marked is not known to be
  // occupied.
  const MappedWorld two = MapRandomWorld(434, WithPoseNoise(), 45);
  MapperOptions one_option = WithPoseNoise();
  one_option.min_surfaceless_hits = 1;
  const MappedWorld one = MapRandomWorld(434, one_option, 45);
  EXPECT_GT(one.eval.spurious_occupied_fraction, 0.012);
  EXPECT_LE(two.eval.spurious_occupied_fraction, 0.008);
  // The rest of the grid stays: a few per cent of the occupied cells go.
  EXPECT_GT(two.eval.occupied_cells, 0.96 * one.eval.occupied_cells);
  ExpectSameDoors(two.map, one.map);
  ExpectEveryTarget(two.eval);
}

TEST(DoorMapperTest, TheRegistrationsPositionPriorKeepsWallsAcrossTheCorridorThin) {
  // Along a corridor its walls leave the position free, and the search's
  // best position there was a noise peak of the reference: 2 cm of pose
  // noise became more along the corridor, and the walls across it (room
  // walls, the corridor's ends) thickened. The prior keeps the position
  // where the scan does not say otherwise.
  MapperOptions noisy = WithPoseNoise();
  MapperOptions flat = noisy;
  flat.match_prior_weight = 0.0;
  // random-36: 0.75 % of the occupied cells spurious with it, 2.6 % without
  // (the position's error along the corridor 1.6 and 3.3 cm rms).
  const MappedWorld with = MapRandomWorld(36, noisy);
  const MappedWorld without = MapRandomWorld(36, flat);
  EXPECT_LT(with.eval.spurious_occupied_fraction, 0.5 * without.eval.spurious_occupied_fraction);
  EXPECT_EQ(with.eval.missed, 0);
  EXPECT_EQ(with.eval.false_doors, 0);
}

TEST(DoorMapperTest, RegistrationMovesEveryNoisyPoseItClearlyImproves) {
  // random-403 turned 30 deg, with pose noise: matched on 60 beams, a pose
  // moved only when it gained 0.1 per beam, and most noisy poses stayed
  // where they were: the walls, lying across the cells as a staircase, came
  // out a cell thicker (1.1 % of the occupied cells spurious). On 270 beams
  // at 0.02 per beam (the same total gain asked for) the registration moves
  // them.
  // (The coarse map's finished grid as it was then: normals from 3 beams
  // either side only, and cells only a glimpse of a wall marked kept. The
  // rules that came later mend most of its thicker walls: 0.34 % with both,
  // 0.66 % with the normals' nearer beams alone.)
  MapperOptions coarse_options = WithPoseNoiseCoarselyRegistered();
  coarse_options.mark_normal_min_beams = coarse_options.mark_normal_beams;
  coarse_options.min_surfaceless_hits = 1;
  const MappedWorld fine = MapRandomWorld(403, WithPoseNoise(), 30);
  const MappedWorld coarse = MapRandomWorld(403, coarse_options, 30);
  EXPECT_GT(coarse.eval.spurious_occupied_fraction, 0.01);
  EXPECT_LT(fine.eval.spurious_occupied_fraction, 0.3 * coarse.eval.spurious_occupied_fraction);
  ExpectEveryTarget(fine.eval);
}

TEST(DoorMapperTest, ExactPosesStayWhereTheyAreThroughRegistration) {
  // The gain a registered pose must show keeps exact poses: registration on
  // or off, a noise-free log gives the same grid and doors.
  MapperOptions unregistered;
  unregistered.match_window_m = unregistered.match_window_rad = 0.0;
  const MappedWorld with = MapRandomWorld(401, MapperOptions{}, 30);
  const MappedWorld without = MapRandomWorld(401, unregistered, 30);
  ASSERT_EQ(with.map.grid.width() * with.map.grid.height(), without.map.grid.width() * without.map.grid.height());
  int differ = 0;
  for (int i = 0; i < with.map.grid.width() * with.map.grid.height(); ++i) {
    differ += with.map.grid.log_odds(i) != without.map.grid.log_odds(i);
  }
  EXPECT_EQ(differ, 0);
  ExpectSameDoors(with.map, without.map);
}

TEST(DoorMapperTest, AClosedLeafLinesUpWithTheOneFaceOfItsWallThatIsSeen) {
  // random-34's r2 is seen open (0.40-1.37 rad), never closed, and hangs in
  // the middle of its wall, 8 cm behind the corridor's face; the room face
  // is never seen, and with registered poses the wall is occupied a cell
  // thick, at that face alone. Within half a cell of the closed leaf's line
  // nothing is occupied, headings 0.2 rad into the swing lined up as well,
  // and the closed heading came out 0.22 rad off. Within a cell, the face
  // lines it up.
  const MapperOptions wide = WithPoseNoise();
  MapperOptions narrow = wide;
  narrow.closed_band_m = 0.025;
  // (With the wall test 2 cells wide, as when the band was found: 1 keeps
  // more of the leaf's dynamic lines, and the closed heading comes out
  // right without the band.)
  narrow.wall_search_cells = 2;
  const DoorRow faced = RowOf(MapRandomWorld(34, wide).eval, "r2");
  const DoorRow missed = RowOf(MapRandomWorld(34, narrow).eval, "r2");
  ASSERT_FALSE(faced.found.empty());
  ASSERT_FALSE(missed.found.empty());
  EXPECT_LT(faced.closed_heading_error_rad, 0.05);
  EXPECT_GT(missed.closed_heading_error_rad, 0.15);
  EXPECT_LT(faced.hinge_error_m, 0.02);
}

TEST(DoorMapperTest, TheClosedHeadingRunsAlongTheWallTheLeafClosesInto) {
  // random-418's r3 is never seen closed: at 0.0757 rad short of it and at
  // 1.59. Recessed, it hangs 2 cm off its wall's room face, and the face the
  // robot sees is 5.5 cm off its hinge. The nearer extreme was taken for
  // closed (ClosedScore's search beyond the range starts 0.175 rad out):
  // 0.074 rad off; r5, seen 0.115 short of closed, 0.060. The line from the
  // wall's cells behind the hinge to those past the free end is the wall.
  const MappedWorld w = MapRandomWorld(418);
  EXPECT_LT(RowOf(w.eval, "r3").closed_heading_error_rad, 0.02);
  EXPECT_LT(RowOf(w.eval, "r5").closed_heading_error_rad, 0.02);
  EXPECT_LT(WorstError(w.eval, &DoorRow::closed_heading_error_rad), 0.03);
  // The door's range starts at closed, never past it.
  for (const Door& d : w.map.doors) EXPECT_TRUE(d.opening_min_rad >= 0.0 || d.opening_max_rad <= 0.0) << d.id;
  MapperOptions scored;
  scored.wall_heading_max_turn_rad = 0;
  const MappedWorld off = MapRandomWorld(418, scored);
  EXPECT_GT(RowOf(off.eval, "r3").closed_heading_error_rad, 0.07);
  EXPECT_GT(RowOf(off.eval, "r5").closed_heading_error_rad, 0.05);
  // Only the heading moves: the hinges and lengths are the fit's.
  ASSERT_EQ(w.map.doors.size(), off.map.doors.size());
  for (size_t k = 0; k < w.map.doors.size(); ++k) {
    EXPECT_EQ(w.map.doors[k].hinge, off.map.doors[k].hinge) << k;
    EXPECT_EQ(w.map.doors[k].length_m, off.map.doors[k].length_m) << k;
  }
}

TEST(DoorMapperTest, ALeafSeenAtOneAngleThenAnotherAndSeenThroughIsADoor) {
  // random-547's r1 stood closed flush, then swung 0.45 rad open into a
  // room never seen: static in both, its closed line in 66 scans, its open
  // one in 27 after them, one dynamic view. Its closed place was seen
  // through while it stood open (beams crossed that line and returned
  // beyond it); a wall is not.
  const MappedWorld w = MapRandomWorld(547);
  ExpectEveryTarget(w.eval);
  EXPECT_TRUE(RowOf(w.eval, "r1").detectable);
  MapperOptions dynamic_only;
  dynamic_only.moved_min_views = 0;
  const MappingEvaluation off = MapRandomWorld(547, dynamic_only).eval;
  EXPECT_TRUE(RowOf(off, "r1").found.empty());
  EXPECT_GT(off.spurious_occupied_fraction, 0.02);  // its open leaf left in the grid
}

TEST(DoorMapperTest, TheOpenExtremeIsCutOutWiderAndNoWallCellWithIt) {
  // With pose noise a leaf that stood at its open angle for long is thick,
  // and its line comes out inside the outermost views: the wider margins at
  // that extreme clear what is left of it, and clear no cell the true map
  // holds occupied (the closed extreme, in the wall's line, keeps the
  // narrow ones).
  MapperOptions noisy = WithPoseNoiseCoarselyRegisteredMarkedAlongBeams();
  MapperOptions narrow = noisy;
  narrow.open_cut_margin_rad = narrow.cut_margin_rad;
  narrow.open_cut_distance_m = narrow.cut_distance_m;
  const MappedWorld wide = MapWorld("maps/corridor-mapping.scenario.json", noisy);
  const MappedWorld tight = MapWorld("maps/corridor-mapping.scenario.json", narrow);
  EXPECT_LT(wide.eval.spurious_occupied_fraction, tight.eval.spurious_occupied_fraction);
  int cleared = 0;
  for (int y = 0; y < wide.map.grid.height(); ++y) {
    for (int x = 0; x < wide.map.grid.width(); ++x) {
      const CellIndex c{x, y};
      if (tight.map.grid.State(c) != CellState::kOccupied || wide.map.grid.State(c) == CellState::kOccupied) continue;
      ++cleared;
      EXPECT_NE(wide.truth.grid.StateAt(wide.map.grid.CellToWorld(c)), CellState::kOccupied) << x << ", " << y;
    }
  }
  EXPECT_GT(cleared, 0);
}

TEST(DoorMapperTest, ClosedHeadingsAndLengthsHoldWhenWallsStraddleCells) {
  // Real walls fall anywhere on the grid; a simulated world's lie on the
  // truth's cells. With the grid half a cell off them a wall straddles two
  // rows of cells, occupied in either, and the closed-heading score looks
  // for it over a band a cell wide across the line (on the line alone the
  // open extreme won for doors on such walls, and the length was then read
  // from the closed one).
  for (const char* world : {"maps/corridor-mapping.scenario.json", "maps/office-mapping.scenario.json"}) {
    const Scenario s = LoadScenario(SourcePath(world));
    const RosMap truth = LoadRosMap(s.map_file);
    const std::vector<LogRecord> log = Simulate(s, truth.grid);
    const Vec2 half(0.5 * truth.grid.resolution(), 0.5 * truth.grid.resolution());
    DoorMapper m(truth.grid.MinCorner() + half, truth.grid.MaxCorner() + half);
    m.MapAll(log);
    const MappingEvaluation e = Evaluate(m.Finish(), s, truth.grid, log, MapperOptions{}.min_angle_diff_rad);
    EXPECT_EQ(e.missed, 0) << world;
    EXPECT_EQ(e.false_doors, 0) << world;
    for (const DoorRow& d : e.doors) {
      if (d.found.empty()) continue;
      EXPECT_LT(d.closed_heading_error_rad, 0.1) << world << " " << d.id;
      EXPECT_LT(d.length_error_m, 0.05) << world << " " << d.id;
      EXPECT_LT(d.hinge_error_m, 0.05) << world << " " << d.id;
    }
  }
}

TEST(DoorMapperTest, HingeCellsAreNotSpuriousButCellsBesideThemAre) {
  // The truth's doorway is free; the leaf covers its hinge at every angle,
  // so an occupied hinge cell is static. A cell 0.15 m off the hinge, off
  // the leaf (which an empty log never saw move: a wall to a mapper), is
  // spurious.
  const Scenario s = LoadScenario(SourcePath("maps/corridor-mapping.scenario.json"));
  const RosMap truth = LoadRosMap(s.map_file);
  const Door& d1 = s.doors[0].door;
  ASSERT_EQ(truth.grid.StateAt(d1.hinge), CellState::kFree);
  auto spurious_with = [&](const Vec2& p) {
    DoorMap dm;
    dm.grid = truth.grid;
    dm.grid.SetState(dm.grid.WorldToCell(p), CellState::kOccupied);
    return Evaluate(dm, s, truth.grid, {}, 0.35).spurious_occupied_fraction;
  };
  EXPECT_EQ(spurious_with(d1.hinge), 0.0);
  ASSERT_EQ(s.doors[0].angle_rad, 0.0);
  EXPECT_GT(spurious_with(d1.hinge + 0.15 * Vec2(-std::sin(d1.closed_heading_rad), std::cos(d1.closed_heading_rad))),
            0.0);
}

TEST(DoorMapperTest, SpuriousCellsBesideAWallAreNotDetached) {
  // Of two spurious cells, one free cell touching a wall (a wall thickened
  // by a cell) and one with no wall within three cells (a phantom
  // obstacle), only the second is detached. Both lie 1.5 m or more from
  // every hinge, off every door's leaf.
  const Scenario s = LoadScenario(SourcePath("maps/corridor-mapping.scenario.json"));
  const RosMap truth = LoadRosMap(s.map_file);
  const OccupancyGrid& g = truth.grid;
  auto far_from_doors = [&](const CellIndex& c) {
    for (const auto& d : s.doors) {
      if ((g.CellToWorld(c) - d.door.hinge).norm() < 1.5) return false;
    }
    return true;
  };
  auto occupied_within = [&](const CellIndex& c, int r) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if (g.InBounds(n) && g.State(n) == CellState::kOccupied) return true;
      }
    }
    return false;
  };
  std::optional<CellIndex> beside, alone;
  for (int y = 3; y + 3 < g.height(); ++y) {
    for (int x = 3; x + 3 < g.width(); ++x) {
      const CellIndex c{x, y};
      if (g.State(c) != CellState::kFree || !far_from_doors(c)) continue;
      if (!beside && occupied_within(c, 1)) beside = c;
      if (!alone && !occupied_within(c, 3)) alone = c;
    }
  }
  ASSERT_TRUE(beside && alone);
  auto evaluate_with = [&](const CellIndex& c) {
    DoorMap dm;
    dm.grid = g;
    dm.grid.SetState(c, CellState::kOccupied);
    return Evaluate(dm, s, g, {}, 0.35);
  };
  const MappingEvaluation wall = evaluate_with(*beside), phantom = evaluate_with(*alone);
  EXPECT_GT(wall.spurious_occupied_fraction, 0.0);
  EXPECT_EQ(wall.spurious_detached_fraction, 0.0);
  EXPECT_GT(phantom.spurious_occupied_fraction, 0.0);
  EXPECT_EQ(phantom.spurious_detached_fraction, phantom.spurious_occupied_fraction);
  // The truth's own cells are all its walls; the added cell is none of them.
  long walls = 0;
  for (int i = 0; i < g.width() * g.height(); ++i) walls += g.State(i) == CellState::kOccupied;
  EXPECT_EQ(wall.occupied_cells, walls + 1);
  EXPECT_EQ(wall.true_occupied_cells, walls);
  EXPECT_EQ(phantom.true_occupied_cells, walls);
}

TEST(DoorMapperTest, ANearlyClosedLeafIsFoundFromItsDynamicFarHalfExtendedToTheHinge) {
  // office's o6 swings from -0.9 to -0.2 rad as the robot passes it and is
  // then behind the laser: at -0.2 only the far half of what the scans show
  // is dynamic (the hinge half lies in cells beside the wall, never
  // transient), 0.42-0.48 m, under the 0.5 m a leaf needs. Extended over the
  // scan's other returns on its line it is a leaf, and the door is found.
  // Without the extension the angle rests on the scans' polygon edges, which
  // registration error along the corridor moves: with the registration's
  // position prior off (as before it had one) o6 is then found only from a
  // view in mid-swing, if at all.
  MapperOptions noisy = WithPoseNoise();
  noisy.match_prior_weight = 0.0;
  MapperOptions unextended = noisy;
  unextended.extend_line_distance_m = 0.0;
  for (const auto& [o, expect_found] : {std::pair{noisy, true}, std::pair{unextended, false}}) {
    const MappedWorld w = MapWorld("maps/office-mapping.scenario.json", o);
    const DoorRow& o6 = w.eval.doors[5];
    ASSERT_EQ(o6.id, "o6");
    ASSERT_TRUE(o6.detectable);
    if (!expect_found) {
      // Without the extension o6 is found only from a view in mid-swing, if at all.
      EXPECT_TRUE(o6.found.empty() || o6.hinge_error_m > 0.03) << o6.hinge_error_m;
      continue;
    }
    ASSERT_FALSE(o6.found.empty());
    EXPECT_LT(o6.hinge_error_m, 0.02);
    EXPECT_LT(o6.closed_heading_error_rad, 0.05);
  }
}

TEST(DoorMapperTest, ALeafGlimpsedOverLessThanALeafsLengthIsNotSeenAtThatAngle) {
  // corridor-mapping's d1 (hinge (3, -0.08), 0.9 m) shown by one scan each at
  // 0 and -1 rad, from above: over its whole length it is detectable; when
  // the scan at -1 rad covers only 0.3 m of it, that angle was not seen.
  const Scenario s = LoadScenario(SourcePath("maps/corridor-mapping.scenario.json"));
  const RosMap truth = LoadRosMap(s.map_file);
  const Door& d1 = s.doors[0].door;
  ASSERT_EQ(d1.id, "d1");
  auto record = [&](double angle, double t0, double t1) {
    LogRecord r;
    const Pose2 laser(3.45, 1.0, -M_PI / 2);
    r.truth = TruthRecord{laser, {{"d1", angle}}};
    r.scan.angle_min_rad = -M_PI / 2;
    r.scan.angle_increment_rad = M_PI / 360;
    r.scan.range_max_m = 30.0;
    const Segment leaf = d1.Leaf(angle);
    const Vec2 u = (leaf.b - leaf.a).normalized();
    const Segment seen{leaf.a + t0 * u, leaf.a + t1 * u};
    for (int b = 0; b <= 360; ++b) {
      const double a = laser.theta + r.scan.BeamAngle(b);
      const Vec2 far = laser.translation() + 30.0 * Vec2(std::cos(a), std::sin(a));
      const auto hit = SegmentIntersection({laser.translation(), far}, seen);
      r.scan.ranges_m.push_back(hit ? static_cast<float>((*hit - laser.translation()).norm()) : 30.0f);
    }
    return r;
  };
  auto detectable = [&](double t0, double t1) {
    const std::vector<LogRecord> log = {record(0.0, 0.0, 0.9), record(-1.0, t0, t1)};
    return Evaluate(DoorMap{}, s, truth.grid, log, 0.35).doors[0].detectable;
  };
  EXPECT_TRUE(detectable(0.0, 0.9));
  EXPECT_TRUE(detectable(0.2, 0.8));
  EXPECT_FALSE(detectable(0.3, 0.6));
}

TEST(DoorMapperTest, DetectableMeansTheScansShowTheLeafAtTwoAngles) {
  // office o7 moves from -0.5 to -1.5 rad behind the robot: its new angle
  // stands edge-on to every later scan, so it is not detectable.
  const MappedWorld w = MapWorld("maps/office-mapping.scenario.json");
  ASSERT_EQ(w.eval.doors.size(), 7u);
  for (const DoorRow& row : w.eval.doors) {
    EXPECT_EQ(row.detectable, row.id != "o7") << row.id;
    if (row.id == "o7") {
      EXPECT_LT(row.seen_max_rad - row.seen_min_rad, 0.35);
    }
  }
}

TEST(DoorMapperTest, AFlushDoorSeenOpenThenClosedIsFoundFromTheWallEdge) {
  // corridor-mapping's d7 hangs flush with the corridor wall; here it is open
  // (0.6 rad, into the corridor) on the way out and closed on the way back,
  // when it is one polygon edge with the wall (the paper's Fig. 3, door 2).
  Scenario s = LoadScenario(SourcePath("maps/corridor-mapping.scenario.json"));
  ScenarioDoor& d7 = s.doors[6];
  ASSERT_EQ(d7.door.id, "d7");
  d7.angle_rad = 0.6;
  d7.schedule = {{0.0, 0.6}, {60.0, 0.0}};
  const RosMap truth = LoadRosMap(s.map_file);
  const std::vector<LogRecord> log = Simulate(s, truth.grid);
  const DoorMap dm = MapLog(log, truth.grid).Finish();
  const Door* found = nullptr;
  for (const Door& d : dm.doors) {
    if ((d.hinge - d7.door.hinge).norm() < 0.05) found = &d;
  }
  ASSERT_NE(found, nullptr);
  EXPECT_NEAR(std::abs(AngleDiff(found->closed_heading_rad, d7.door.closed_heading_rad)), 0.0, 0.05);
  EXPECT_NEAR(found->opening_max_rad - found->opening_min_rad, 0.6, 0.05);
  EXPECT_NEAR(found->length_m, d7.door.length_m, 0.05);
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
      EXPECT_NEAR(d.length_m, d8.length_m, 0.05);
      EXPECT_NEAR((d.hinge - d8.hinge).norm(), 0.0, 0.05);
      EXPECT_NEAR(std::abs(d.opening_max_rad - d.opening_min_rad), 0.5, 0.05);
    }
  }
  EXPECT_EQ(matched, 1);
  EXPECT_EQ(false_doors, 0);
}

TEST(DoorMapperTest, TheSidesOfAMovedBoxInTheIntelLogAreNoLeaves) {
  // Around scan 800 of the Intel lab's log something box-like moved (its
  // cells were free in the first pass): its sides, 0.7-0.95 m, are polygon
  // edges of dynamic returns meeting at corners. As a whole the object is
  // no line (Eq. 2) and gives no dynamic line; taken edge by edge, before
  // the test that the beams past an edge's ends are not dynamic, it made a
  // door hinged at its corner (2 doors instead of 1). FR079 got two more
  // doors the same way (14 instead of 12), gone with the test too.
  const std::string log = std::string(DOORNAV_SHARED_DATA_DIR) + "/carmen_corrected_ple/intel-corrected.log.gz";
  if (!std::filesystem::exists(log)) GTEST_SKIP() << "shared data not present";
  const std::string out = ::testing::TempDir() + "doornav_intel/m";
  const auto r = RunDoornav("map " + log + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const DoorMap dm = LoadDoorMap(out + ".doors.json");
  ASSERT_EQ(dm.doors.size(), 1u);
  EXPECT_NEAR(dm.doors[0].hinge.x(), 13.32, 0.05);
  EXPECT_NEAR(dm.doors[0].hinge.y(), -4.59, 0.05);
}

TEST(DoorMapperTest, TheRealFr079LogMapsWithItsWalls) {
  // FR079's walls were worn away (1,210 occupied cells) while max-range
  // beams (2 % of them read 81.9 m) cleared through them; now 7,330.
  const std::string log =
      std::string(DOORNAV_SHARED_DATA_DIR) + "/carmen_corrected_ple/freiburg-079-corrected.log.gz";
  if (!std::filesystem::exists(log)) GTEST_SKIP() << "shared data not present";
  const std::string out = ::testing::TempDir() + "doornav_fr079/m";
  const auto r = RunDoornav("map " + log + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const RosMap map = LoadRosMap(out + ".yaml");
  long occupied = 0;
  for (int i = 0; i < map.grid.width() * map.grid.height(); ++i) occupied += map.grid.State(i) == CellState::kOccupied;
  EXPECT_GT(occupied, 6000);
  // Its doors close, open and close again over the log: a door's closed
  // cells are not hit while it stands open, so the static angles stay its
  // own (MapperOptions::held_cells_min_fraction; at 5 % of the scans and
  // with any dynamic angle, 4 of them were lost).
  EXPECT_EQ(LoadDoorMap(out + ".doors.json").doors.size(), 12u);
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
  EXPECT_FALSE(report.contains("registration"));  // no noise added: nothing to compare with
  // With pose noise the report says how far it put the poses and how far
  // registration left them; another --noise-seed draws other noise.
  const std::string noisy = "map " + log + " --pose-noise 0.02 --pose-noise-theta 0.0087 --out " + dir + "/n";
  ASSERT_EQ(RunDoornav(noisy + " --json " + dir + "/n1.json").code, 0);
  ASSERT_EQ(RunDoornav(noisy + " --noise-seed 7 --json " + dir + "/n7.json").code, 0);
  const auto n1 = nlohmann::json::parse(ReadFile(dir + "/n1.json"));
  const auto n7 = nlohmann::json::parse(ReadFile(dir + "/n7.json"));
  ASSERT_TRUE(n1.contains("registration"));
  const auto& reg = n1["registration"];
  EXPECT_EQ(reg["scans"], report["scans"]);
  EXPECT_NEAR(reg["noise_rms"][0].get<double>(), 0.02, 0.003);
  EXPECT_NEAR(reg["noise_rms"][2].get<double>(), 0.0087, 0.001);
  // Across the corridor (y) and in heading registration removes most of it.
  EXPECT_LT(reg["registered_rms"][1].get<double>(), 0.5 * reg["noise_rms"][1].get<double>());
  EXPECT_LT(reg["registered_rms"][2].get<double>(), 0.5 * reg["noise_rms"][2].get<double>());
  EXPECT_EQ(n7["noise_seed"], 7);
  EXPECT_NE(n7["registration"]["noise_rms"][0], reg["noise_rms"][0]);
  EXPECT_EQ(RunDoornav("map /nonexistent.jsonl --out " + dir + "/x").code, 2);
}

}  // namespace
}  // namespace doornav::mapping
