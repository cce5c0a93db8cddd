#include "mapping/evaluation.h"

#include <algorithm>
#include <cmath>

namespace doornav::mapping {

MappingEvaluation Evaluate(const DoorMap& dm, const Scenario& s, const OccupancyGrid& truth_grid,
                           const std::vector<LogRecord>& log, double min_angle_diff_rad,
                           double match_m) {
  MappingEvaluation e;
  e.true_doors = static_cast<int>(s.doors.size());
  // The range of angles the log shows for each door.
  std::vector<double> lo(s.doors.size(), 1e9), hi(s.doors.size(), -1e9);
  for (const LogRecord& r : log) {
    if (!r.truth) continue;
    for (const auto& [id, a] : r.truth->doors) {
      for (size_t k = 0; k < s.doors.size(); ++k) {
        if (s.doors[k].door.id == id) {
          lo[k] = std::min(lo[k], a);
          hi[k] = std::max(hi[k], a);
        }
      }
    }
  }
  std::vector<bool> used(dm.doors.size(), false);
  for (size_t k = 0; k < s.doors.size(); ++k) {
    const Door& t = s.doors[k].door;
    DoorRow row;
    row.id = t.id;
    row.detectable = hi[k] - lo[k] >= min_angle_diff_rad;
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
  long occupied = 0, spurious = 0;
  for (int y = 0; y < dm.grid.height(); ++y) {
    for (int x = 0; x < dm.grid.width(); ++x) {
      if (dm.grid.State(CellIndex{x, y}) != CellState::kOccupied) continue;
      ++occupied;
      spurious += truth_grid.StateAt(dm.grid.CellToWorld({x, y})) == CellState::kFree;
    }
  }
  e.spurious_occupied_fraction = occupied ? static_cast<double>(spurious) / occupied : 0.0;
  return e;
}

}  // namespace doornav::mapping
