#include "navigation/session.h"

#include <gtest/gtest.h>

#include "core/ros_map.h"
#include "core/scenario.h"
#include "tests/test_util.h"

namespace doornav::navigation {
namespace {

using doornav::testing::SourcePath;

struct DriveResult {
  bool reached = false;
  double time_s = 0, driven_m = 0;
  int replans = 0, collisions = 0;
  bool passed_right_door = false;
};

DriveResult Drive(bool ignore_doors, uint64_t seed) {
  const Scenario s = LoadScenario(SourcePath("maps/room-two-doors.scenario.json"));
  const RosMap map = LoadRosMap(s.map_file);
  SessionOptions o;
  o.ignore_doors = ignore_doors;
  Session session(s, map.grid, o, seed);
  session.SetGoal(s.goals.back(), {s.goals.front()});
  DriveResult r;
  while (session.goal_status() == GoalStatus::kWarmup ||
         session.goal_status() == GoalStatus::kDriving) {
    session.Step();
    // The robot starts at x = 9.5; the right doorway spans x in [11.5, 12.5],
    // the left one [3.5, 4.5]. Heading for the right door takes it east.
    const Pose2& p = session.trajectory().back();
    r.passed_right_door |= p.x > 10.5;
  }
  r.reached = session.goal_status() == GoalStatus::kReached &&
              (session.trajectory().back().translation() - s.goals.back().translation()).norm() < 0.3;
  r.time_s = session.time();
  r.driven_m = session.driven_m();
  r.replans = session.replans();
  r.collisions = session.collisions();
  return r;
}

TEST(SessionTest, Fig11DoorStatesTakeTheOpenDoorWithoutReplanning) {
  const DriveResult doors = Drive(false, 1);
  EXPECT_TRUE(doors.reached);
  EXPECT_EQ(doors.collisions, 0);
  EXPECT_EQ(doors.replans, 0);
  EXPECT_FALSE(doors.passed_right_door);
  const DriveResult naive = Drive(true, 1);
  EXPECT_TRUE(naive.reached);
  EXPECT_EQ(naive.collisions, 0);
  EXPECT_GE(naive.replans, 1);
  EXPECT_TRUE(naive.passed_right_door);  // it went to the closed door first
  EXPECT_GT(naive.time_s, doors.time_s + 2.0);
  EXPECT_GT(naive.driven_m, doors.driven_m + 1.0);
}

TEST(SessionTest, SnapshotsAreConsistentAndDoorsFollowCommands) {
  const Scenario s = LoadScenario(SourcePath("maps/room-two-doors.scenario.json"));
  const RosMap map = LoadRosMap(s.map_file);
  Session session(s, map.grid, SessionOptions{}, 3);
  auto first = session.Snapshot();
  ASSERT_EQ(first->doors.size(), 2u);
  EXPECT_EQ(first->goal_status, GoalStatus::kWarmup);  // it turns once at the start
  EXPECT_GT(first->particle_count, 0);
  EXPECT_LE(first->particles.size(), 2000u);
  // Close the open left door: the true angle swings there at 2 rad/s.
  ASSERT_TRUE(session.CommandDoor("left", 0.0));
  EXPECT_FALSE(session.CommandDoor("nope", 0.0));
  for (int i = 0; i < 20; ++i) session.Step();
  auto later = session.Snapshot();
  EXPECT_GT(later->sequence, first->sequence);
  EXPECT_NEAR(later->doors[0].true_angle_rad, 0.0, 1e-9);
  EXPECT_NEAR(later->t_s, 2.0, 0.11);
  // The earlier snapshot did not change under us.
  EXPECT_NEAR(first->doors[0].true_angle_rad, M_PI / 2, 1e-3);
}

TEST(SessionTest, UnreachableGoalFailsWithAReason) {
  const Scenario s = LoadScenario(SourcePath("maps/room-two-doors.scenario.json"));
  const RosMap map = LoadRosMap(s.map_file);
  SessionOptions o;
  o.warmup_turn_rad = 0.0;
  Session session(s, map.grid, o, 3);
  const planning::PlanResult r = session.SetGoal(Pose2(-5.0, 1.0, 0.0), {});
  EXPECT_EQ(r.status, planning::PlanStatus::kInvalidGoal);
  EXPECT_EQ(session.goal_status(), GoalStatus::kFailed);
  EXPECT_FALSE(session.Snapshot()->goal_message.empty());
}

TEST(SessionTest, TheTimeLimitCountsFromTheGoalAndPauseHoldsTheRobot) {
  const Scenario s = LoadScenario(SourcePath("maps/corridor-partial.scenario.json"));
  const RosMap map = LoadRosMap(s.map_file);
  SessionOptions o;
  o.particles = 500;
  o.max_time_s = 5.0;
  Session session(s, map.grid, o, 3);
  // Longer than the limit without a goal (a server runs all day)...
  while (session.time() < 8.0) session.Step();
  // ...then a goal: it is driven, not failed as out of time.
  ASSERT_EQ(session.SetGoal(Pose2(2.5, 1.0, 0.0), {}).status, planning::PlanStatus::kSuccess);
  session.SetPaused(true);
  const Pose2 held = session.trajectory().back();
  for (int i = 0; i < 20; ++i) session.Step();
  EXPECT_EQ(session.goal_status(), GoalStatus::kDriving);
  EXPECT_TRUE(session.Snapshot()->paused);
  EXPECT_DOUBLE_EQ(session.trajectory().back().x, held.x);
  EXPECT_DOUBLE_EQ(session.trajectory().back().theta, held.theta);
  session.SetPaused(false);
  while (session.goal_status() == GoalStatus::kDriving) session.Step();
  EXPECT_EQ(session.goal_status(), GoalStatus::kReached) << session.Snapshot()->goal_message;
}

}  // namespace
}  // namespace doornav::navigation
