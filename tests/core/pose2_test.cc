#include "core/pose2.h"

#include <gtest/gtest.h>

namespace doornav {
namespace {

TEST(Pose2Test, NormalizeAngleMapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(NormalizeAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-M_PI), M_PI);
  EXPECT_NEAR(NormalizeAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(NormalizeAngle(7.0), 7.0 - 2 * M_PI, 1e-12);
  EXPECT_NEAR(AngleDiff(0.1, -0.1), 0.2, 1e-12);
  EXPECT_NEAR(AngleDiff(M_PI - 0.1, -M_PI + 0.1), -0.2, 1e-12);
}

TEST(Pose2Test, ComposeAppliesRightOperandInLeftFrame) {
  const Pose2 map_T_robot(1.0, 2.0, M_PI / 2);
  const Pose2 robot_T_laser(0.2, 0.0, 0.0);
  const Pose2 map_T_laser = map_T_robot * robot_T_laser;
  EXPECT_NEAR(map_T_laser.x, 1.0, 1e-12);
  EXPECT_NEAR(map_T_laser.y, 2.2, 1e-12);
  EXPECT_NEAR(map_T_laser.theta, M_PI / 2, 1e-12);
}

TEST(Pose2Test, InverseUndoesCompose) {
  const Pose2 a(3.0, -1.0, 2.5);
  const Pose2 id = a * a.Inverse();
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
  const Pose2 id2 = a.Inverse() * a;
  EXPECT_NEAR(id2.x, 0.0, 1e-12);
  EXPECT_NEAR(id2.theta, 0.0, 1e-12);
}

TEST(Pose2Test, TransformPoint) {
  const Pose2 t(1.0, 1.0, M_PI / 2);
  const Vec2 p = t * Vec2(1.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 2.0, 1e-12);
  const Vec2 back = t.Inverse() * p;
  EXPECT_NEAR(back.x(), 1.0, 1e-12);
  EXPECT_NEAR(back.y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace doornav
