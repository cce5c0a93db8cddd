#ifndef DOORNAV_SIM_SIMULATOR_H_
#define DOORNAV_SIM_SIMULATOR_H_

#include <functional>
#include <random>

#include "core/occupancy_grid.h"
#include "core/run_log.h"
#include "core/scenario.h"
#include "sim/laser_sim.h"
#include "sim/robot.h"
#include "sim/world.h"

namespace doornav::sim {

// The simulated robot in its world: true pose, noisy odometry, laser scans.
// Deterministic for a seed: all randomness comes from one seeded engine.
class Simulator {
 public:
  // `grid` holds the static walls (no door leaves); it must outlive this.
  Simulator(const Scenario& scenario, const OccupancyGrid& grid, uint64_t seed);

  // Drives with (v, w) for dt_s and advances the world. A move that would
  // collide is not made: the robot stops where it is, and true is returned.
  bool Step(double v_mps, double w_radps, double dt_s);

  // The scan at the present instant, with odometry for the motion since the
  // previous Observe() (noisy per the scenario's alpha1..alpha4) and the truth.
  LogRecord Observe();

  // Moves the robot without its odometry knowing (a kidnapping).
  void Teleport(const Pose2& map_T_robot);

  double time() const { return world_.time(); }
  const Pose2& true_pose() const { return true_pose_; }
  const Pose2& odom_pose() const { return odom_pose_; }
  double velocity() const { return v_; }
  double angular_velocity() const { return w_; }
  int collisions() const { return collisions_; }
  World& world() { return world_; }
  const World& world() const { return world_; }
  const Scenario& scenario() const { return scenario_; }
  const LaserSimulator& laser() const { return laser_; }

 private:
  Scenario scenario_;
  World world_;
  LaserSimulator laser_;
  CollisionChecker collisions_checker_;
  std::mt19937_64 rng_;
  Pose2 true_pose_;
  Pose2 odom_pose_;
  Pose2 last_observed_true_;
  double v_ = 0.0, w_ = 0.0;
  int collisions_ = 0;
  bool in_collision_ = false;
};

struct RunOptions {
  double physics_dt_s = 0.02;
  // Stop after this long; 0 picks 3x the route's driving time plus a minute.
  double max_time_s = 0.0;
};

struct RunSummary {
  int steps = 0;  // laser steps recorded
  double time_s = 0.0;
  int collisions = 0;
  bool route_finished = false;
  double distance_m = 0.0;  // true distance driven
};

// Drives a scenario's route (following the true pose) and calls `on_step`
// with every laser step, the first at t = 0.
RunSummary RunScenario(const Scenario& scenario, const OccupancyGrid& grid, uint64_t seed,
                       const std::function<void(const LogRecord&)>& on_step,
                       const RunOptions& options = {});

}  // namespace doornav::sim

#endif  // DOORNAV_SIM_SIMULATOR_H_
