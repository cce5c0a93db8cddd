#include "planning/planner.h"

#include <ompl/base/Planner.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/CostConvergenceTerminationCondition.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <queue>

namespace doornav::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* PlanStatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kBlockedByDoor:
      return "blocked_by_door";
  }
  return "unknown";
}

double PathLength(const std::vector<Pose2>& path) {
  double len = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    len += (path[i].translation() - path[i - 1].translation()).norm();
  }
  return len;
}

CollisionModel::CollisionModel(const OccupancyGrid& grid, const std::vector<Door>& doors,
                               const PlannerOptions& options)
    : grid_(grid), doors_(doors), options_(options) {
  need_m_ = options.robot_radius_m + options.clearance_margin_m;
  // Distance transform over free cells: occupied and unknown cells are
  // obstacles (a planner must not route through space nobody has seen).
  cv::Mat src(grid.height(), grid.width(), CV_8UC1);
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      src.at<uint8_t>(y, x) = grid.State(CellIndex{x, y}) == CellState::kFree ? 255 : 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  clearance_.resize(static_cast<size_t>(grid.width()) * grid.height());
  const double res = grid.resolution();
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      // Centre to the nearest obstacle cell's centre, less half a cell to its
      // face (Clearance() subtracts the query's offset from the centre).
      clearance_[static_cast<size_t>(y) * grid.width() + x] =
          static_cast<float>(dist.at<float>(y, x) * res - 0.5 * res);
    }
  }
  SetDoors({}, DoorPolicy::kOptimistic, true);
}

void CollisionModel::SetDoors(const std::vector<DoorBelief>& beliefs, DoorPolicy policy,
                              bool ignore_doors) {
  obstacle_segments_.clear();
  obstacle_owner_.clear();
  if (ignore_doors) return;
  for (size_t k = 0; k < doors_.size(); ++k) {
    const Door& d = doors_[k];
    DoorBelief b;
    if (k < beliefs.size()) {
      b = beliefs[k];
    } else {
      b.angle_rad = 0.5 * (d.opening_min_rad + d.opening_max_rad);
      b.std_rad = 1e9;  // nothing known
    }
    const DoorState state = d.Classify(b.angle_rad);
    const bool uncertain = b.std_rad > options_.uncertain_std_rad;
    std::optional<double> leaf;
    if (!uncertain) {
      leaf = b.angle_rad;  // closed blocks the doorway, else the leaf stands where it is
    } else if (policy == DoorPolicy::kOptimistic) {
      if (state == DoorState::kClosed) leaf = b.angle_rad;
    } else {
      leaf = state == DoorState::kOpen ? b.angle_rad : 0.0;
    }
    if (leaf) {
      obstacle_segments_.push_back(d.Leaf(*leaf));
      obstacle_owner_.push_back(static_cast<int>(k));
    }
  }
}

bool CollisionModel::InBounds(const Vec2& p) const { return grid_.ContainsWorld(p); }

double CollisionModel::Clearance(const Vec2& p) const {
  const CellIndex c = grid_.WorldToCell(p);
  if (!grid_.InBounds(c)) return -1.0;
  // Distance fields are 1-Lipschitz: the clearance at p is at least the
  // centre's less p's offset from the centre (exact at the centre).
  return clearance_[grid_.Index(c)] - (p - grid_.CellToWorld(c)).norm();
}

bool CollisionModel::ValidIgnoringDoors(const Vec2& p) const { return Clearance(p) >= need_m_; }

bool CollisionModel::Valid(const Vec2& p) const {
  if (!ValidIgnoringDoors(p)) return false;
  const double need = need_m_ + options_.leaf_half_thickness_m;
  for (const Segment& s : obstacle_segments_) {
    if (PointSegmentDistance(p, s) < need) return false;
  }
  const double need2 = need_m_ * need_m_;
  for (const Vec2& q : points_) {
    if ((q - p).squaredNorm() < need2) return false;
  }
  return true;
}

std::vector<int> CollisionModel::BlockingDoors(const Vec2& p) const {
  std::vector<int> out;
  const double need = need_m_ + options_.leaf_half_thickness_m;
  for (size_t i = 0; i < obstacle_segments_.size(); ++i) {
    if (PointSegmentDistance(p, obstacle_segments_[i]) < need) out.push_back(obstacle_owner_[i]);
  }
  return out;
}

bool CollisionModel::SegmentValid(const Vec2& a, const Vec2& b) const {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / options_.check_resolution_m)));
  for (int i = 0; i <= n; ++i) {
    if (!Valid(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

namespace {

// Breadth-first reachability over cells valid under `valid`.
template <typename Valid>
bool Reachable(const CollisionModel& m, const Vec2& a, const Vec2& b, const Valid& valid) {
  const OccupancyGrid& g = m.grid();
  const CellIndex ca = g.WorldToCell(a), cb = g.WorldToCell(b);
  if (!g.InBounds(ca) || !g.InBounds(cb)) return false;
  std::vector<uint8_t> seen(static_cast<size_t>(g.width()) * g.height(), 0);
  std::deque<CellIndex> queue{ca};
  seen[g.Index(ca)] = 1;
  while (!queue.empty()) {
    const CellIndex c = queue.front();
    queue.pop_front();
    if (c == cb) return true;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if (!g.InBounds(n) || seen[g.Index(n)]) continue;
        seen[g.Index(n)] = 1;
        if (n == cb || valid(g.CellToWorld(n))) queue.push_back(n);
      }
    }
  }
  return false;
}

std::vector<Pose2> WithHeadings(const std::vector<Vec2>& pts, double final_heading) {
  std::vector<Pose2> out;
  for (size_t i = 0; i < pts.size(); ++i) {
    double h = final_heading;
    if (i + 1 < pts.size()) {
      const Vec2 d = pts[i + 1] - pts[i];
      h = std::atan2(d.y(), d.x());
    }
    out.emplace_back(pts[i].x(), pts[i].y(), h);
  }
  return out;
}

class ValidityChecker : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, const CollisionModel& m)
      : ob::StateValidityChecker(si), m_(m) {}
  bool isValid(const ob::State* s) const override {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return m_.Valid({v->values[0], v->values[1]});
  }
  double clearance(const ob::State* s) const override {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
    return m_.Clearance({v->values[0], v->values[1]});
  }

 private:
  const CollisionModel& m_;
};

enum class LegOutcome { kOk, kTimeout };

LegOutcome PlanLeg(const CollisionModel& model, const PlannerOptions& options, const Vec2& a,
                   const Vec2& b, std::vector<Vec2>* out) {
  // Fast path: a free straight line is optimal.
  if (model.SegmentValid(a, b)) {
    *out = {a, b};
    return LegOutcome::kOk;
  }
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, model.min_corner().x());
  bounds.setLow(1, model.min_corner().y());
  bounds.setHigh(0, model.max_corner().x());
  bounds.setHigh(1, model.max_corner().y());
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  ss.setStateValidityChecker(std::make_shared<ValidityChecker>(si, model));
  const double extent = space->getMaximumExtent();
  si->setStateValidityCheckingResolution(options.check_resolution_m / extent);
  ob::ScopedState<> start(space), goal(space);
  start[0] = a.x();
  start[1] = a.y();
  goal[0] = b.x();
  goal[1] = b.y();
  ss.setStartAndGoalStates(start, goal, 0.05);
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  auto make = [&](const std::string& name) -> ob::PlannerPtr {
    if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
    if (name == "informedrrtstar") return std::make_shared<og::InformedRRTstar>(si);
    return std::make_shared<og::BITstar>(si);
  };
  ss.setPlanner(make(options.planner));
  ss.setup();
  // Stop at the budget, or earlier once the solution cost has converged
  // (the running mean of the last 10 improvements moves by < 1 %).
  ob::ProblemDefinitionPtr pdef = ss.getProblemDefinition();
  ob::PlannerStatus status = ss.solve(ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(options.time_budget_s),
      ob::CostConvergenceTerminationCondition(pdef, 10, 0.01)));
  if (status != ob::PlannerStatus::EXACT_SOLUTION && options.planner != "rrtconnect") {
    // Narrow doorways can starve an optimising planner's early batches: a
    // bidirectional RRT gets through them fast, and the simplifier below
    // shortens its path.
    ss.clear();
    ss.setPlanner(make("rrtconnect"));
    ss.setup();
    status = ss.solve(ob::timedPlannerTerminationCondition(2.0 * options.time_budget_s));
  }
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return LegOutcome::kTimeout;
  og::PathGeometric path = ss.getSolutionPath();
  og::PathSimplifier simplifier(si);
  simplifier.simplify(path, options.simplify_time_s);
  out->clear();
  for (size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* v = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    out->emplace_back(v->values[0], v->values[1]);
  }
  // The goal region has a tolerance: end exactly at the goal.
  if (!out->empty() && (out->back() - b).norm() > 1e-9) {
    if (model.SegmentValid(out->back(), b)) {
      out->push_back(b);
    }
  }
  return LegOutcome::kOk;
}

}  // namespace

Planner::Planner(const OccupancyGrid& grid, const std::vector<Door>& doors,
                 const PlannerOptions& options)
    : grid_(grid),
      doors_(doors),
      options_(options),
      base_model_(std::make_unique<CollisionModel>(grid, doors, options)) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  // OMPL's sampling draws from one process-wide seed, which can be set only
  // before its first random number generator exists: fix it once, so plans
  // repeat from run to run (up to the planner's wall-clock budget).
  static std::once_flag seeded;
  std::call_once(seeded, [] { ompl::RNG::setSeed(42); });
}

Planner::~Planner() = default;

PlanResult Planner::Plan(const PlanRequest& request) const {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result;
  CollisionModel model = *base_model_;  // the clearance map is computed once
  model.SetDoors(request.doors, request.policy, request.ignore_doors);
  model.SetObstaclePoints(request.obstacle_points);
  auto finish = [&](PlanStatus s, std::string message) {
    result.status = s;
    result.message = std::move(message);
    result.plan_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (s != PlanStatus::kSuccess) result.path.clear();
    result.length_m = PathLength(result.path);
    return result;
  };
  std::vector<Pose2> stops = request.via;
  stops.push_back(request.goal);
  Vec2 start = request.start.translation();
  if (!model.Valid(start) && model.InBounds(start)) {
    // A robot that stands a little inside the planner's safety margin (in a
    // tight doorway, say) plans from the nearest free point within 0.25 m.
    double best = 1e9;
    const double res = grid_.resolution() / 2;
    for (double dy = -0.25; dy <= 0.25; dy += res) {
      for (double dx = -0.25; dx <= 0.25; dx += res) {
        const Vec2 q = start + Vec2(dx, dy);
        const double d = std::hypot(dx, dy);
        if (d < best && d <= 0.25 && model.Valid(q)) {
          best = d;
          start = q;
        }
      }
    }
  }
  if (!model.Valid(start)) {
    return finish(PlanStatus::kInvalidStart,
                  model.InBounds(request.start.translation()) ? "start is in collision"
                                                              : "start is outside the map");
  }
  for (size_t i = 0; i < stops.size(); ++i) {
    const Vec2 p = stops[i].translation();
    if (!model.ValidIgnoringDoors(p) || (!model.Valid(p) && model.BlockingDoors(p).empty())) {
      result.failed_leg = static_cast<int>(i);
      return finish(PlanStatus::kInvalidGoal,
                    std::string(i + 1 == stops.size() ? "goal" : "via point " + std::to_string(i)) +
                        (model.InBounds(p) ? " is in collision or unknown space"
                                           : " is outside the map"));
    }
    if (!model.Valid(p)) {
      result.failed_leg = static_cast<int>(i);
      for (int k : model.BlockingDoors(p)) result.blocking_doors.push_back(doors_[k].id);
      return finish(PlanStatus::kBlockedByDoor, "a door leaf stands on the goal");
    }
  }
  std::vector<Vec2> joined{request.start.translation()};
  if ((start - request.start.translation()).norm() > 1e-9) joined.push_back(start);
  Vec2 from = start;
  for (size_t i = 0; i < stops.size(); ++i) {
    const Vec2 to = stops[i].translation();
    result.failed_leg = static_cast<int>(i);
    if (!Reachable(model, from, to, [&](const Vec2& p) { return model.Valid(p); })) {
      if (Reachable(model, from, to, [&](const Vec2& p) { return model.ValidIgnoringDoors(p); })) {
        // Which doors: those whose leaves stand on the static map's path.
        std::vector<Vec2> cells;
        GridAStarLength(*base_model_, from, to, &cells);
        for (const Vec2& c : cells) {
          for (int k : model.BlockingDoors(c)) {
            const std::string& id = doors_[k].id;
            if (std::find(result.blocking_doors.begin(), result.blocking_doors.end(), id) ==
                result.blocking_doors.end()) {
              result.blocking_doors.push_back(id);
            }
          }
        }
        return finish(PlanStatus::kBlockedByDoor, "every way is blocked by a closed door");
      }
      return finish(PlanStatus::kNoPath, "no free path to the " +
                                             std::string(i + 1 == stops.size() ? "goal" : "via point"));
    }
    std::vector<Vec2> leg;
    if (PlanLeg(model, options_, from, to, &leg) != LegOutcome::kOk) {
      return finish(PlanStatus::kTimeout, "the planner found no path within its time budget");
    }
    joined.insert(joined.end(), leg.begin() + 1, leg.end());
    from = to;
  }
  result.failed_leg = -1;
  result.path = WithHeadings(joined, request.goal.theta);
  return finish(PlanStatus::kSuccess, "");
}

bool Planner::PathValid(const std::vector<Pose2>& path, const std::vector<DoorBelief>& doors,
                        DoorPolicy policy, bool ignore_doors,
                        const std::vector<Vec2>& obstacle_points) const {
  CollisionModel model = *base_model_;
  model.SetDoors(doors, policy, ignore_doors);
  model.SetObstaclePoints(obstacle_points);
  for (size_t i = 1; i < path.size(); ++i) {
    if (!model.SegmentValid(path[i - 1].translation(), path[i].translation())) return false;
  }
  return true;
}

bool Planner::PathBlockedByDoors(const std::vector<Pose2>& path,
                                 const std::vector<DoorBelief>& doors, DoorPolicy policy) const {
  CollisionModel model = *base_model_;
  model.SetDoors(doors, policy, false);
  const double need = options_.robot_radius_m + options_.clearance_margin_m +
                      options_.leaf_half_thickness_m;
  for (size_t i = 1; i < path.size(); ++i) {
    const Segment s{path[i - 1].translation(), path[i].translation()};
    for (const Segment& leaf : model.door_obstacles()) {
      // Segment-to-segment distance: zero if they cross, else the least of
      // the four end-point distances.
      const double d =
          SegmentIntersection(s, leaf)
              ? 0.0
              : std::min({PointSegmentDistance(s.a, leaf), PointSegmentDistance(s.b, leaf),
                          PointSegmentDistance(leaf.a, s), PointSegmentDistance(leaf.b, s)});
      if (d < need) return true;
    }
  }
  return false;
}

double GridAStarLength(const CollisionModel& m, const Vec2& start, const Vec2& goal,
                       std::vector<Vec2>* path) {
  const OccupancyGrid& g = m.grid();
  const CellIndex cs = g.WorldToCell(start), cg = g.WorldToCell(goal);
  if (!g.InBounds(cs) || !g.InBounds(cg)) return -1.0;
  const size_t n = static_cast<size_t>(g.width()) * g.height();
  std::vector<float> cost(n, INFINITY);
  std::vector<int> parent(n, -1);
  std::vector<uint8_t> closed(n, 0);
  const double res = g.resolution();
  auto h = [&](int idx) {
    const int dx = std::abs(idx % g.width() - cg.x), dy = std::abs(idx / g.width() - cg.y);
    return res * (std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy));
  };
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int is = g.Index(cs), ig = g.Index(cg);
  cost[is] = 0.0f;
  open.emplace(h(is), is);
  while (!open.empty()) {
    const int c = open.top().second;
    open.pop();
    if (closed[c]) continue;
    closed[c] = 1;
    if (c == ig) break;
    const int cx = c % g.width(), cy = c / g.width();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const CellIndex nb{cx + dx, cy + dy};
        if (!g.InBounds(nb)) continue;
        const int ni = g.Index(nb);
        if (closed[ni]) continue;
        if (ni != ig && !m.Valid(g.CellToWorld(nb))) continue;
        const double step = (dx != 0 && dy != 0) ? res * M_SQRT2 : res;
        if (cost[c] + step < cost[ni]) {
          cost[ni] = static_cast<float>(cost[c] + step);
          parent[ni] = c;
          open.emplace(cost[ni] + h(ni), ni);
        }
      }
    }
  }
  if (!std::isfinite(cost[ig])) return -1.0;
  if (path) {
    path->clear();
    for (int c = ig; c >= 0; c = parent[c]) path->push_back(g.CellToWorld({c % g.width(), c / g.width()}));
    std::reverse(path->begin(), path->end());
  }
  return cost[ig];
}

}  // namespace doornav::planning
