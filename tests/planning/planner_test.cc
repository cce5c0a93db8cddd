#include "planning/planner.h"

#include <gtest/gtest.h>

#include <random>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "tests/test_util.h"

namespace doornav::planning {
namespace {

using doornav::testing::SourcePath;

struct World {
  Scenario scenario;
  RosMap map;
  explicit World(const std::string& name)
      : scenario(LoadScenario(SourcePath("maps/" + name + ".scenario.json"))),
        map(LoadRosMap(scenario.map_file)) {}
  std::vector<DoorBelief> TrueDoors() const {
    std::vector<DoorBelief> out;
    for (const ScenarioDoor& d : scenario.doors) out.push_back({d.angle_rad, 0.0});
    return out;
  }
};

void ExpectPathValid(const Planner& planner, const PlanRequest& req, const PlanResult& r) {
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << r.message;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_NEAR(r.path.front().x, req.start.x, 1e-9);
  EXPECT_NEAR(r.path.back().x, req.goal.x, 1e-6);
  EXPECT_NEAR(r.path.back().y, req.goal.y, 1e-6);
  EXPECT_TRUE(planner.PathValid(r.path, req.doors, req.policy, req.ignore_doors));
}

TEST(PlannerTest, StatusesForBadQueries) {
  const World w("corridor-closed");
  const Planner planner(w.map.grid, w.scenario.DoorGeometry());
  PlanRequest req;
  req.doors = w.TrueDoors();
  req.start = {1, 1, 0};
  req.goal = {29, 1, 0};
  EXPECT_EQ(planner.Plan(req).status, PlanStatus::kSuccess);
  req.start = {1, 0.1, 0};  // against the wall
  EXPECT_EQ(planner.Plan(req).status, PlanStatus::kInvalidStart);
  req.start = {1, 1, 0};
  req.goal = {60, 1, 0};  // off the map
  EXPECT_EQ(planner.Plan(req).status, PlanStatus::kInvalidGoal);
  req.goal = {-0.02, 1, 0};  // inside the end wall
  EXPECT_EQ(planner.Plan(req).status, PlanStatus::kInvalidGoal);
  req.goal = {3.4, -2.0, 0};  // behind closed d1
  const PlanResult blocked = planner.Plan(req);
  EXPECT_EQ(blocked.status, PlanStatus::kBlockedByDoor);
  ASSERT_FALSE(blocked.blocking_doors.empty());
  EXPECT_EQ(blocked.blocking_doors[0], "d1");
  // The same room through the open door is reachable.
  req.doors[0].angle_rad = -1.5;
  ExpectPathValid(planner, req, planner.Plan(req));
}

TEST(PlannerTest, EnclosedGoalHasNoPath) {
  OccupancyGrid g(120, 80, 0.05, Pose2());
  for (int y = 0; y < 80; ++y) {
    for (int x = 0; x < 120; ++x) {
      const bool border = x < 2 || y < 2 || x >= 118 || y >= 78;
      const bool box = (x >= 70 && x < 72 && y >= 10 && y < 70) || (x >= 100 && x < 102 && y >= 10 && y < 70) ||
                       (y >= 10 && y < 12 && x >= 70 && x < 102) || (y >= 68 && y < 70 && x >= 70 && x < 102);
      g.SetState({x, y}, border || box ? CellState::kOccupied : CellState::kFree);
    }
  }
  const Planner planner(g, {});
  PlanRequest req;
  req.start = {1.0, 2.0, 0};
  req.goal = {4.3, 2.0, 0};  // inside the walled box
  EXPECT_EQ(planner.Plan(req).status, PlanStatus::kNoPath);
}

TEST(PlannerTest, TinyBudgetOnAHardQueryTimesOut) {
  const World w("room-two-doors");
  PlannerOptions o;
  o.time_budget_s = 1e-6;  // stops both planners at their first check
  o.planner = "bitstar";
  const Planner planner(w.map.grid, w.scenario.DoorGeometry(), o);
  PlanRequest req;
  req.doors = w.TrueDoors();
  req.start = {19.0, 1.0, 0};  // the corridor's east end, far from the open door
  req.goal = {13.5, 6.0, 0};   // deep in the room behind the closed right door
  EXPECT_EQ(planner.Plan(req).status, PlanStatus::kTimeout);
}

TEST(PlannerTest, DoorPoliciesForUncertainDoors) {
  const World w("room-two-doors");
  const Planner planner(w.map.grid, w.scenario.DoorGeometry());
  PlanRequest req;
  req.start = w.scenario.robot.start;
  req.goal = {11.0, 5.5, 0};
  // Nothing known about either door (std huge, mean mid-range = partial).
  req.doors = {{0.75, 2.0}, {-0.75, 2.0}};
  req.policy = DoorPolicy::kOptimistic;
  const PlanResult optimistic = planner.Plan(req);
  ExpectPathValid(planner, req, optimistic);
  req.policy = DoorPolicy::kPessimistic;
  EXPECT_EQ(planner.Plan(req).status, PlanStatus::kBlockedByDoor);
  // Pessimistic, but the left door is estimated open and certain: through it.
  req.doors[0] = {1.49, 0.05};
  const PlanResult through_left = planner.Plan(req);
  ExpectPathValid(planner, req, through_left);
  EXPECT_GT(through_left.length_m, optimistic.length_m + 3.0);
  // A certain, closed right door is blocked whatever the policy.
  req.policy = DoorPolicy::kOptimistic;
  req.doors[1] = {0.0, 0.02};
  EXPECT_FALSE(planner.PathValid(optimistic.path, req.doors, req.policy, false));
}

TEST(PlannerTest, PartiallyOpenLeafIsAnObstacleWhereItStands) {
  const World w("corridor-partial");  // d7 and d8 stand 57 deg into the corridor
  const Planner planner(w.map.grid, w.scenario.DoorGeometry());
  PlanRequest req;
  req.doors = w.TrueDoors();
  req.start = {17.0, 0.5, 0};
  req.goal = {22.0, 0.5, 0};
  const PlanResult r = planner.Plan(req);
  ExpectPathValid(planner, req, r);
  EXPECT_GT(r.length_m, 5.05);  // it must swerve around d7
  req.ignore_doors = true;     // on the static map the straight line is free
  EXPECT_NEAR(planner.Plan(req).length_m, 5.0, 1e-9);
}

TEST(PlannerTest, PathsAreValidAndNearGridOptimal) {
  // A generous budget: the test runs beside others on two cores, and judges
  // path quality, not speed (the benchmark measures that).
  PlannerOptions o;
  o.time_budget_s = 0.5;
  for (const char* name : {"corridor-open", "corridor-partial", "room-two-doors"}) {
    const World w(name);
    const Planner planner(w.map.grid, w.scenario.DoorGeometry(), o);
    CollisionModel model = planner.static_model();
    model.SetDoors(w.TrueDoors(), DoorPolicy::kOptimistic, false);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> ux(model.min_corner().x(), model.max_corner().x());
    std::uniform_real_distribution<double> uy(model.min_corner().y(), model.max_corner().y());
    auto sample = [&] {
      while (true) {
        const Vec2 p(ux(rng), uy(rng));
        if (model.Valid(p)) return p;
      }
    };
    int checked = 0;
    for (int q = 0; q < 12; ++q) {
      PlanRequest req;
      req.doors = w.TrueDoors();
      // Pairs in the same free component (rooms behind barely open doors
      // are not reachable).
      Vec2 a = sample(), b = sample();
      double oracle = GridAStarLength(model, a, b);
      for (int tries = 0; oracle < 0 && tries < 50; ++tries) {
        b = sample();
        oracle = GridAStarLength(model, a, b);
      }
      req.start = {a.x(), a.y(), 0};
      req.goal = {b.x(), b.y(), 0};
      const PlanResult r = planner.Plan(req);
      if (oracle < 0) {
        EXPECT_NE(r.status, PlanStatus::kSuccess);
        continue;
      }
      ExpectPathValid(planner, req, r);
      if (oracle < 1.0) continue;  // cell-centre lengths mean little below a metre
      EXPECT_LE(r.length_m, 1.10 * oracle) << name << " query " << q;
      ++checked;
    }
    EXPECT_GE(checked, 6) << name;
  }
}

TEST(PlannerTest, ViaPointsAreVisitedInOrder) {
  const World w("room-two-doors");
  const Planner planner(w.map.grid, w.scenario.DoorGeometry());
  PlanRequest req;
  req.doors = w.TrueDoors();
  req.start = w.scenario.robot.start;
  req.via = {w.scenario.goals[0]};
  req.goal = w.scenario.goals[1];
  const PlanResult r = planner.Plan(req);
  ExpectPathValid(planner, req, r);
  bool visited = false;
  for (const Pose2& p : r.path) visited |= (p.translation() - req.via[0].translation()).norm() < 1e-6;
  EXPECT_TRUE(visited);
  // Through the open left door both ways: never near the closed right door.
  for (const Pose2& p : r.path) EXPECT_GT((p.translation() - Vec2(12.0, 2.0)).norm(), 0.5);
}

}  // namespace
}  // namespace doornav::planning
