#ifndef DOORNAV_SIM_LASER_SIM_H_
#define DOORNAV_SIM_LASER_SIM_H_

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "core/geometry.h"
#include "core/laser_scan.h"
#include "core/occupancy_grid.h"
#include "core/scenario.h"

namespace doornav::sim {

// Door leaves are boards of this thickness (the issue: 4 cm), centred on the
// leaf segment.
inline constexpr double kLeafThicknessM = 0.04;

// A circle obstacle (a person).
struct Circle {
  Vec2 center = Vec2::Zero();
  double radius_m = 0.25;
};

// The moving parts of the world at one instant.
struct DynamicObstacles {
  std::vector<Segment> leaves;  // door leaf centre lines
  std::vector<Circle> people;
};

// 1 where a grid cell is occupied: the simulator's ray casting and collision
// checks test this flat mask, not the log-odds.
std::vector<uint8_t> OccupiedMask(const OccupancyGrid& grid);

// The four sides of a leaf board of kLeafThicknessM around `leaf`.
std::array<Segment, 4> LeafOutline(const Segment& leaf);

// Exact laser ray casting on an occupancy grid plus door leaves and people.
// Grid rays are traversed cell by cell (Amanatides & Woo 1987), so a ray
// reports the exact distance at which it enters the first occupied cell.
class LaserSimulator {
 public:
  explicit LaserSimulator(const OccupancyGrid& grid);

  // Distance along the unit ray (origin, dir) to the first occupied cell, or
  // +inf when none lies within max_range_m. An origin inside an occupied cell
  // reports 0.
  double CastGrid(const Vec2& origin, const Vec2& dir, double max_range_m) const;

  // Noise-free distance to the nearest grid cell, leaf board or person.
  double Cast(const Vec2& origin, const Vec2& dir, double max_range_m,
              const DynamicObstacles& obstacles) const;

  // A full scan from `map_T_laser` with the scenario laser's geometry and
  // noise: Gaussian range noise, random short readings and max-range
  // dropouts. Beams that hit nothing read max range. `out` is reused.
  void Scan(const Pose2& map_T_laser, const LaserConfig& laser,
            const DynamicObstacles& obstacles, std::mt19937_64* rng, LaserScan* out) const;

  const OccupancyGrid& grid() const { return grid_; }

 private:
  const OccupancyGrid& grid_;
  std::vector<uint8_t> occupied_;  // 1 where the grid cell is occupied
};

}  // namespace doornav::sim

#endif  // DOORNAV_SIM_LASER_SIM_H_
