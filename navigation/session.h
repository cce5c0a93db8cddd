#ifndef DOORNAV_NAVIGATION_SESSION_H_
#define DOORNAV_NAVIGATION_SESSION_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/occupancy_grid.h"
#include "core/scenario.h"
#include "localization/door_filter.h"
#include "planning/planner.h"
#include "sim/simulator.h"

namespace doornav::navigation {

struct SessionOptions {
  // Plan on the static map alone and learn about closed doors only when the
  // laser shows the path blocked (the paper's Fig. 11, left).
  bool ignore_doors = false;
  planning::DoorPolicy policy = planning::DoorPolicy::kOptimistic;
  int particles = 3000;
  localization::MclOptions mcl;
  localization::DoorFilterOptions doors;
  planning::PlannerOptions planner;
  // Before the first plan the robot turns once on the spot, so the filter
  // sees the doors around it (both modes do the same).
  double warmup_turn_rad = 2.0 * M_PI;
  double warmup_turn_radps = 1.0;
  // Replanning: the remaining path is checked at every filter update; every
  // replan_period_s a fresh plan replaces it when shorter by this fraction.
  double replan_period_s = 2.0;
  double shorter_fraction = 0.2;
  // Laser points closer than the robot's radius to the path ahead (within
  // this distance along it) block it: they become obstacles for the planner.
  double blocked_lookahead_m = 1.0;
  // Only laser points at least this far from the static map's obstacles count.
  double unexpected_distance_m = 0.1;
  double goal_tolerance_m = 0.15;
  // A goal not reached this many simulated seconds after it was set fails
  // ("out of time"); a long-running server sets goals all day. Time paused
  // does not count.
  double max_time_s = 400.0;
};

// Door state as the session knows it (for snapshots and the planner).
struct SessionDoor {
  std::string id;
  Door door;
  double angle_rad = 0.0;
  double std_rad = 0.0;
  DoorState state = DoorState::kClosed;
  double true_angle_rad = 0.0;
  bool observed = false;
};

enum class GoalStatus { kIdle, kWarmup, kDriving, kReached, kFailed };
const char* GoalStatusName(GoalStatus s);

// Everything one instant of a session shows, immutable once built: the
// server hands it to handlers as std::shared_ptr<const SessionSnapshot>.
struct SessionSnapshot {
  uint64_t sequence = 0;
  double t_s = 0.0;
  Pose2 true_pose;
  localization::PoseEstimate estimate;
  std::vector<SessionDoor> doors;
  std::vector<Pose2> particles;  // thinned to at most 2000
  std::vector<double> particle_weights;
  int particle_count = 0;
  std::vector<Pose2> path;
  std::optional<Pose2> goal;
  std::vector<Pose2> via;
  size_t via_reached = 0;  // via points passed so far, in order
  bool paused = false;
  GoalStatus goal_status = GoalStatus::kIdle;
  std::string goal_message;
  std::string plan_status;
  double v_mps = 0.0, w_radps = 0.0;
  int replans = 0;
  int collisions = 0;
  double update_ms = 0.0;
  double plan_ms = 0.0;
  long filter_updates = 0;
  long plans = 0;
};

// The closed loop: the simulator drives the robot with velocity commands from
// a path follower that uses the *estimated* pose; the door-aware filter
// estimates pose and doors; the planner plans through the doors believed
// passable and replans when they change or the laser shows the path blocked.
class Session {
 public:
  Session(const Scenario& scenario, const OccupancyGrid& static_grid,
          const SessionOptions& options, uint64_t seed);

  // Plans from the current estimate through `via` to `goal` and starts
  // driving (after the warm-up turn, if it has not happened yet).
  planning::PlanResult SetGoal(const Pose2& goal, const std::vector<Pose2>& via);
  // Checks a goal without driving to it (the server validates requests).
  planning::PlanResult CheckGoal(const Pose2& goal, const std::vector<Pose2>& via) const;
  void CancelGoal();
  // While paused the robot stands still (the warm-up turn waits too); the
  // filter keeps running and the goal is kept. VDA 5050 startPause/stopPause.
  void SetPaused(bool paused) { paused_ = paused; }
  bool paused() const { return paused_; }

  // Advances one laser period: drive, observe, filter, replan.
  void Step();

  // Moves a door in the simulated world (clamped to its range); false for
  // an unknown id.
  bool CommandDoor(const std::string& id, double angle_rad);

  std::shared_ptr<const SessionSnapshot> Snapshot() const;

  GoalStatus goal_status() const { return goal_status_; }
  double time() const { return sim_.time(); }
  int replans() const { return replans_; }
  int collisions() const { return sim_.collisions(); }
  const std::vector<Pose2>& trajectory() const { return trajectory_; }
  double driven_m() const { return driven_m_; }
  const Scenario& scenario() const { return scenario_; }
  const OccupancyGrid& grid() const { return grid_; }
  const localization::DoorParticleFilter& filter() const { return *filter_; }
  const planning::Planner& planner() const { return planner_; }
  bool Contains(const Vec2& p) const { return grid_.ContainsWorld(p); }

 private:
  std::vector<planning::DoorBelief> Beliefs() const;
  // A request from `from` with the current door beliefs and policy.
  planning::PlanRequest Request(const Pose2& from, const Pose2& goal, std::vector<Pose2> via) const;
  planning::PlanResult PlanFrom(const Pose2& from) const;
  // Takes `path` as the plan and has the follower track it.
  void Follow(std::vector<Pose2> path);
  bool DetectBlocked(const LogRecord& r);
  void Replan(const std::string& why);

  Scenario scenario_;
  const OccupancyGrid& grid_;
  SessionOptions options_;
  sim::Simulator sim_;
  std::unique_ptr<localization::DoorParticleFilter> filter_;
  planning::Planner planner_;
  sim::RouteFollower follower_;

  GoalStatus goal_status_ = GoalStatus::kIdle;
  std::optional<Pose2> goal_;
  std::vector<Pose2> via_;
  size_t via_reached_ = 0;
  std::vector<Pose2> path_;
  std::vector<Vec2> blocked_points_;
  std::string goal_message_, plan_status_;
  double warmup_left_rad_ = 0.0;
  bool warmed_up_ = false;
  bool paused_ = false;
  double goal_set_t_ = 0.0;
  double last_replan_t_ = 0.0;
  int replans_ = 0;
  int collisions_seen_ = 0;
  long plans_ = 0;
  double plan_ms_ = 0.0;
  std::vector<Pose2> trajectory_;
  double driven_m_ = 0.0;
  LogRecord last_record_;
  uint64_t sequence_ = 0;
};

}  // namespace doornav::navigation

#endif  // DOORNAV_NAVIGATION_SESSION_H_
