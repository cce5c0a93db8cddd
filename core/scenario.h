#ifndef DOORNAV_CORE_SCENARIO_H_
#define DOORNAV_CORE_SCENARIO_H_

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/door.h"
#include "core/pose2.h"

namespace doornav {

// A door in a scenario: its geometry plus the true opening angle over time.
struct ScenarioDoor {
  Door door;
  double angle_rad = 0.0;  // the angle at t = 0 (and always, without a schedule)
  // Steps [t_s, angle_rad]: from t on the door heads for the angle at
  // kSwingRateRadPerS and holds it (DESIGN.md).
  std::vector<std::pair<double, double>> schedule;
};

struct RobotConfig {
  Pose2 start;
  double radius_m = 0.3;
  double speed_mps = 0.5;
};

struct LaserConfig {
  double fov_rad = 4.712;  // 270 deg, SICK S300-like
  int beams = 541;
  double max_range_m = 30.0;
  double sigma_m = 0.01;
  double short_rate = 0.0;    // fraction of beams that return a random short range
  double dropout_rate = 0.0;  // fraction of beams that return max range
  double rate_hz = 10.0;
  Pose2 mount{0.2, 0.0, 0.0};  // robot_T_laser

  double angle_min_rad() const { return -fov_rad / 2.0; }
  double angle_increment_rad() const { return beams > 1 ? fov_rad / (beams - 1) : 0.0; }
};

struct Person {
  double radius_m = 0.25;
  double speed_mps = 1.0;
  std::vector<Vec2> path;  // walked to its end and back, repeatedly
};

// Everything to run a simulation headless (DESIGN.md "Scenario").
struct Scenario {
  std::string file;      // the scenario file it was loaded from
  std::string name;
  std::string map_file;  // resolved: usable as a path from the working directory
  std::vector<ScenarioDoor> doors;
  RobotConfig robot;
  std::vector<Vec2> route;
  std::vector<Pose2> goals;  // subgoals, then the goal
  LaserConfig laser;
  std::array<double, 4> odometry_noise{0.05, 0.01, 0.05, 0.01};  // alpha1..alpha4
  std::vector<Person> people;
  uint64_t seed = 0;

  // The doors' geometry alone, without their true angles.
  std::vector<Door> DoorGeometry() const;
};

// The swing rate of scheduled doors (DESIGN.md: 2 rad/s).
inline constexpr double kSwingRateRadPerS = 2.0;

// Loads and validates a scenario JSON. Throws InputError naming the file and
// the key for a missing required key, a malformed value or a number out of
// range. Unknown keys are ignored.
Scenario LoadScenario(const std::string& path);
// The same from JSON text; `file` names it in errors and anchors the map path.
Scenario ParseScenario(const std::string& text, const std::string& file);

}  // namespace doornav

#endif  // DOORNAV_CORE_SCENARIO_H_
