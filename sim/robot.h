#ifndef DOORNAV_SIM_ROBOT_H_
#define DOORNAV_SIM_ROBOT_H_

#include <array>
#include <random>
#include <vector>

#include "core/occupancy_grid.h"
#include "core/odometry_model.h"
#include "core/pose2.h"
#include "sim/laser_sim.h"

namespace doornav::sim {

// Unicycle motion: exact integration of (v, w) over dt.
Pose2 IntegrateUnicycle(const Pose2& pose, double v_mps, double w_radps, double dt_s);

// Whether a robot disc at `center` overlaps an occupied grid cell, a leaf
// board or a person.
class CollisionChecker {
 public:
  explicit CollisionChecker(const OccupancyGrid& grid);
  bool Collides(const Vec2& center, double radius_m, const DynamicObstacles& obstacles) const;
  bool CollidesWithGrid(const Vec2& center, double radius_m) const;

 private:
  const OccupancyGrid& grid_;
  std::vector<uint8_t> occupied_;
};

// Follows a polyline of waypoints by pure pursuit at a set cruise speed: it
// steers to a point a lookahead ahead on the path, turns on the spot when
// that point is far off its heading, and slows down near the end.
struct RouteFollowerOptions {
  double lookahead_m = 0.35;
  double max_angular_radps = 1.5;
  double turn_in_place_rad = 1.0;   // heading error above which it stops and turns
  double goal_tolerance_m = 0.1;
};

class RouteFollower {
 public:
  RouteFollower(std::vector<Vec2> waypoints, double speed_mps,
                const RouteFollowerOptions& options = {});
  // The velocity command (v, w) from the robot's pose as it believes it to be.
  std::pair<double, double> Command(const Pose2& map_T_robot);
  bool done() const { return done_; }
  void Reset(std::vector<Vec2> waypoints);
  const std::vector<Vec2>& waypoints() const { return waypoints_; }
  // Index of the waypoint that starts the segment being followed.
  size_t segment() const { return segment_; }

 private:
  std::vector<Vec2> waypoints_;
  double speed_mps_;
  RouteFollowerOptions options_;
  size_t segment_ = 0;  // index of the segment's start waypoint
  bool done_ = false;
};

}  // namespace doornav::sim

#endif  // DOORNAV_SIM_ROBOT_H_
