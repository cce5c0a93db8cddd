#include "sim/simulator.h"

#include <cmath>

namespace doornav::sim {

Simulator::Simulator(const Scenario& scenario, const OccupancyGrid& grid, uint64_t seed)
    : scenario_(scenario),
      world_(scenario),
      laser_(grid),
      collisions_checker_(grid),
      rng_(seed),
      true_pose_(scenario.robot.start),
      odom_pose_(scenario.robot.start),
      last_observed_true_(scenario.robot.start) {}

bool Simulator::Step(double v, double w, double dt) {
  const Pose2 next = IntegrateUnicycle(true_pose_, v, w, dt);
  world_.SetTime(world_.time() + dt);
  const bool hit =
      collisions_checker_.Collides(next.translation(), scenario_.robot.radius_m, world_.obstacles());
  if (hit) {
    // Count each contact once, not every step it lasts.
    if (!in_collision_) ++collisions_;
    in_collision_ = true;
    v_ = w_ = 0.0;
    return true;
  }
  in_collision_ = false;
  true_pose_ = next;
  v_ = v;
  w_ = w;
  return false;
}

LogRecord Simulator::Observe() {
  const OdometryDelta truth = DecomposeMotion(last_observed_true_, true_pose_);
  odom_pose_ = ApplyDelta(odom_pose_, SampleNoisyDelta(truth, scenario_.odometry_noise, &rng_));
  last_observed_true_ = true_pose_;

  LogRecord r;
  r.t_s = world_.time();
  r.odom = odom_pose_;
  r.robot_T_laser = scenario_.laser.mount;
  laser_.Scan(true_pose_ * scenario_.laser.mount, scenario_.laser, world_.obstacles(), &rng_,
              &r.scan);
  TruthRecord t;
  t.pose = true_pose_;
  for (size_t i = 0; i < world_.doors().size(); ++i) {
    t.doors.emplace_back(world_.doors()[i].door.id, world_.door_angles()[i]);
  }
  r.truth = std::move(t);
  return r;
}

void Simulator::Teleport(const Pose2& map_T_robot) {
  true_pose_ = map_T_robot;
  last_observed_true_ = map_T_robot;  // odometry sees no motion
}

RunSummary RunScenario(const Scenario& scenario, const OccupancyGrid& grid, uint64_t seed,
                       const std::function<void(const LogRecord&)>& on_step,
                       const RunOptions& options) {
  Simulator sim(scenario, grid, seed);
  std::vector<Vec2> route = scenario.route;
  if (route.empty()) {
    for (const Pose2& g : scenario.goals) route.push_back(g.translation());
  }
  double route_length = 0.0;
  Vec2 prev = scenario.robot.start.translation();
  for (const Vec2& p : route) {
    route_length += (p - prev).norm();
    prev = p;
  }
  const double max_time = options.max_time_s > 0
                              ? options.max_time_s
                              : 3.0 * route_length / scenario.robot.speed_mps + 60.0;
  // The path the follower tracks starts where the robot stands.
  std::vector<Vec2> path = route;
  path.insert(path.begin(), scenario.robot.start.translation());
  RouteFollower follower(path, scenario.robot.speed_mps);
  const double scan_period = 1.0 / scenario.laser.rate_hz;
  RunSummary summary;
  double next_scan = 0.0;
  Pose2 last = sim.true_pose();
  while (true) {
    if (sim.time() + 1e-9 >= next_scan) {
      on_step(sim.Observe());
      ++summary.steps;
      next_scan += scan_period;
      if (follower.done() || sim.time() + 1e-9 >= max_time) break;
    }
    const auto [v, w] = follower.Command(sim.true_pose());
    sim.Step(v, w, std::min(options.physics_dt_s, next_scan - sim.time() + 1e-12));
    summary.distance_m += (sim.true_pose().translation() - last.translation()).norm();
    last = sim.true_pose();
  }
  summary.time_s = sim.time();
  summary.collisions = sim.collisions();
  summary.route_finished = follower.done();
  return summary;
}

}  // namespace doornav::sim
