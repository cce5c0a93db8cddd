#include "mapping/evaluation.h"

#include <algorithm>
#include <cmath>

#include "core/geometry.h"

namespace doornav::mapping {

MappingEvaluation Evaluate(const DoorMap& dm, const Scenario& s, const OccupancyGrid& truth_grid,
                           const std::vector<LogRecord>& log, double min_angle_diff_rad,
                           double match_m) {
  MappingEvaluation e;
  e.true_doors = static_cast<int>(s.doors.size());
  // The range of angles at which the log's scans show each door's leaf.
  std::vector<double> lo(s.doors.size(), 1e9), hi(s.doors.size(), -1e9);
  for (const LogRecord& r : log) {
    if (!r.truth) continue;
    const Pose2 laser = r.truth->pose * r.robot_T_laser;
    for (const auto& [id, a] : r.truth->doors) {
      for (size_t k = 0; k < s.doors.size(); ++k) {
        if (s.doors[k].door.id != id) continue;
        const Segment leaf = s.doors[k].door.Leaf(a);
        const Vec2 u = (leaf.b - leaf.a).normalized();
        int on_leaf = 0;
        double t_lo = 1e9, t_hi = -1e9;  // the part of the leaf they cover
        for (int b = 0; b < r.scan.size(); ++b) {
          if (!r.scan.IsValid(b)) continue;
          const Vec2 e = r.scan.Endpoint(b, laser);
          if (PointSegmentDistance(e, leaf) >= kSeenDistanceM) continue;
          ++on_leaf;
          const double t = (e - leaf.a).dot(u);
          t_lo = std::min(t_lo, t);
          t_hi = std::max(t_hi, t);
        }
        if (on_leaf < kSeenBeams || t_hi - t_lo < kSeenSpanM) continue;
        lo[k] = std::min(lo[k], a);
        hi[k] = std::max(hi[k], a);
      }
    }
  }
  std::vector<bool> used(dm.doors.size(), false);
  for (size_t k = 0; k < s.doors.size(); ++k) {
    const Door& t = s.doors[k].door;
    DoorRow row;
    row.id = t.id;
    row.detectable = hi[k] - lo[k] >= min_angle_diff_rad;
    if (hi[k] < lo[k]) lo[k] = hi[k] = s.doors[k].angle_rad;  // never seen
    row.seen_min_rad = lo[k];
    row.seen_max_rad = hi[k];
    e.detectable_doors += row.detectable;
    int best = -1;
    double best_d = match_m;
    for (size_t j = 0; j < dm.doors.size(); ++j) {
      const double d = (dm.doors[j].hinge - t.hinge).norm();
      if (!used[j] && d < best_d) {
        best_d = d;
        best = static_cast<int>(j);
      }
    }
    if (best >= 0) {
      used[best] = true;
      const Door& f = dm.doors[best];
      ++e.matched;
      row.found = f.id;
      row.hinge_error_m = best_d;
      row.length_error_m = std::abs(f.length_m - t.length_m);
      // The shown range as leaf headings against the found one, either way round.
      const double t_lo = t.LeafHeading(lo[k]), t_hi = t.LeafHeading(hi[k]);
      const double f_lo = f.LeafHeading(f.opening_min_rad), f_hi = f.LeafHeading(f.opening_max_rad);
      row.range_error_rad =
          0.5 * std::min(std::abs(AngleDiff(t_lo, f_lo)) + std::abs(AngleDiff(t_hi, f_hi)),
                         std::abs(AngleDiff(t_lo, f_hi)) + std::abs(AngleDiff(t_hi, f_lo)));
      row.closed_heading_error_rad = std::abs(AngleDiff(f.closed_heading_rad, t.closed_heading_rad));
      e.hinge_error_m += row.hinge_error_m;
      e.length_error_m += row.length_error_m;
      e.range_error_rad += row.range_error_rad;
    } else if (row.detectable) {
      ++e.missed;
    }
    e.doors.push_back(row);
  }
  for (bool u : used) e.false_doors += !u;
  if (e.matched > 0) {
    e.hinge_error_m /= e.matched;
    e.length_error_m /= e.matched;
    e.range_error_rad /= e.matched;
  }
  // The true static map of this log: the map's walls, the leaves of the
  // doors that never moved distinguishably in it (to a mapper they are
  // walls), and every door's hinge (the leaf covers it at any angle; the
  // mapper keeps hinge cells occupied, as it should).
  std::vector<Segment> static_parts;
  for (size_t k = 0; k < s.doors.size(); ++k) {
    const Door& d = s.doors[k].door;
    static_parts.push_back({d.hinge, d.hinge});
    if (e.doors[k].detectable) continue;
    for (double a = lo[k]; a <= hi[k] + 1e-9; a += 0.02) static_parts.push_back(d.Leaf(a));
  }
  long occupied = 0, true_occupied = 0, spurious = 0, detached = 0;
  for (int y = 0; y < dm.grid.height(); ++y) {
    for (int x = 0; x < dm.grid.width(); ++x) {
      if (dm.grid.State(CellIndex{x, y}) != CellState::kOccupied) continue;
      ++occupied;
      const Vec2 p = dm.grid.CellToWorld({x, y});
      const CellState truth = truth_grid.StateAt(p);
      true_occupied += truth == CellState::kOccupied;
      if (truth != CellState::kFree) continue;
      bool on_static_part = false;
      for (const Segment& part : static_parts) {
        on_static_part = on_static_part || PointSegmentDistance(p, part) < 1.5 * dm.grid.resolution();
      }
      if (on_static_part) continue;
      ++spurious;
      bool beside_wall = false;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec2 q = p + dm.grid.resolution() * Vec2(dx, dy);
          beside_wall = beside_wall || truth_grid.StateAt(q) == CellState::kOccupied;
        }
      }
      detached += !beside_wall;
    }
  }
  e.occupied_cells = occupied;
  e.true_occupied_cells = true_occupied;
  e.spurious_occupied_fraction = occupied ? static_cast<double>(spurious) / occupied : 0.0;
  e.spurious_detached_fraction = occupied ? static_cast<double>(detached) / occupied : 0.0;
  return e;
}

}  // namespace doornav::mapping
