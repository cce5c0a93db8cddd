#ifndef DOORNAV_MAPPING_EVALUATION_H_
#define DOORNAV_MAPPING_EVALUATION_H_

#include <string>
#include <vector>

#include "core/door.h"
#include "core/run_log.h"
#include "core/scenario.h"

namespace doornav::mapping {

// A found door map against the scenario that made the log.
struct DoorRow {
  std::string id;           // the true door
  // The log's scans show the leaf (kSeenBeams beams end on it) at two angles
  // at least min_angle_diff apart.
  bool detectable = false;
  double seen_min_rad = 0.0, seen_max_rad = 0.0;  // the angles seen (when any)
  std::string found;        // the matching found door, or empty
  double hinge_error_m = 0.0, length_error_m = 0.0, range_error_rad = 0.0;
  double closed_heading_error_rad = 0.0;
};

struct MappingEvaluation {
  int true_doors = 0;
  int detectable_doors = 0;
  int matched = 0;
  int missed = 0;       // detectable but not matched
  int false_doors = 0;  // found but matching no true door
  double hinge_error_m = 0.0, length_error_m = 0.0, range_error_rad = 0.0;  // means over matched
  // Cells occupied in ours that are free in the true static map, over all
  // cells occupied in ours.
  double spurious_occupied_fraction = 0.0;
  // Of those, the cells none of whose 8 neighbours is occupied in the true
  // static map (over all cells occupied in ours): phantom obstacles, where
  // the rest thicken a wall by a cell (registration error around the
  // corners of a wall off the grid's axes, make_worlds.py --rotate).
  double spurious_detached_fraction = 0.0;
  // Cells occupied in ours, and of them those occupied in the true map (how
  // much of the walls the grid holds: a rule that frees cells lowers both).
  long occupied_cells = 0;
  long true_occupied_cells = 0;
  std::vector<DoorRow> doors;
};

// A leaf counts as seen in a scan when this many beams end within
// kSeenDistanceM of it, over at least kSeenSpanM of its length (a mapper
// needs a line that long to call it a leaf: MapperOptions::leaf_min_m).
inline constexpr int kSeenBeams = 10;
inline constexpr double kSeenDistanceM = 0.04;
inline constexpr double kSeenSpanM = 0.5;

// Matching: a true door and a found one whose hinges lie within match_m.
MappingEvaluation Evaluate(const DoorMap& found, const Scenario& truth, const OccupancyGrid& truth_grid,
                           const std::vector<LogRecord>& log, double min_angle_diff_rad,
                           double match_m = 0.15);

}  // namespace doornav::mapping

#endif  // DOORNAV_MAPPING_EVALUATION_H_
