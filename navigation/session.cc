#include "navigation/session.h"

#include <algorithm>
#include <cmath>

namespace doornav::navigation {

const char* GoalStatusName(GoalStatus s) {
  switch (s) {
    case GoalStatus::kIdle:
      return "idle";
    case GoalStatus::kWarmup:
      return "warmup";
    case GoalStatus::kDriving:
      return "driving";
    case GoalStatus::kReached:
      return "reached";
    case GoalStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

namespace {

localization::MclOptions FilterOptions(const SessionOptions& o, const Scenario& s) {
  localization::MclOptions m = o.mcl;
  m.max_particles = o.particles;
  m.min_particles = std::min(m.min_particles, o.particles);
  m.alpha = s.odometry_noise;
  return m;
}

}  // namespace

Session::Session(const Scenario& scenario, const OccupancyGrid& static_grid,
                 const SessionOptions& options, uint64_t seed)
    : scenario_(scenario),
      grid_(static_grid),
      options_(options),
      sim_(scenario, static_grid, seed),
      planner_(static_grid, scenario.DoorGeometry(), [&] {
        planning::PlannerOptions p = options.planner;
        p.robot_radius_m = scenario.robot.radius_m;
        return p;
      }()),
      follower_({}, scenario.robot.speed_mps) {
  filter_ = std::make_unique<localization::DoorParticleFilter>(
      static_grid, scenario.DoorGeometry(), FilterOptions(options, scenario), options.doors,
      scenario.laser.max_range_m, seed ^ 0x5bd1e995ULL);
  // The session starts where the scenario says, known roughly.
  filter_->InitGaussian(scenario.robot.start, 0.1, 0.05, options.particles);
  trajectory_.push_back(sim_.true_pose());
  last_record_ = sim_.Observe();
  filter_->Update(last_record_.odom, last_record_.scan, last_record_.robot_T_laser, last_record_.t_s);
  // The session begins with the warm-up turn, goal or not: the filter then
  // knows the pose and the doors around before anyone asks for a plan.
  warmup_left_rad_ = options.warmup_turn_rad;
  warmed_up_ = warmup_left_rad_ <= 0.0;
  if (!warmed_up_) {
    goal_status_ = GoalStatus::kWarmup;
    goal_message_ = "turning on the spot to localize and see the doors";
  }
}

std::vector<planning::DoorBelief> Session::Beliefs() const {
  std::vector<planning::DoorBelief> out;
  for (const localization::DoorEstimate& e : filter_->door_estimates()) {
    out.push_back({e.angle_rad, e.std_rad});
  }
  return out;
}

planning::PlanRequest Session::Request(const Pose2& from, const Pose2& goal,
                                       std::vector<Pose2> via) const {
  planning::PlanRequest req;
  req.start = from;
  req.goal = goal;
  req.via = std::move(via);
  req.doors = Beliefs();
  req.policy = options_.policy;
  req.ignore_doors = options_.ignore_doors;
  return req;
}

planning::PlanResult Session::PlanFrom(const Pose2& from) const {
  planning::PlanRequest req =
      Request(from, *goal_, {via_.begin() + static_cast<long>(via_reached_), via_.end()});
  // Points that block the path, except any the robot stands next to now
  // (it is there, so they cannot block its start).
  const double need = planner_.options().robot_radius_m + planner_.options().clearance_margin_m;
  for (const Vec2& p : blocked_points_) {
    if ((p - from.translation()).norm() > need + 0.05) req.obstacle_points.push_back(p);
  }
  return planner_.Plan(req);
}

planning::PlanResult Session::CheckGoal(const Pose2& goal, const std::vector<Pose2>& via) const {
  return planner_.Plan(Request(filter_->Estimate().pose, goal, via));
}

void Session::Follow(std::vector<Pose2> path) {
  path_ = std::move(path);
  std::vector<Vec2> pts;
  for (const Pose2& p : path_) pts.push_back(p.translation());
  follower_.Reset(pts);
}

planning::PlanResult Session::SetGoal(const Pose2& goal, const std::vector<Pose2>& via) {
  goal_ = goal;
  via_ = via;
  via_reached_ = 0;
  goal_set_t_ = sim_.time();
  blocked_points_.clear();
  if (!warmed_up_) {
    goal_status_ = GoalStatus::kWarmup;
    goal_message_ = "turning on the spot to see the doors before planning";
    planning::PlanResult r = CheckGoal(goal, via);
    // Shown until the plan after the turn replaces it.
    path_ = r.status == planning::PlanStatus::kSuccess ? r.path : std::vector<Pose2>{};
    plan_status_ = planning::PlanStatusName(r.status);
    if (r.status != planning::PlanStatus::kSuccess) {
      goal_status_ = GoalStatus::kFailed;
      goal_message_ = r.message;
    }
    return r;
  }
  const planning::PlanResult r = PlanFrom(filter_->Estimate().pose);
  ++plans_;
  plan_ms_ = r.plan_ms;
  plan_status_ = planning::PlanStatusName(r.status);
  if (r.status == planning::PlanStatus::kSuccess) {
    Follow(r.path);
    goal_status_ = GoalStatus::kDriving;
    goal_message_.clear();
    last_replan_t_ = sim_.time();
  } else {
    goal_status_ = GoalStatus::kFailed;
    goal_message_ = r.message;
    path_.clear();
  }
  return r;
}

void Session::CancelGoal() {
  goal_.reset();
  via_.clear();
  path_.clear();
  follower_.Reset({});
  goal_status_ = GoalStatus::kIdle;
  goal_message_ = "cancelled";
}

bool Session::CommandDoor(const std::string& id, double angle_rad) {
  for (size_t k = 0; k < scenario_.doors.size(); ++k) {
    if (scenario_.doors[k].door.id == id) {
      sim_.world().CommandDoor(static_cast<int>(k), angle_rad);
      return true;
    }
  }
  return false;
}

void Session::Replan(const std::string& why) {
  const Pose2 from = filter_->Estimate().pose;
  const planning::PlanResult r = PlanFrom(from);
  ++plans_;
  plan_ms_ = r.plan_ms;
  plan_status_ = planning::PlanStatusName(r.status);
  ++replans_;
  last_replan_t_ = sim_.time();
  if (r.status == planning::PlanStatus::kSuccess) {
    Follow(r.path);
    goal_message_ = "replanned: " + why;
  } else {
    // Stay put and try again later (a door may open, a person move on).
    follower_.Reset({});
    goal_message_ = "replanning (" + why + ") failed: " + r.message;
  }
}

bool Session::DetectBlocked(const LogRecord& r) {
  // Laser points closer than the robot's radius to the path ahead would hit
  // it: they block the path.
  if (path_.size() < 2) return false;
  const Pose2 est = filter_->Estimate().pose;
  const Pose2 map_T_laser = est * r.robot_T_laser;
  const double radius = scenario_.robot.radius_m;
  // The path ahead, from the robot along the polyline for lookahead_m.
  std::vector<Segment> ahead;
  Vec2 from = est.translation();
  double left = options_.blocked_lookahead_m;
  for (size_t i = follower_.segment() + 1; i < path_.size() && left > 0; ++i) {
    const Vec2 to = path_[i].translation();
    const double len = (to - from).norm();
    const Vec2 end = len > left ? from + (to - from) * (left / len) : to;
    ahead.push_back({from, end});
    left -= len;
    from = to;
  }
  bool blocked = false;
  for (int i = 0; i < r.scan.size(); ++i) {
    if (!r.scan.IsValid(i) || r.scan.ranges_m[i] > options_.blocked_lookahead_m + radius) continue;
    const Vec2 p = r.scan.Endpoint(i, map_T_laser);
    // Walls are in the planner's map already: only what the static map does
    // not explain (a door leaf, a person) can newly block the way.
    if (filter_->field().Distance(p.x(), p.y()) < options_.unexpected_distance_m) continue;
    for (const Segment& s : ahead) {
      if (PointSegmentDistance(p, s) < radius) {
        // Keep one point per 5 cm.
        bool known = false;
        for (const Vec2& q : blocked_points_) known |= (q - p).norm() < 0.05;
        if (!known) blocked_points_.push_back(p);
        blocked = true;
        break;
      }
    }
  }
  return blocked;
}

void Session::Step() {
  const double period = 1.0 / scenario_.laser.rate_hz;
  const double dt = 0.02;
  if (paused_) goal_set_t_ += period;  // time paused does not count against the goal
  double done_t = 0.0;
  while (done_t + 1e-9 < period) {
    const double h = std::min(dt, period - done_t);
    double v = 0.0, w = 0.0;
    if (paused_) {
      // stand still
    } else if (!warmed_up_) {
      w = options_.warmup_turn_radps;
    } else if (goal_status_ == GoalStatus::kDriving) {
      // The follower steers by the estimate (carried forward by odometry
      // since the filter's last update), never by the truth.
      std::tie(v, w) = follower_.Command(filter_->Estimate().pose);
    }
    const Pose2 before = sim_.true_pose();
    sim_.Step(v, w, h);
    driven_m_ += (sim_.true_pose().translation() - before.translation()).norm();
    if (!warmed_up_) {
      warmup_left_rad_ -= std::abs(AngleDiff(sim_.true_pose().theta, before.theta));
    }
    done_t += h;
  }
  last_record_ = sim_.Observe();
  const bool updated =
      filter_->Update(last_record_.odom, last_record_.scan, last_record_.robot_T_laser, last_record_.t_s);
  trajectory_.push_back(sim_.true_pose());
  ++sequence_;

  if (!warmed_up_ && warmup_left_rad_ <= 0.0) {
    warmed_up_ = true;
    if (goal_) {
      const std::vector<Pose2> via = via_;
      SetGoal(*goal_, via);
    } else {
      goal_status_ = GoalStatus::kIdle;
      goal_message_.clear();
    }
  }
  if (goal_status_ != GoalStatus::kDriving) return;

  const Pose2 est = filter_->Estimate().pose;
  if (via_reached_ < via_.size() &&
      (via_[via_reached_].translation() - est.translation()).norm() < 0.3) {
    ++via_reached_;
  }
  if (follower_.done() && !path_.empty() &&
      (goal_->translation() - est.translation()).norm() < 0.3) {
    goal_status_ = GoalStatus::kReached;
    goal_message_ = "goal reached";
    return;
  }
  if (sim_.time() - goal_set_t_ > options_.max_time_s) {
    goal_status_ = GoalStatus::kFailed;
    goal_message_ = "out of time";
    return;
  }
  if (sim_.collisions() > collisions_seen_) {
    // Touched something (tracking error in a tight spot, a person): plan
    // afresh from where the robot is; the follower then leads it away.
    collisions_seen_ = sim_.collisions();
    Replan("recovering from a collision");
    return;
  }
  if (DetectBlocked(last_record_)) {
    Replan("the laser shows the path blocked");
    return;
  }
  if (path_.empty() || follower_.waypoints().empty()) {
    // The last replanning failed: try again now and then.
    if (sim_.time() - last_replan_t_ > options_.replan_period_s) Replan("retry");
    return;
  }
  if (updated && !options_.ignore_doors) {
    // The path still ahead, from the start of the segment being followed.
    std::vector<Pose2> ahead(path_.begin() + static_cast<long>(follower_.segment()), path_.end());
    if (planner_.PathBlockedByDoors(ahead, Beliefs(), options_.policy)) {
      Replan("a door on the path is now believed closed");
      return;
    }
  }
  if (!options_.ignore_doors && sim_.time() - last_replan_t_ > options_.replan_period_s) {
    last_replan_t_ = sim_.time();
    std::vector<Pose2> remaining{est};
    for (size_t i = follower_.segment() + 1; i < path_.size(); ++i) remaining.push_back(path_[i]);
    const planning::PlanResult fresh = PlanFrom(est);
    ++plans_;
    if (fresh.status == planning::PlanStatus::kSuccess &&
        fresh.length_m < (1.0 - options_.shorter_fraction) * planning::PathLength(remaining)) {
      ++replans_;
      Follow(fresh.path);
      goal_message_ = "replanned: a much shorter way opened";
    }
  }
}

std::shared_ptr<const SessionSnapshot> Session::Snapshot() const {
  auto s = std::make_shared<SessionSnapshot>();
  s->sequence = sequence_;
  s->t_s = sim_.time();
  s->true_pose = sim_.true_pose();
  s->estimate = filter_->Estimate();
  const auto& est = filter_->door_estimates();
  for (size_t k = 0; k < scenario_.doors.size(); ++k) {
    SessionDoor d;
    d.door = scenario_.doors[k].door;
    d.id = d.door.id;
    d.angle_rad = est[k].angle_rad;
    d.std_rad = est[k].std_rad;
    d.state = est[k].state;
    d.true_angle_rad = sim_.world().door_angles()[k];
    d.observed = est[k].observed_weight >= 0.5;
    s->doors.push_back(d);
  }
  const localization::ParticleArrays& p = filter_->particles();
  s->particle_count = static_cast<int>(p.size());
  const size_t stride = std::max<size_t>(1, p.size() / 2000);
  const std::vector<double>& w = filter_->weights();
  for (size_t i = 0; i < p.size(); i += stride) {
    s->particles.emplace_back(p.x[i], p.y[i], p.theta[i]);
    s->particle_weights.push_back(w[i]);
  }
  s->path = path_;
  s->goal = goal_;
  s->via = via_;
  s->via_reached = via_reached_;
  s->paused = paused_;
  s->goal_status = goal_status_;
  s->goal_message = goal_message_;
  s->plan_status = plan_status_;
  s->v_mps = sim_.velocity();
  s->w_radps = sim_.angular_velocity();
  s->replans = replans_;
  s->collisions = sim_.collisions();
  s->update_ms = filter_->last_update_ms();
  s->plan_ms = plan_ms_;
  s->filter_updates = filter_->updates();
  s->plans = plans_;
  return s;
}

}  // namespace doornav::navigation
