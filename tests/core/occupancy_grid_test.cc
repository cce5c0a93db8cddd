#include "core/occupancy_grid.h"

#include <gtest/gtest.h>

namespace doornav {
namespace {

TEST(OccupancyGridTest, WorldCellConversionRoundTrips) {
  const OccupancyGrid g(100, 50, 0.05, Pose2(-1.0, -2.0, 0.0));
  const CellIndex c = g.WorldToCell({-1.0 + 0.05 * 10 + 0.01, -2.0 + 0.05 * 3 + 0.04});
  EXPECT_EQ(c.x, 10);
  EXPECT_EQ(c.y, 3);
  const Vec2 centre = g.CellToWorld(c);
  EXPECT_NEAR(centre.x(), -1.0 + 0.525, 1e-12);
  EXPECT_NEAR(centre.y(), -2.0 + 0.175, 1e-12);
  EXPECT_TRUE(g.InBounds({99, 49}));
  EXPECT_FALSE(g.InBounds({100, 0}));
  EXPECT_FALSE(g.InBounds(g.WorldToCell({-1.01, 0.0})));
  EXPECT_NEAR(g.MaxCorner().x(), 4.0, 1e-12);
  EXPECT_NEAR(g.MaxCorner().y(), 0.5, 1e-12);
}

TEST(OccupancyGridTest, LogOddsStorageAndStates) {
  OccupancyGrid g(4, 4, 0.1, Pose2());
  EXPECT_EQ(g.State({0, 0}), CellState::kUnknown);
  EXPECT_DOUBLE_EQ(g.Probability({0, 0}), 0.5);
  g.set_log_odds({1, 1}, LogOddsFromProbability(0.9));
  EXPECT_NEAR(g.Probability({1, 1}), 0.9, 1e-6);
  EXPECT_EQ(g.State({1, 1}), CellState::kOccupied);
  g.SetState({2, 2}, CellState::kFree);
  EXPECT_EQ(g.State({2, 2}), CellState::kFree);
  EXPECT_EQ(g.StateAt({10.0, 10.0}), CellState::kUnknown);
  EXPECT_THROW(OccupancyGrid(0, 4, 0.1, Pose2()), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(4, 4, 0.0, Pose2()), std::invalid_argument);
}

}  // namespace
}  // namespace doornav
