#include "sim/laser_sim.h"

#include <cmath>
#include <limits>

namespace doornav::sim {

std::array<Segment, 4> LeafOutline(const Segment& leaf) {
  const Vec2 d = leaf.b - leaf.a;
  const double len = d.norm();
  const Vec2 n = len > 0 ? Vec2(-d.y() / len, d.x() / len) : Vec2(0, 1);
  const Vec2 h = n * (kLeafThicknessM / 2.0);
  const Vec2 a0 = leaf.a + h, a1 = leaf.a - h, b0 = leaf.b + h, b1 = leaf.b - h;
  return {Segment{a0, b0}, Segment{a1, b1}, Segment{a0, a1}, Segment{b0, b1}};
}

std::vector<uint8_t> OccupiedMask(const OccupancyGrid& grid) {
  std::vector<uint8_t> mask(static_cast<size_t>(grid.width()) * grid.height());
  for (size_t i = 0; i < mask.size(); ++i) {
    mask[i] = grid.State(static_cast<int>(i)) == CellState::kOccupied;
  }
  return mask;
}

LaserSimulator::LaserSimulator(const OccupancyGrid& grid) : grid_(grid), occupied_(OccupiedMask(grid)) {}

double LaserSimulator::CastGrid(const Vec2& origin, const Vec2& dir, double max_range_m) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double res = grid_.resolution();
  // Work in cell units, relative to the grid's lower-left corner.
  const double ox = (origin.x() - grid_.origin().x) / res;
  const double oy = (origin.y() - grid_.origin().y) / res;
  const int w = grid_.width(), h = grid_.height();
  const double max_t = max_range_m / res;

  // Rays that start outside the grid first advance to its boundary.
  double t_enter = 0.0;
  if (ox < 0 || oy < 0 || ox >= w || oy >= h) {
    double t0 = 0.0, t1 = kInf;
    const double o[2] = {ox, oy}, d[2] = {dir.x(), dir.y()}, hi[2] = {double(w), double(h)};
    for (int k = 0; k < 2; ++k) {
      if (std::abs(d[k]) < 1e-15) {
        if (o[k] < 0 || o[k] >= hi[k]) return kInf;
      } else {
        double ta = (0 - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
    }
    if (t0 > t1 || t0 > max_t) return kInf;
    t_enter = t0 + 1e-9;
  }
  const double px = ox + dir.x() * t_enter, py = oy + dir.y() * t_enter;
  int cx = std::min(std::max(static_cast<int>(std::floor(px)), 0), w - 1);
  int cy = std::min(std::max(static_cast<int>(std::floor(py)), 0), h - 1);

  const int step_x = dir.x() > 0 ? 1 : -1;
  const int step_y = dir.y() > 0 ? 1 : -1;
  const double inv_x = std::abs(dir.x()) > 1e-15 ? 1.0 / std::abs(dir.x()) : kInf;
  const double inv_y = std::abs(dir.y()) > 1e-15 ? 1.0 / std::abs(dir.y()) : kInf;
  // Ray parameter at which the next vertical / horizontal cell border is crossed.
  double t_max_x = dir.x() > 0 ? (cx + 1 - px) * inv_x : (px - cx) * inv_x;
  double t_max_y = dir.y() > 0 ? (cy + 1 - py) * inv_y : (py - cy) * inv_y;
  if (inv_x == kInf) t_max_x = kInf;
  if (inv_y == kInf) t_max_y = kInf;
  t_max_x += t_enter;
  t_max_y += t_enter;
  double t = t_enter > 0 ? t_enter - 1e-9 : 0.0;

  const uint8_t* occ = occupied_.data();
  while (true) {
    if (occ[cy * w + cx]) return t * res;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += inv_x;
      cx += step_x;
      if (cx < 0 || cx >= w) return kInf;
    } else {
      t = t_max_y;
      t_max_y += inv_y;
      cy += step_y;
      if (cy < 0 || cy >= h) return kInf;
    }
    if (t > max_t) return kInf;
  }
}

double LaserSimulator::Cast(const Vec2& origin, const Vec2& dir, double max_range_m,
                            const DynamicObstacles& obstacles) const {
  double best = CastGrid(origin, dir, max_range_m);
  for (const Segment& leaf : obstacles.leaves) {
    // Cheap rejection: the whole board lies farther than the best hit so far.
    const double reach = leaf.Length() + kLeafThicknessM;
    const double centre_dist = (0.5 * (leaf.a + leaf.b) - origin).norm();
    if (centre_dist - reach > best) continue;
    for (const Segment& side : LeafOutline(leaf)) {
      if (const auto t = RaySegmentIntersection(origin, dir, side); t && *t < best) best = *t;
    }
  }
  for (const Circle& c : obstacles.people) {
    if (const auto t = RayCircleIntersection(origin, dir, c.center, c.radius_m); t && *t < best) {
      best = *t;
    }
  }
  return best;
}

void LaserSimulator::Scan(const Pose2& map_T_laser, const LaserConfig& laser,
                          const DynamicObstacles& obstacles, std::mt19937_64* rng,
                          LaserScan* out) const {
  out->angle_min_rad = laser.angle_min_rad();
  out->angle_increment_rad = laser.angle_increment_rad();
  out->range_min_m = 0.0;
  out->range_max_m = laser.max_range_m;
  out->ranges_m.resize(laser.beams);
  std::normal_distribution<double> noise(0.0, laser.sigma_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec2 origin = map_T_laser.translation();
  for (int i = 0; i < laser.beams; ++i) {
    const double a = map_T_laser.theta + out->BeamAngle(i);
    const Vec2 dir(std::cos(a), std::sin(a));
    double r = Cast(origin, dir, laser.max_range_m, obstacles);
    // Random draws happen for every beam so that a seed gives the same noise
    // whatever the geometry.
    const double u_drop = unit(*rng), u_short = unit(*rng), u_len = unit(*rng);
    const double n = laser.sigma_m > 0 ? noise(*rng) : 0.0;
    if (u_drop < laser.dropout_rate || !std::isfinite(r)) {
      r = laser.max_range_m;
    } else if (u_short < laser.short_rate) {
      r = u_len * r;
    } else {
      r = std::min(std::max(r + n, 0.0), laser.max_range_m);
    }
    out->ranges_m[i] = static_cast<float>(r);
  }
}

}  // namespace doornav::sim
