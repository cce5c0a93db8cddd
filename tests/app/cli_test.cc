// Runs the real `doornav` binary and checks its exit codes and messages.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/file_util.h"
#include "core/ros_map.h"
#include "core/scenario.h"
#include "tests/test_util.h"

namespace doornav {
namespace {

using testing::RunDoornav;

int CountLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(CliTest, HelpListsEveryDesignCommand) {
  const auto r = RunDoornav("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* cmd : {"simulate", "render", "map", "localize", "plan", "navigate",
                          "experiment", "serve", "check"}) {
    EXPECT_NE(r.out.find(std::string("  ") + cmd), std::string::npos) << cmd;
  }
  EXPECT_NE(r.out.find("--log-level"), std::string::npos);
}

TEST(CliTest, NoCommandIsBadInput) { EXPECT_EQ(RunDoornav("").code, 2); }

TEST(CliTest, UnknownOptionIsBadInput) { EXPECT_EQ(RunDoornav("check --no-such-flag x").code, 2); }

using CliFilesTest = testing::TempDirTest;

TEST_F(CliFilesTest, MalformedYamlPrintsOneLineAndExits2) {
  const std::string yaml = Write("bad.yaml", "image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n");
  const auto r = RunDoornav("check " + yaml);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(CountLines(r.out), 1) << r.out;
  EXPECT_EQ(r.out, "doornav: " + yaml + ": key 'resolution' must be a positive number\n");
}

TEST_F(CliFilesTest, MalformedPgmPrintsOneLineAndExits2) {
  const std::string pgm = Write("m.pgm", "P5\n50 50\n255\nxx");
  const std::string yaml = Write("m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const auto r = RunDoornav("check " + yaml);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "doornav: " + pgm + ": bad PGM: truncated: 2 of 2500 pixels\n");
}

TEST_F(CliFilesTest, MalformedScenarioPrintsOneLineAndExits2) {
  const std::string s = Write("x.scenario.json", R"({"map": "m.yaml", "robot": {"start": [0, 0]}, "route": [[1, 1]]})");
  const auto r = RunDoornav("check " + s);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "doornav: " + s + ": robot.start: must be [x, y, theta]\n");
}

TEST_F(CliFilesTest, GlobalLocalizationWithRecoveryReportsItsSettingsAndRuns) {
  const std::string json = Path("g.json");
  const auto r = RunDoornav(std::string("localize ") + DOORNAV_SOURCE_DIR +
                            "/maps/corridor-partial.scenario.json --method doors --global --augmented "
                            "--sigma-hit 0.2 --particles 2000 --min-particles 1000 --runs 3 --seed 100 "
                            "--json " + json);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(ReadFile(json));
  EXPECT_TRUE(j["augmented"].get<bool>());
  EXPECT_DOUBLE_EQ(j["sigma_hit_m"].get<double>(), 0.2);
  EXPECT_EQ(j["min_particles"].get<int>(), 1000);
  ASSERT_EQ(j["per_run"].size(), 3u);
  // KLD adaptation shrinks the set from 2,000, never below the floor.
  for (const auto& run : j["per_run"]) {
    EXPECT_GE(run["particles_mean"].get<double>(), 1000.0) << run.dump();
    EXPECT_LT(run["particles_mean"].get<double>(), 2000.0) << run.dump();
  }
  // The success rate is the share of runs localized, and a localized run
  // ends converged within 0.3 m of the truth.
  int localized = 0;
  for (const auto& run : j["per_run"]) {
    if (run["localized"].get<bool>()) {
      ++localized;
      EXPECT_LT(run["final_error_m"].get<double>(), 0.3) << run.dump();
    }
  }
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), localized / 3.0);
}

TEST_F(CliFilesTest, GoodMapIsDescribed) {
  const auto r = RunDoornav(std::string("check ") + DOORNAV_SOURCE_DIR + "/tests/data/tiny_map.yaml");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("ROS map 4x3 cells at 0.100 m (trinary)"), std::string::npos) << r.out;
}

TEST_F(CliFilesTest, MapReportCountsTheGridsCellsAndThoseInTheTruesWalls) {
  const std::string scenario = testing::SourcePath("maps/corridor-partial.scenario.json");
  const std::string log = Path("run.jsonl");
  ASSERT_EQ(RunDoornav("simulate " + scenario + " --out " + log).code, 0);
  const auto r = RunDoornav("map " + log + " --out " + Path("m") + " --truth " + scenario + " --json " + Path("r.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(Path("r.json")));
  const OccupancyGrid ours = LoadRosMap(Path("m.yaml")).grid;
  const OccupancyGrid truth = LoadRosMap(LoadScenario(scenario).map_file).grid;
  long free = 0, unknown = 0, occupied = 0, in_walls = 0;
  for (int i = 0; i < ours.width() * ours.height(); ++i) {
    const CellState s = ours.State(i);
    free += s == CellState::kFree;
    unknown += s == CellState::kUnknown;
    if (s != CellState::kOccupied) continue;
    ++occupied;
    in_walls += truth.StateAt(ours.CellToWorld({i % ours.width(), i / ours.width()})) == CellState::kOccupied;
  }
  EXPECT_GT(occupied, 100);
  EXPECT_EQ(j["grid_cells"]["free"].get<long>(), free);
  EXPECT_EQ(j["grid_cells"]["unknown"].get<long>(), unknown);
  EXPECT_EQ(j["grid_cells"]["occupied"].get<long>(), occupied);
  EXPECT_EQ(j["occupied_cells"].get<long>(), occupied);
  EXPECT_EQ(j["true_occupied_cells"].get<long>(), in_walls);
  EXPECT_GT(in_walls, 0.9 * occupied);
}

}  // namespace
}  // namespace doornav
