#ifndef DOORNAV_CORE_OCCUPANCY_GRID_H_
#define DOORNAV_CORE_OCCUPANCY_GRID_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/pose2.h"

namespace doornav {

enum class CellState : uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

struct CellIndex {
  int x = 0;  // column, grows with map x
  int y = 0;  // row, grows with map y (row 0 is the bottom, min y)
  bool operator==(const CellIndex& o) const { return x == o.x && y == o.y; }
};

inline float LogOddsFromProbability(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }
inline double ProbabilityFromLogOdds(float l) { return 1.0 - 1.0 / (1.0 + std::exp(double(l))); }

// A 2D occupancy grid storing log-odds per cell (0 = unknown, p = 0.5).
// Cell (0, 0) holds the map point `origin`; the grid's rows grow with y, so
// the image row of a ROS map is flipped on load and save. As ROS tools do, the
// origin's yaw is kept for the file but not applied to world<->cell maths.
class OccupancyGrid {
 public:
  // Log-odds written for cells known occupied or free (p = 0.999 and 0.001).
  static constexpr float kOccupiedLogOdds = 6.9068f;
  static constexpr float kFreeLogOdds = -6.9068f;

  OccupancyGrid() = default;
  OccupancyGrid(int width, int height, double resolution_m, const Pose2& origin);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  const Pose2& origin() const { return origin_; }
  // Thresholds on the occupancy probability, as in a ROS map YAML.
  double occupied_thresh() const { return occupied_thresh_; }
  double free_thresh() const { return free_thresh_; }
  void set_thresholds(double occupied_thresh, double free_thresh) {
    occupied_thresh_ = occupied_thresh;
    free_thresh_ = free_thresh;
  }

  bool InBounds(const CellIndex& c) const {
    return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_;
  }
  int Index(const CellIndex& c) const { return c.y * width_ + c.x; }

  // The cell that contains world point p (may be out of bounds).
  CellIndex WorldToCell(const Vec2& p) const {
    return {static_cast<int>(std::floor((p.x() - origin_.x) / resolution_m_)),
            static_cast<int>(std::floor((p.y() - origin_.y) / resolution_m_))};
  }
  // Centre of cell c in the world.
  Vec2 CellToWorld(const CellIndex& c) const {
    return {origin_.x + (c.x + 0.5) * resolution_m_, origin_.y + (c.y + 0.5) * resolution_m_};
  }
  // World extent: [min, max) in x and y.
  Vec2 MinCorner() const { return {origin_.x, origin_.y}; }
  Vec2 MaxCorner() const {
    return {origin_.x + width_ * resolution_m_, origin_.y + height_ * resolution_m_};
  }
  bool ContainsWorld(const Vec2& p) const { return InBounds(WorldToCell(p)); }

  float log_odds(const CellIndex& c) const { return log_odds_[Index(c)]; }
  float log_odds(int index) const { return log_odds_[index]; }
  void set_log_odds(const CellIndex& c, float l) { log_odds_[Index(c)] = l; }
  void set_log_odds(int index, float l) { log_odds_[index] = l; }
  double Probability(const CellIndex& c) const { return ProbabilityFromLogOdds(log_odds(c)); }

  CellState State(int index) const {
    const double p = ProbabilityFromLogOdds(log_odds_[index]);
    if (p > occupied_thresh_) return CellState::kOccupied;
    if (p < free_thresh_) return CellState::kFree;
    return CellState::kUnknown;
  }
  CellState State(const CellIndex& c) const { return State(Index(c)); }
  // Out-of-bounds cells are unknown.
  CellState StateAt(const Vec2& world) const {
    const CellIndex c = WorldToCell(world);
    return InBounds(c) ? State(c) : CellState::kUnknown;
  }
  void SetState(const CellIndex& c, CellState s) {
    set_log_odds(c, s == CellState::kOccupied ? kOccupiedLogOdds
                    : s == CellState::kFree   ? kFreeLogOdds
                                              : 0.0f);
  }

  const std::vector<float>& data() const { return log_odds_; }

  bool operator==(const OccupancyGrid& o) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  Pose2 origin_;
  double occupied_thresh_ = 0.65;
  double free_thresh_ = 0.196;
  std::vector<float> log_odds_;
};

}  // namespace doornav

#endif  // DOORNAV_CORE_OCCUPANCY_GRID_H_
