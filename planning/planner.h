#ifndef DOORNAV_PLANNING_PLANNER_H_
#define DOORNAV_PLANNING_PLANNER_H_

#include <memory>
#include <string>
#include <vector>

#include "core/door.h"
#include "core/geometry.h"
#include "core/occupancy_grid.h"
#include "core/pose2.h"

namespace doornav::planning {

// Expected outcomes of planning are values, as in OMPL's PlannerStatus.
enum class PlanStatus { kSuccess, kInvalidStart, kInvalidGoal, kNoPath, kTimeout, kBlockedByDoor };
const char* PlanStatusName(PlanStatus s);

// How to treat a door whose state is uncertain (std above uncertain_std_rad).
enum class DoorPolicy {
  kOptimistic,   // passable unless estimated closed
  kPessimistic,  // blocked unless estimated open
};

// What the planner believes about a door's opening angle.
struct DoorBelief {
  double angle_rad = 0.0;
  double std_rad = 0.0;
};

struct PlannerOptions {
  double robot_radius_m = 0.3;
  double clearance_margin_m = 0.08;  // kept free around the robot disc (tracking error)
  // Half a leaf's thickness: leaves are 4 cm boards around their centre line.
  double leaf_half_thickness_m = 0.02;
  double uncertain_std_rad = 0.35;
  std::string planner = "bitstar";  // bitstar, informedrrtstar or rrtconnect
  double time_budget_s = 0.15;      // per leg
  // Motion validation step: well below a cell, so paths never clip a corner
  // or a leaf between checked states.
  double check_resolution_m = 0.02;
  double simplify_time_s = 0.02;
};

struct PlanRequest {
  Pose2 start;
  Pose2 goal;
  std::vector<Pose2> via;          // subgoals, visited in order before the goal
  std::vector<DoorBelief> doors;   // one per door of the map (empty: all unknown)
  DoorPolicy policy = DoorPolicy::kOptimistic;
  bool ignore_doors = false;       // plan on the static map alone (Fig. 11, left)
  // Points the robot's laser found in its way (a closed door it did not know
  // about, a person): obstacles for this plan.
  std::vector<Vec2> obstacle_points;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<Pose2> path;  // map frame, start to goal; headings along the path, goal's at the end
  double length_m = 0.0;
  double plan_ms = 0.0;
  int failed_leg = -1;                     // leg that failed (0: start to first via)
  std::vector<std::string> blocking_doors; // for kBlockedByDoor
  std::string message;
};

// The collision model shared by OMPL and the A* oracle: the robot disc
// against a clearance map (distance transform of occupied and unknown cells)
// and against the door leaves the beliefs and policy make obstacles.
class CollisionModel {
 public:
  CollisionModel(const OccupancyGrid& grid, const std::vector<Door>& doors,
                 const PlannerOptions& options);

  // Sets which door leaves block, from beliefs (aligned with doors()).
  void SetDoors(const std::vector<DoorBelief>& beliefs, DoorPolicy policy, bool ignore_doors);
  void SetObstaclePoints(std::vector<Vec2> points) { points_ = std::move(points); }

  bool InBounds(const Vec2& p) const;
  bool Valid(const Vec2& p) const;
  bool ValidIgnoringDoors(const Vec2& p) const;
  // Every point on the segment at check_resolution_m spacing.
  bool SegmentValid(const Vec2& a, const Vec2& b) const;
  double Clearance(const Vec2& p) const;  // to static obstacles, conservative
  // Door indices whose obstacle segments collide with the disc at p.
  std::vector<int> BlockingDoors(const Vec2& p) const;

  const std::vector<Segment>& door_obstacles() const { return obstacle_segments_; }
  const std::vector<int>& door_obstacle_owner() const { return obstacle_owner_; }
  const std::vector<Door>& doors() const { return doors_; }
  const OccupancyGrid& grid() const { return grid_; }
  const PlannerOptions& options() const { return options_; }
  Vec2 min_corner() const { return grid_.MinCorner(); }
  Vec2 max_corner() const { return grid_.MaxCorner(); }

 private:
  const OccupancyGrid& grid_;
  std::vector<Door> doors_;
  PlannerOptions options_;
  std::vector<float> clearance_;
  std::vector<Segment> obstacle_segments_;
  std::vector<int> obstacle_owner_;
  std::vector<Vec2> points_;
  double need_m_ = 0.35;
};

// Plans with OMPL: a straight line when it is free (the first-solution fast
// path), else the optimising planner within the time budget, then OMPL's
// PathSimplifier; legs through the via points are planned one by one and
// joined. A grid reachability check tells a blocked goal (kNoPath, or
// kBlockedByDoor when it is a door that blocks) from a planner that ran out of
// time. OMPL types stay inside planner.cc.
class Planner {
 public:
  Planner(const OccupancyGrid& grid, const std::vector<Door>& doors,
          const PlannerOptions& options = {});
  ~Planner();

  PlanResult Plan(const PlanRequest& request) const;

  // Whether a path is still free under new beliefs (for replanning).
  bool PathValid(const std::vector<Pose2>& path, const std::vector<DoorBelief>& doors,
                 DoorPolicy policy, bool ignore_doors,
                 const std::vector<Vec2>& obstacle_points = {}) const;

  const PlannerOptions& options() const { return options_; }
  // Whether a door leaf the beliefs make an obstacle crosses the path (the
  // static map is not checked: the path was planned on it).
  bool PathBlockedByDoors(const std::vector<Pose2>& path, const std::vector<DoorBelief>& doors,
                          DoorPolicy policy) const;
  const std::vector<Door>& doors() const { return doors_; }
  // The collision model with no door leaves (the static map alone).
  const CollisionModel& static_model() const { return *base_model_; }

 private:
  const OccupancyGrid& grid_;
  std::vector<Door> doors_;
  PlannerOptions options_;
  std::unique_ptr<CollisionModel> base_model_;
};

// The test oracle: 8-connected A* over the cells of the same collision model.
// Returns the path length (m) or a negative value when there is no path.
double GridAStarLength(const CollisionModel& model, const Vec2& start, const Vec2& goal,
                       std::vector<Vec2>* path = nullptr);

double PathLength(const std::vector<Pose2>& path);

}  // namespace doornav::planning

#endif  // DOORNAV_PLANNING_PLANNER_H_
