#include "core/scenario.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace doornav {
namespace {

const char* kMinimal = R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]]})";

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "maps/x.scenario.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioTest, MinimalScenarioGetsDesignDefaults) {
  const Scenario s = ParseScenario(kMinimal, "maps/x.scenario.json");
  EXPECT_EQ(s.map_file, "maps/m.yaml");  // relative to the scenario file
  EXPECT_DOUBLE_EQ(s.robot.start.y, 2.0);
  EXPECT_DOUBLE_EQ(s.robot.radius_m, 0.3);
  EXPECT_DOUBLE_EQ(s.robot.speed_mps, 0.5);
  EXPECT_EQ(s.laser.beams, 541);
  EXPECT_NEAR(s.laser.fov_rad, 4.712, 1e-12);
  EXPECT_DOUBLE_EQ(s.laser.max_range_m, 30.0);
  EXPECT_DOUBLE_EQ(s.laser.mount.x, 0.2);
  EXPECT_NEAR(s.laser.angle_increment_rad(), 4.712 / 540, 1e-12);
  EXPECT_DOUBLE_EQ(s.odometry_noise[0], 0.05);
  EXPECT_TRUE(s.doors.empty());
  EXPECT_TRUE(s.people.empty());
  EXPECT_EQ(s.seed, 0u);
}

TEST(ScenarioTest, ParsesDesignExampleWithComments) {
  const char* text = R"({
    "name": "corridor-closed",
    "map": "corridor.yaml",                       // static walls, relative path
    "doors": [ {"id": "d3", "hinge": [12.40, 1.00], "length": 0.90,
                "closed_heading": 0.0, "opening_range": [0.0, 1.75], "angle": 0.0,
                "schedule": [[0.0, 0.0], [40.0, 1.2]]} ],
    "robot": {"start": [1.0, 1.0, 0.0], "radius": 0.3, "speed": 0.5},
    "route": [[5.0, 1.0], [28.0, 1.0]],
    "laser": {"fov": 4.712, "beams": 541, "max_range": 30.0, "sigma": 0.01,
              "short_rate": 0.0, "dropout_rate": 0.0, "rate_hz": 10, "mount": [0.2, 0.0, 0.0]},
    "odometry_noise": [0.05, 0.01, 0.05, 0.01],
    "people": [ {"radius": 0.25, "speed": 1.0, "path": [[3, 1], [20, 1]]} ],
    "seed": 1,
    "unknown_key": "ignored"
  })";
  const Scenario s = ParseScenario(text, "corridor-closed.scenario.json");
  EXPECT_EQ(s.name, "corridor-closed");
  ASSERT_EQ(s.doors.size(), 1u);
  EXPECT_EQ(s.doors[0].door.id, "d3");
  ASSERT_EQ(s.doors[0].schedule.size(), 2u);
  EXPECT_DOUBLE_EQ(s.doors[0].schedule[1].first, 40.0);
  ASSERT_EQ(s.route.size(), 2u);
  ASSERT_EQ(s.people.size(), 1u);
  EXPECT_EQ(s.people[0].path.size(), 2u);
  EXPECT_EQ(s.seed, 1u);
}

TEST(ScenarioTest, GoalsReplaceRoute) {
  const Scenario s = ParseScenario(
      R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "goals": [[1, 1, 0], [2, 2, 1.5]]})",
      "f.json");
  EXPECT_TRUE(s.route.empty());
  ASSERT_EQ(s.goals.size(), 2u);
  EXPECT_DOUBLE_EQ(s.goals[1].theta, 1.5);
}

TEST(ScenarioTest, ErrorsNameFileAndKey) {
  const std::string f = "maps/x.scenario.json";
  EXPECT_EQ(ErrorOf("{"), f + ": not valid JSON: byte 2");
  // Found by fuzzing: a number too large for a double escaped as nlohmann's
  // out_of_range instead of an InputError.
  EXPECT_NE(ErrorOf(R"({"seed": 1e999})").find(f + ": not valid JSON:"), std::string::npos);
  EXPECT_EQ(ErrorOf("[]"), f + ": must be a JSON object");
  EXPECT_EQ(ErrorOf(R"({"robot": {"start": [1, 2, 0]}, "route": [[5, 1]]})"), f + ": map: missing");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "route": [[5, 1]]})"), f + ": robot: missing");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {}, "route": [[5, 1]]})"),
            f + ": robot.start: missing");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2]}, "route": [[5, 1]]})"),
            f + ": robot.start: must be [x, y, theta]");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}})"),
            f + ": route: missing (give 'route' or 'goals')");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, "a"]]})"),
            f + ": route[0][1]: must be a number");
  EXPECT_EQ(ErrorOf(R"({"map": 3, "robot": {"start": [1, 2, 0]}, "route": [[5, 1]]})"),
            f + ": map: must be a string");
  EXPECT_EQ(
      ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0], "radius": -0.3}, "route": [[5, 1]]})"),
      f + ": robot.radius: must be > 0 (got -0.300000)");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]],
                        "laser": {"beams": 0}})"),
            f + ": laser.beams: must be a whole number in [1, 100000]");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]],
                        "laser": {"dropout_rate": 1.5}})"),
            f + ": laser.dropout_rate: must lie in [0, 1] (got 1.500000)");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]],
                        "odometry_noise": [0.1, 0.1]})"),
            f + ": odometry_noise: must be [alpha1, alpha2, alpha3, alpha4]");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]],
                        "doors": [{"id": "a", "hinge": [0, 0], "length": 0.9, "closed_heading": 0,
                                   "opening_range": [1.0, 0.5]}]})"),
            f + ": doors[0].opening_range: min must be < max");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]],
                        "doors": [{"id": "a", "hinge": [0, 0], "length": 0.9, "closed_heading": 0,
                                   "opening_range": [0, 1], "angle": 2.0}]})"),
            f + ": doors[0].angle: angle 2.000000 is outside opening_range");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]],
                        "doors": [{"id": "a", "hinge": [0, 0], "length": 0.9, "closed_heading": 0,
                                   "opening_range": [0, 1], "schedule": [[5, 0.5], [1, 0.2]]}]})"),
            f + ": doors[0].schedule[1]: times must not decrease");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]],
                        "people": [{"radius": 0.2}]})"),
            f + ": people[0].path: missing");
  EXPECT_EQ(ErrorOf(R"({"map": "m.yaml", "robot": {"start": [1, 2, 0]}, "route": [[5, 1]],
                        "seed": -4})"),
            f + ": seed: must be a non-negative integer");
}

TEST(ScenarioTest, LoadMissingFileNamesIt) {
  try {
    LoadScenario("/nonexistent/x.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.json: cannot open: No such file or directory");
  }
}

}  // namespace
}  // namespace doornav
